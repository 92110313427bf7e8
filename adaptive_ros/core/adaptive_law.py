"""
Direct adaptive control law of Fu & Cheng, Theorem 2.1 and Corollary 2.1.

Plant (13): ``x' = f(x) + B u + D w(t, x)`` with ``w = w_bar(x, t) theta1 + theta2``.

Dimensions used throughout this module::

    n  state            x        (n,)
    m  inputs           u        (m,)
    s  regressor F      F(x)     (s,)
    d  disturbance      w        (d,)
    p  disturbance par. theta1   (p,)      w_bar (d, p)

Control (5)/(15)::

    u = G_hat (K F + Phi (w_bar theta1_hat + theta2_hat))

Update laws (6)-(9) in the Theorem 2.1 form, Q1 and Q2 absorbed into Y and Z
as in the proof of Corollary 2.1, ``V_s'^T = 2 P x``::

    K'          = -1/2 B0^T V_s'^T F^T Y                               (6), (16)
    Phi'        = -1/2 B0^T V_s'^T (w_bar theta1_hat + theta2_hat)^T Z (7), (17)
    theta1_hat' =  1/2 P1^-1 w_bar^T D0^T V_s'^T                       (8), (18)
    theta2_hat' =  1/2 P2^-1 D0^T V_s'^T                               (9), (19)

with ``A_c^T P + P A_c + R = 0`` (25).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from dataclasses import field

import numpy as np

from adaptive_ros.core.matrices import check_hurwitz
from adaptive_ros.core.matrices import check_shape
from adaptive_ros.core.matrices import check_spd
from adaptive_ros.core.matrices import ConfigurationError


@dataclass(frozen=True)
class Robustness:
    """
    Protections against parameter drift, all off by default (the paper's laws).

    sigma : sigma-modification, leakage -sigma * theta added to every law
        (Ioannou & Kokotovic, 1983).
    e_modification : nu of e-modification, leakage -nu |B0^T V_s'^T| * theta
        (Narendra & Annaswamy, 1987).
    projection_bound : M > 0 projects each of K, Phi, theta1_hat, theta2_hat
        back onto the ball of Frobenius norm M after every step (parameter
        projection, Ioannou & Sun, Robust Adaptive Control, 1996, ch. 8).
    dead_zone : no adaptation while |x| <= dead_zone (Peterson & Narendra, 1982).
    """

    sigma: float = 0.0
    e_modification: float = 0.0
    projection_bound: float = 0.0
    dead_zone: float = 0.0
    #: any of the four switched on (derived)
    active: bool = field(init=False, default=False)

    def __post_init__(self):
        for name in ('sigma', 'e_modification', 'projection_bound', 'dead_zone'):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ConfigurationError(name, 'a number >= 0 (0 switches it off)', value)
        object.__setattr__(self, 'active', bool(self.sigma or self.e_modification
                                                or self.projection_bound or self.dead_zone))


@dataclass
class AdaptiveState:
    """
    The adaptive parameters; a copy can be stored and restored.

    K (m, s), Phi (m, d), theta1_hat (p,), theta2_hat (d,). In the law's own
    state the four are views into one vector (see :meth:`packed`), so a copy of
    all of them is one array copy.
    """

    K: np.ndarray
    Phi: np.ndarray
    theta1_hat: np.ndarray
    theta2_hat: np.ndarray
    vector: np.ndarray | None = field(default=None, repr=False, compare=False)

    @classmethod
    def packed(cls, m: int, s: int, d: int, p: int, values=None) -> 'AdaptiveState':
        """Return a state whose fields view one vector [K, Phi, theta1_hat, theta2_hat]."""
        vec = np.zeros(m * s + m * d + p + d)
        if values is not None:
            vec[:] = values
        a, b, c = m * s, m * s + m * d, m * s + m * d + p
        return cls(vec[:a].reshape(m, s), vec[a:b].reshape(m, d), vec[b:c], vec[c:], vec)

    def __deepcopy__(self, memo) -> 'AdaptiveState':
        return self.copy()         # the fields stay views into one vector

    def copy(self) -> 'AdaptiveState':
        if self.vector is not None:
            m, s = self.K.shape
            return AdaptiveState.packed(m, s, self.Phi.shape[1], self.theta1_hat.shape[0],
                                        self.vector)
        return AdaptiveState(self.K.copy(), self.Phi.copy(),
                             self.theta1_hat.copy(), self.theta2_hat.copy())

    def as_vector(self) -> np.ndarray:
        """All parameters in one new vector: K, Phi row-major, then theta1_hat, theta2_hat."""
        if self.vector is not None:
            return self.vector.copy()
        return np.concatenate([self.K.ravel(), self.Phi.ravel(),
                               self.theta1_hat, self.theta2_hat])


class AdaptiveLaw:
    """
    Theorem 2.1 adaptive controller for any n, m, s, d, p.

    Parameters
    ----------
    A_c : (n, n) Hurwitz matrix of the desired closed loop (3)/(14).
    R : (n, n) SPD, right-hand side of the Lyapunov equation (25).
    B0 : (n, m) known input structure (Corollary 2.1).
    Y : (s, s) SPD adaptation gain of K.
    Z : (d, d) SPD adaptation gain of Phi.
    D0 : (n, d) known disturbance structure.
    P1 : (p, p) SPD weight of theta1 (its inverse is the adaptation gain (8)).
    P2 : (d, d) SPD weight of theta2, or None to switch theta2_hat off.
    G_hat : (m, m) known input-gain normaliser of Theorem 2.1 (identity in
        Corollary 2.1).
    K0, Phi0, theta1_0, theta2_0 : initial adaptive parameters (zeros if None).
    names : prefix of the parameter names in error messages.
    robustness : drift protections (:class:`Robustness`); none by default.
    normalisation : mu >= 0 of a normalised adaptation: each sample advances (6)-(9) by
        dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2)) instead of dt, which bounds the step a
        large regressor can take at a slow rate (0: forward Euler, the paper's laws).

    """

    def __init__(self, A_c, R, B0, Y, Z, D0, P1, P2=None, G_hat=None,
                 K0=None, Phi0=None, theta1_0=None, theta2_0=None, names: str = '',
                 robustness: Robustness | None = None, normalisation: float = 0.0):
        self.A_c = np.asarray(A_c, dtype=float)
        n = self.A_c.shape[0] if self.A_c.ndim == 2 else -1
        check_shape(names + 'A_c', self.A_c, (n, n))
        check_hurwitz(names + 'A_c', self.A_c)
        self.B0 = np.asarray(B0, dtype=float).reshape(n, -1)
        m = self.B0.shape[1]
        self.D0 = np.asarray(D0, dtype=float).reshape(n, -1)
        d = self.D0.shape[1]
        self.Y = np.asarray(Y, dtype=float)
        s = self.Y.shape[0] if self.Y.ndim == 2 else -1
        self.P1 = np.asarray(P1, dtype=float)
        p = self.P1.shape[0] if self.P1.ndim == 2 else -1
        self.R = np.asarray(R, dtype=float)
        self.Z = np.asarray(Z, dtype=float)
        for name, mat, size in (('R', self.R, n), ('Y', self.Y, s),
                                ('Z', self.Z, d), ('P1', self.P1, p)):
            check_shape(names + name, mat, (size, size))
            check_spd(names + name, mat)
        self.use_theta2 = P2 is not None
        self.P2 = np.eye(d) if P2 is None else np.asarray(P2, dtype=float)
        check_shape(names + 'P2', self.P2, (d, d))
        check_spd(names + 'P2', self.P2)
        self.G_hat = np.eye(m) if G_hat is None else np.asarray(G_hat, dtype=float).reshape(m, m)
        self.n, self.m, self.s, self.d, self.p = n, m, s, d, p
        self._g_hat = float(self.G_hat[0, 0]) if m == 1 else None

        # scipy.linalg here, not at the top: the simulator, the reference generator and the
        # recorder import this module (through config) without building a law, and the
        # import is a fifth of their start-up.
        from scipy.linalg import solve_continuous_lyapunov

        # (25): A_c^T P + P A_c + R = 0.
        P = solve_continuous_lyapunov(self.A_c.T, -self.R)
        self.P = 0.5 * (P + P.T)
        check_spd('P (solution of the Lyapunov equation (25))', self.P)
        # Constant products of the laws, computed once: with V_s'^T = 2 P x,
        # B0^T V_s'^T = 2 B0^T P x, so the 1/2 and the 2 cancel.
        self._B0tP = self.B0.T @ self.P                      # (m, n)
        self._D0tP = self.D0.T @ self.P                      # (d, n)
        self._BD0tP = np.vstack([self._B0tP, self._D0tP])    # (m + d, n)
        self._gain_products()
        if m == 1:
            # Its scratch is z followed by P x and b, so that one product
            # [D0^T P; P; B0^T P] x lands g, P x and b in place.
            self._make_scratch()
            self._DPB = np.vstack([self._D0tP, self.P, self._B0tP])      # (d + n + 1, n)

        init = AdaptiveState.packed(m, s, d, p)
        for name, value, shape in (('K', K0, (m, s)), ('Phi', Phi0, (m, d)),
                                   ('theta1_hat', theta1_0, (p,)),
                                   ('theta2_hat', theta2_0, (d,))):
            if value is not None and (name != 'theta2_hat' or self.use_theta2):
                getattr(init, name)[...] = np.asarray(value, dtype=float).reshape(shape)
        self.initial_state = init.copy()
        self.state = init
        self._K_Phi = init.vector[:m * (s + d)]     # [K, Phi] row-major: one row each if m = 1
        self.robustness = robustness or Robustness()
        if not (np.isfinite(normalisation) and normalisation >= 0.0):
            raise ConfigurationError(names + 'normalisation', 'a number >= 0 (0 switches it '
                                     'off)', normalisation)
        self.normalisation = float(normalisation)

    def normalised(self, dt: float, F, w_hat, w_bar) -> float:
        """Return the step the laws take: dt, or dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2))."""
        if not self.normalisation:
            return dt
        size = float(F.dot(F)) + float(w_hat.dot(w_hat)) + float(np.sum(w_bar * w_bar))
        return dt / (1.0 + self.normalisation * size)

    def _make_scratch(self) -> None:
        """Make the one-input step's scratch: z, then P x and b, as views into one buffer."""
        n, s, d, p = self.n, self.s, self.d, self.p
        buf = np.zeros(s + d + p + d + n + 1)
        sd, sdp = s + d, s + d + p
        self._z = buf[:sdp + d]
        self._z_top, self._z_F, self._z_w = buf[:sd], buf[:s], buf[s:sd]
        self._z_t1, self._z_g = buf[sd:sdp], buf[sdp:sdp + d]
        self._gPb, self._Px = buf[sdp:], buf[sdp + d:-1]

    def __deepcopy__(self, memo):
        """
        Return a law of its own whose views are views again.

        A plain deep copy copies each view apart, and the fused step would then read a stale
        scratch and a stale [K, Phi].
        """
        new = object.__new__(type(self))
        memo[id(self)] = new
        for key, value in self.__dict__.items():
            setattr(new, key, copy.deepcopy(value, memo))
        new.state, new.initial_state = self.state.copy(), self.initial_state.copy()
        new._K_Phi = new.state.vector[:self.m * (self.s + self.d)]
        if self.m == 1:
            new._make_scratch()
        return new

    def set_gains(self, Y=None, Z=None, P1=None, P2=None) -> None:
        """
        Set new adaptation gains of (6)-(9), each checked as at construction (shape, SPD).

        Only the laws' rates change: the effort (5) depends on the parameters held, so
        it does not jump. Y (s, s), Z (d, d), P1 (p, p), P2 (d, d); None keeps a gain.
        """
        new = {}
        for name, value, size in (('Y', Y, self.s), ('Z', Z, self.d), ('P1', P1, self.p),
                                  ('P2', P2, self.d)):
            if value is not None:
                mat = np.asarray(value, dtype=float)
                check_shape(name, mat, (size, size))
                check_spd(name, mat)
                new[name] = mat
        if 'P2' in new and not self.use_theta2:
            raise ConfigurationError('P2', 'no change: theta2_hat is switched off', 'a P2')
        for name, mat in new.items():
            setattr(self, name, mat)
        self._gain_products()

    def _gain_products(self) -> None:
        """
        Form what the laws use of Y, Z, P1, P2.

        P1^-1, P2^-1, P2^-1 D0^T P and, for one input, the fused step's G (at construction and
        after :meth:`set_gains`).
        """
        self.P1_inv = np.linalg.inv(self.P1)
        self.P2_inv = np.linalg.inv(self.P2)
        self._P2inv_D0tP = self.P2_inv @ self._D0tP          # (d, n)
        if self.m == 1:
            from scipy.linalg import block_diag

            # step_with_lyapunov's one-input path: all of (6)-(9) as one product
            # theta += dt G z with G = blockdiag(Y, Z, P1^-1, P2^-1) (the P2^-1 block zero
            # if theta2 is off) and z = [-b F; -b w_hat; w_bar^T g; g], b = B0^T P x,
            # g = D0^T P x.
            self._G = block_diag(self.Y, self.Z, self.P1_inv,
                                 self.P2_inv if self.use_theta2 else np.zeros((self.d,) * 2))
            self._G_dt, self._dt = self._G, None                         # dt G, for the last dt

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Adaptive parameters back to their initial values."""
        self.state.vector[:] = self.initial_state.vector

    def restore(self, state: AdaptiveState) -> None:
        """Set the adaptive parameters to a stored copy."""
        self.state.vector[:] = state.as_vector()

    # ------------------------------------------------------------------- math
    def check_regressors(self, x, F, w_bar) -> None:
        """Raise ValueError unless x (n,), F (s,), w_bar (d, p)."""
        check_shape('x', np.asarray(x), (self.n,))
        check_shape('F', np.asarray(F), (self.s,))
        check_shape('w_bar', np.asarray(w_bar), (self.d, self.p))

    def V_s(self, x: np.ndarray) -> float:
        """Lyapunov function of the nominal closed loop, V_s = x^T P x."""
        return float(x.dot(self.P.dot(x)))

    def w_hat(self, w_bar: np.ndarray, state: AdaptiveState | None = None) -> np.ndarray:
        """Disturbance estimate w_bar theta1_hat + theta2_hat, (d,)."""
        st = self.state if state is None else state
        return w_bar.dot(st.theta1_hat) + st.theta2_hat

    def effort(self, F: np.ndarray, w_bar: np.ndarray, state: AdaptiveState | None = None,
               w_hat: np.ndarray | None = None) -> np.ndarray:
        """
        Control (5)/(15): u = G_hat (K F + Phi w_hat), (m,).

        ``w_hat``: the disturbance estimate if already computed for this state.
        """
        st = self.state if state is None else state
        if w_hat is None:
            w_hat = self.w_hat(w_bar, st)
        if self.m == 1:      # one input: two dot products, no small-matrix overhead
            return np.array([self._g_hat * (st.K[0].dot(F) + st.Phi[0].dot(w_hat))])
        return self.G_hat.dot(st.K.dot(F) + st.Phi.dot(w_hat))

    def derivatives(self, x, F, w_bar, state: AdaptiveState | None = None) -> AdaptiveState:
        """Right-hand sides of (6)-(9) at (x, F, w_bar), as an AdaptiveState."""
        st = self.state if state is None else state
        b = self._B0tP @ x                                   # = 1/2 B0^T V_s'^T, (m,)
        w_hat = self.w_hat(w_bar, st)
        K_dot = -np.outer(b, F @ self.Y)                     # (6): Y symmetric
        Phi_dot = -np.outer(b, w_hat @ self.Z)               # (7)
        g = self._D0tP @ x                                   # = 1/2 D0^T V_s'^T, (d,)
        theta1_dot = self.P1_inv @ (w_bar.T @ g)             # (8)
        theta2_dot = self._P2inv_D0tP @ x if self.use_theta2 else np.zeros(self.d)  # (9)
        return AdaptiveState(K_dot, Phi_dot, theta1_dot, theta2_dot)

    def advance(self, x, F, w_bar, dt: float, w_hat: np.ndarray | None = None) -> None:
        """
        Advance the parameters from t_k to t_k + dt: forward Euler on (6)-(9).

        Forward Euler is the scheme the figures of doc/examples.md were measured with.
        The drift protections of :class:`Robustness` apply when switched on. The
        same numbers as ``state + dt * derivatives(...)`` to rounding, computed in
        place with the constant products formed once. (The controller's usual path
        is :meth:`step_with_lyapunov`, fused for one input.)
        """
        rb = self.robustness
        if rb.dead_zone > 0.0 and np.linalg.norm(x) <= rb.dead_zone:
            return
        st = self.state
        m = self.m
        bg = self._BD0tP.dot(x)                              # [B0^T P x; D0^T P x]
        g = bg[m:]
        if w_hat is None:
            w_hat = self.w_hat(w_bar, st)
        dt = self.normalised(dt, F, w_hat, w_bar)
        leak = rb.sigma + (rb.e_modification * 2.0 * np.linalg.norm(bg[:m])
                           if rb.e_modification > 0.0 else 0.0)
        if leak > 0.0:
            # sigma-/e-modification: leakage -leak * parameter added to every law.
            st.vector *= 1.0 - dt * leak
        b = dt * bg[:m]
        st.K -= np.outer(b, self.Y.dot(F))                           # (6): Y symmetric
        st.Phi -= np.outer(b, self.Z.dot(w_hat))                     # (7)
        st.theta1_hat += self.P1_inv.dot(w_bar.T.dot(dt * g))        # (8)
        if self.use_theta2:
            st.theta2_hat += self.P2_inv.dot(dt * g)                 # (9)
        if rb.projection_bound > 0.0:
            for name in ('K', 'Phi', 'theta1_hat', 'theta2_hat'):
                value = getattr(st, name)
                norm = np.linalg.norm(value)
                if norm > rb.projection_bound:
                    value *= rb.projection_bound / norm

    def step(self, x, F, w_bar, dt: float, adapt: bool = True) -> np.ndarray:
        """
        One sampled-data step: return u(t_k), then advance the parameters.

        The effort uses the parameters held at t_k. ``adapt=False`` holds them.
        """
        return self.step_with_lyapunov(x, F, w_bar, dt, adapt)[0]

    def step_with_lyapunov(self, x, F, w_bar, dt: float,
                           adapt: bool = True) -> tuple[np.ndarray, float]:
        """
        :meth:`step`, also returning V_s(x): ``(u (m,), V_s)``.

        The same numbers as :meth:`effort`, :meth:`advance` and :meth:`V_s` in turn,
        to rounding. For one input and no drift protection (every example), one
        product [D0^T P; P; B0^T P] x serves (6)-(9) and V_s, and u = G_hat [K, Phi]
        [F; w_hat] is read off the z that (6)-(9) use.
        """
        if self.m != 1 or self.robustness.active:
            w_hat = self.w_hat(w_bar)
            u = self.effort(F, w_bar, w_hat=w_hat)
            if adapt:
                self.advance(x, F, w_bar, dt, w_hat)
            return u, self.V_s(x)
        st = self.state
        np.dot(self._DPB, x, out=self._gPb)                     # g, P x, b
        V_s = float(x.dot(self._Px))
        self._z_F[:] = F
        w_hat = np.dot(w_bar, st.theta1_hat, out=self._z_w)
        if self.use_theta2:
            w_hat += st.theta2_hat
        u = np.array([self._g_hat * float(self._K_Phi.dot(self._z_top))])   # (5)
        if adapt:                                               # advance(), m = 1
            if dt != self._dt:                                  # dt changes only in real time
                self._G_dt, self._dt = dt * self._G, dt
            if self.normalisation:      # the step's dt / (1 + ...), before z overwrites w_hat
                scale = self.normalised(1.0, F, w_hat, w_bar)
            self._z_top *= -float(self._gPb[-1])                # -b [F; w_hat]
            np.dot(self._z_g, w_bar, out=self._z_t1)            # w_bar^T g
            if self.normalisation:
                self._z *= scale
            st.vector += self._G_dt.dot(self._z)                # (6)-(9)
        return u, V_s
