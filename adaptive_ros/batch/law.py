"""
The adaptive law (5)-(9) and its supervision for N trials at once, the trial axis first.

Each trial is an :class:`adaptive_ros.core.controller.AdaptiveController` with its own gains
and initial values (built by the configuration as for one run); this module stacks them and
does their arithmetic on arrays. Shapes: x (N, n), F (N, s), w_bar (N, d, p), u (N, m); the
parameters of each trial are packed as AdaptiveState.as_vector does (K, Phi row-major, then
theta1_hat, theta2_hat), (N, P).
"""

from __future__ import annotations

import numpy as np

from adaptive_ros.core.controller import with_integral


def _stack(values) -> np.ndarray:
    """Return the trials' matrices (N, r, c), or one (r, c) if every trial has the same."""
    out = np.array([np.asarray(v, dtype=float) for v in values])
    return out[0].copy() if (out == out[0]).all() else out


def _shared(w_bar: np.ndarray) -> bool:
    """Return whether ``w_bar`` (N, d, p) is one matrix broadcast over the trials."""
    return w_bar.strides[0] == 0


def _times(M: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return M_t v_t for every trial t, (N, r): one product when M is shared (r, c)."""
    return v @ M.T if M.ndim == 2 else np.einsum('tij,tj->ti', M, v)


def _is_diagonal(M: np.ndarray) -> bool:
    """Return whether the matrix M (r, r) has nothing off its diagonal."""
    return not np.count_nonzero(M - np.diag(np.diag(M)))


def _outer(b: np.ndarray, v: np.ndarray, like: np.ndarray) -> np.ndarray:
    """
    Return b_t v_t^T for every trial, (N, m, k), in the memory layout of ``like``.

    b (N, m), v (N, k). Formed in the layout of the view it is added to (a group of the
    column-major parameters): broadcast into a row-major result, it cost four times as much.
    """
    out = np.empty_like(like)
    return np.multiply(b[:, :, None], v[:, None, :], out=out)


def _transposed_times(w_bar: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Return w_bar_t^T g_t for every trial, (N, p): the sum over d written out (einsum: 2x)."""
    if not w_bar.shape[1]:
        return np.zeros((len(w_bar), w_bar.shape[2]))
    out = w_bar[:, 0, :] * g[:, :1]
    for i in range(1, w_bar.shape[1]):
        out += w_bar[:, i, :] * g[:, i:i + 1]
    return out


class BatchLaw:
    """
    Theorem 2.1's law for N trials: the effort (5), the laws (6)-(9) by forward Euler.

    The same operations as :meth:`AdaptiveLaw.effort` and :meth:`AdaptiveLaw.advance`
    (the drift protections included), per trial; every trial has the same n, m, s, d, p.
    """

    def __init__(self, laws: list):
        first = laws[0]
        dims = {(lw.n, lw.m, lw.s, lw.d, lw.p, lw.use_theta2) for lw in laws}
        if len(dims) != 1:
            raise ValueError(f'trials with different law dimensions: {sorted(dims)}')
        self.n, self.m, self.s, self.d, self.p = first.n, first.m, first.s, first.d, first.p
        self.use_theta2 = first.use_theta2
        self.N = len(laws)
        self.P = _stack(lw.P for lw in laws)                          # (N, n, n)
        self.BD0tP = _stack(lw._BD0tP for lw in laws)                 # (N, m + d, n)
        self.Y, self.Z = _stack(lw.Y for lw in laws), _stack(lw.Z for lw in laws)
        self.P1_inv = _stack(lw.P1_inv for lw in laws)
        self.P2_inv = _stack(lw.P2_inv for lw in laws)
        self.G_hat = _stack(lw.G_hat for lw in laws)                  # (N, m, m)
        rb = [lw.robustness for lw in laws]
        self.sigma = np.array([r.sigma for r in rb])
        self.e_modification = np.array([r.e_modification for r in rb])
        self.projection_bound = np.array([r.projection_bound for r in rb])
        self.dead_zone = np.array([r.dead_zone for r in rb])
        self._dead_zone = bool((self.dead_zone > 0.0).any())
        self._leak = bool((self.sigma > 0.0).any() or (self.e_modification > 0.0).any())
        self._projection = bool((self.projection_bound > 0.0).any())
        self.normalisation = np.array([lw.normalisation for lw in laws])
        self._normalised = bool((self.normalisation > 0.0).any())
        self._fuse()
        self.initial = np.array([lw.initial_state.vector for lw in laws])   # (N, P)
        # column-major, a parameter per column: each group's update runs along the trials
        # on contiguous memory (the one-input laws write each group as one block; the general
        # path's (N, m, s) views keep the trials innermost, and its products are formed in
        # their layout, _outer)
        self.vector = np.array(self.initial, order='F')
        # diagonal gains shared by the trials (every example's): v M is v times the diagonal
        self._diagonals = {name: np.diagonal(M).copy() for name, M in
                           (('Y', self.Y), ('Z', self.Z), ('P1_inv', self.P1_inv),
                            ('P2_inv', self.P2_inv))
                           if M.ndim == 2 and _is_diagonal(M)}
        m, s, d, p = self.m, self.s, self.d, self.p
        ms, md = m * s, m * d
        self._wT_eye = np.vstack([np.zeros((p, d)), np.eye(d)])
        self._ones = np.ones(self.vector.shape[1])
        self._slices = {'K': (0, ms, (m, s)), 'Phi': (ms, ms + md, (m, d)),
                        'theta1_hat': (ms + md, ms + md + p, (p,)),
                        'theta2_hat': (ms + md + p, ms + md + p + d, (d,))}

    def _fuse(self) -> None:
        """
        Form G = blockdiag(Y, Z, P1^-1, P2^-1) when one input and shared gains allow.

        Then (6)-(9) are one product, theta += dt z G with z = [-b F, -b w_hat, w_bar^T g, g]
        per trial (AdaptiveLaw's one-input step, row-wise); the P2^-1 block is zero with
        theta2 off. None where the general path is needed (several inputs, per-trial gains,
        leakage or projection). The batch keeps z's sign in G: z = [b F, b w_hat, ...] and
        G's rows of K and Phi negated, the same products (a negation is exact) one pass fewer.
        """
        self._G = None
        gains = (self.Y, self.Z, self.P1_inv, self.P2_inv)
        if self.m != 1 or self._leak or self._projection or any(g.ndim != 2 for g in gains):
            return
        from scipy.linalg import block_diag
        self._G = block_diag(self.Y, self.Z, self.P1_inv,
                             self.P2_inv if self.use_theta2 else np.zeros((self.d,) * 2))
        s, d = self.s, self.d
        self._G[:s + d] *= -1.0
        self._diagonal = _is_diagonal(self._G)
        self._gains = (None, None)        # (key, dt G): its diagonal as rows, or the matrix
        self._z_columns = (slice(0, s), slice(s, s + d), slice(s + d, s + d + self.p),
                           slice(s + d + self.p, None))

    def _step_gain(self, dt) -> np.ndarray:
        """
        Return dt G for a step of N trials, formed once per period length and N.

        (One run's law forms dt G once per period length too.) With diagonal gains (every
        example's): its diagonal repeated as (N, columns), column-major as z, so that z G is
        one flat product (a row broadcast over the trials costs 2.5 times that); otherwise
        the matrix. ``dt`` None: G itself (the normalised step scales z instead).
        """
        key = (dt, self.N)
        if self._gains[0] != key:
            G = self._G if dt is None else dt * self._G
            if self._diagonal:
                G = np.tile(np.diagonal(G), (self.N, 1)).copy(order='F')
            self._gains = (key, G)
        return self._gains[1]

    def keep(self, idx: np.ndarray) -> None:
        """Keep only the trials ``idx`` (a batch dropping the trials it is done with)."""
        for name in ('P', 'BD0tP', 'Y', 'Z', 'P1_inv', 'P2_inv', 'G_hat'):
            value = getattr(self, name)
            if value.ndim == 3:
                setattr(self, name, value[idx])
        for name in ('sigma', 'e_modification', 'projection_bound', 'dead_zone', 'initial',
                     'normalisation'):
            setattr(self, name, getattr(self, name)[idx])
        self.vector = np.array(self.vector[idx], order='F')
        self.N = len(idx)

    def _gain(self, name: str, v: np.ndarray) -> np.ndarray:
        """Return M_t v_t for gain ``name`` (Y, Z, P1_inv, P2_inv) and every trial, (N, r)."""
        diagonal = self._diagonals.get(name)
        return v * diagonal if diagonal is not None else _times(getattr(self, name), v)

    def group(self, name: str, vector: np.ndarray | None = None) -> np.ndarray:
        """Return the view of parameter group ``name`` of every trial, (N, ...shape)."""
        a, b, shape = self._slices[name]
        v = self.vector if vector is None else vector
        return v[:, a:b].reshape((len(v),) + shape)        # a view: the laws write through it

    def w_hat(self, w_bar: np.ndarray) -> np.ndarray:
        """Return w_bar theta1_hat + theta2_hat, (N, d)."""
        if _shared(w_bar):                   # the trials' common w_bar (the reference's)
            # theta1_hat and theta2_hat end the vector: one product with [w_bar^T; I]
            a = self._slices['theta1_hat'][0]
            M = self._wT_eye                 # [w_bar^T; I], its identity block kept
            M[:self.p] = w_bar[0].T
            # column-major, as the parameters: the laws' products with it keep one layout
            return np.matmul(self.vector[:, a:], M,
                             out=np.empty((len(self.vector), self.d), order='F'))
        return np.einsum('tdp,tp->td', w_bar, self.group('theta1_hat')) \
            + self.group('theta2_hat')

    def effort(self, F: np.ndarray, w_hat: np.ndarray) -> np.ndarray:
        """Return (5): u = G_hat (K F + Phi w_hat), (N, m)."""
        if self.m == 1:                      # K and Phi are rows: two dot products a trial
            s, d, v = self.s, self.d, self.vector
            inner = (np.einsum('ts,ts->t', v[:, :s], F)
                     + np.einsum('td,td->t', v[:, s:s + d], w_hat))[:, None]
            if self.G_hat.ndim == 2:         # one shared gain: exactly the product
                return inner * self.G_hat[0, 0]
        else:
            inner = np.einsum('tms,ts->tm', self.group('K'), F) \
                + np.einsum('tmd,td->tm', self.group('Phi'), w_hat)
        return _times(self.G_hat, inner)

    def sums(self) -> np.ndarray:
        """Return each trial's sum of its parameters, (N,): one product (a row sum costs 5x)."""
        return self.vector @ self._ones

    def V_s(self, x: np.ndarray) -> np.ndarray:
        """Return x^T P x per trial, (N,)."""
        return np.einsum('ti,ti->t', x, _times(self.P, x))

    def advance(self, x, F, w_bar, w_hat, dt: float, adapt: np.ndarray) -> None:
        """Advance the trials where ``adapt`` (N,) bool: forward Euler on (6)-(9)."""
        if self._dead_zone:
            adapt = adapt & ~((self.dead_zone > 0.0)
                              & (np.linalg.norm(x, axis=1) <= self.dead_zone))
        everyone = adapt.all()
        if not everyone and not adapt.any():
            return
        m = self.m
        if self.BD0tP.ndim == 2:             # [B0^T P x; D0^T P x], column-major as x
            bg = (self.BD0tP @ x.T).T
        else:
            bg = _times(self.BD0tP, x)
        g = bg[:, m:]
        if self._normalised:                 # AdaptiveLaw.normalised, per trial: (N, 1)
            size = (np.einsum('ts,ts->t', F, F) + np.einsum('td,td->t', w_hat, w_hat)
                    + np.einsum('tdp,tdp->t', w_bar, w_bar))
            dt = (dt / (1.0 + self.normalisation * size))[:, None]
        if self._G is not None:              # one input: (6)-(9) as one product
            zK, zPhi, z1, z2 = self._z_columns
            b = bg[:, :1]
            z = np.empty((len(x), self._G.shape[0]), order='F')   # in place, no concat
            np.multiply(b, F, out=z[:, zK])
            np.multiply(b, w_hat, out=z[:, zPhi])
            if _shared(w_bar):
                np.matmul(g, w_bar[0], out=z[:, z1])
            else:
                z[:, z1] = np.einsum('tdp,td->tp', w_bar, g)
            z[:, z2] = g
            if self._normalised:                 # dt per trial, (N, 1)
                z *= dt
                G = self._step_gain(None)
            else:
                G = self._step_gain(dt)
            if self._diagonal:                   # each entry's one product, as z G gives it
                z *= G
            else:
                z = z @ G
            if everyone:
                self.vector += z
            else:
                self.vector[adapt] += z[adapt]
            return
        new = self.vector if everyone else self.vector.copy(order='K')   # in place if all adapt
        if self._leak:
            leak = self.sigma + np.where(
                self.e_modification > 0.0,
                self.e_modification * 2.0 * np.linalg.norm(bg[:, :m], axis=1), 0.0)
            leaking = leak > 0.0
            step = dt[leaking, 0] if self._normalised else dt
            new[leaking] *= (1.0 - step * leak[leaking])[:, None]
        b = dt * bg[:, :m]
        K, Phi = self.group('K', new), self.group('Phi', new)
        K -= _outer(b, self._gain('Y', F), K)                                   # (6)
        Phi -= _outer(b, self._gain('Z', w_hat), Phi)                           # (7)
        th1 = self.group('theta1_hat', new)
        th1 += self._gain('P1_inv', _transposed_times(w_bar, dt * g))          # (8)
        if self.use_theta2:
            self.group('theta2_hat', new)[...] += self._gain('P2_inv', dt * g)  # (9)
        bound = self.projection_bound
        if self._projection:
            for name in self._slices:
                v = self.group(name, new).reshape(self.N, -1)
                norm = np.linalg.norm(v, axis=1)
                over = (bound > 0.0) & (norm > bound)
                v[over] *= (bound[over] / norm[over])[:, None]
        if not everyone:
            self.vector[adapt] = new[adapt]


class BatchController:
    """
    N controllers and their supervisors (lock-step): the step of Supervisor.sample per trial.

    ``controllers`` and ``supervisors``: one each per trial (config builders). The structure
    is evaluated for all trials at once when every trial's is the same (type and nominal
    parameters), trial by trial otherwise.
    """

    def __init__(self, controllers: list, supervisors: list):
        self.law = BatchLaw([c.law for c in controllers])
        self.N, m = len(controllers), self.law.m
        first = controllers[0].structure
        same = all(type(c.structure) is type(first) and c.structure.params == first.params
                   for c in controllers)
        self.structure = first if same else None
        self.structures = [c.structure for c in controllers]
        limits = [c.effort_limit for c in controllers]
        self.limit = np.array([np.broadcast_to(np.inf if lim is None else lim, (m,))
                               for lim in limits], dtype=float)
        self._limited = bool(np.isfinite(self.limit).any())
        self.anti_windup = np.array([c.anti_windup for c in controllers])
        self.adapting = np.array([c.adapting for c in controllers])
        self.fault_error_bound = np.array([s.fault_error_bound for s in supervisors])
        self._bounded = bool((self.fault_error_bound > 0.0).any())
        self.dt = np.array([s.dt_ns for s in supervisors])
        if len(set(self.dt.tolist())) != 1:
            raise ValueError('trials with different sample periods run in separate batches')
        self.fault = np.zeros(self.N, dtype=bool)
        self._latched = False                # whether any trial's fault has latched
        self._all_adapting = bool(self.adapting.all())
        self.integral_states = controllers[0].integral_states
        if any(c.integral_states != self.integral_states for c in controllers):
            raise ValueError('trials with different integral_states run in separate batches')
        self.sigma = np.array([c.sigma for c in controllers]).reshape(self.N, -1)

    def keep(self, idx: np.ndarray) -> None:
        """Keep only the trials ``idx``."""
        self.law.keep(idx)
        self.structures = [self.structures[i] for i in idx]
        for name in ('limit', 'anti_windup', 'adapting', 'fault_error_bound', 'dt', 'fault',
                     'sigma'):
            setattr(self, name, getattr(self, name)[idx])
        self.N = len(idx)
        self._latched = bool(self.fault.any())
        self._all_adapting = bool(self.adapting.all())

    def evaluate(self, t, positions, velocities, reference):
        if self.structure is not None:
            return self.structure.evaluate_batch(t, positions, velocities, reference)
        out = [st.evaluate(t, q, w, reference)
               for st, q, w in zip(self.structures, positions, velocities)]
        return tuple(np.array([o[i] for o in out]) for i in range(3))

    def input_gain(self, positions):
        if self.structure is not None:
            return self.structure.input_gain_batch(positions)
        gains = [st.input_gain(q) for st, q in zip(self.structures, positions)]
        return None if gains[0] is None else np.array(gains)

    def sample(self, t_ns: int, positions, velocities, reference, live, params: bool = True):
        """
        Return u (N, m), x (N, n), V_s (N,), the parameters (N, P), saturated, fault (N,).

        What Supervisor.sample returns per trial: the effort from the parameters held, the
        laws advanced (not while faulted, frozen or, with anti-windup, saturated); a fault
        (non-finite effort or parameters, |x| above fault_error_bound) latches zero effort,
        x NaN and the parameters held from that sample on. ``live`` (N,) bool: the trials
        still running (a diverged one is left alone); ``params`` False: None for the
        parameters and V_s (a batch that keeps no record need not copy or form them).
        """
        law = self.law
        dt = float(self.dt[0]) * 1e-9
        x, F, w_bar = self.evaluate(t_ns * 1e-9, positions, velocities, reference)
        k = self.integral_states
        if k:
            error = x[:, :k]
            x, F = with_integral(self.sigma, x, F)
        w_hat = law.w_hat(w_bar)
        u = law.effort(F, w_hat)
        gain = self.input_gain(positions)
        if gain is not None:
            u = np.einsum('tij,tj->ti', gain, u)
        used = law.vector.copy() if params else None
        if self._limited:
            clipped = np.clip(u, -self.limit, self.limit)
            changed = clipped != u                          # NaN counts, as in the clip
            saturated = changed[:, 0].copy()                # any() per trial, a column at a
            for j in range(1, self.law.m):                  # time (a reduce over m costs 3x)
                saturated |= changed[:, j]
            u = clipped
        else:
            saturated = np.zeros(self.N, dtype=bool)
        # the masks' common case (nothing latched, every trial adapting, none saturated)
        # without their arithmetic: the same masks
        running = live & ~self.fault if self._latched else live
        adapt = running if self._all_adapting else running & self.adapting
        if self._limited:
            adapt = adapt & ~(self.anti_windup & saturated)
        law.advance(x, F, w_bar, w_hat, dt, adapt)
        if k:           # AdaptiveController.step: held only where anti-windup holds the laws
            held = self.anti_windup & saturated
            self.sigma[~held] += dt * error[~held]
        # sums, as the supervisor checks (an overflowing sum is a divergence too)
        finite = np.isfinite((u[:, 0] if law.m == 1 else u.sum(axis=1)) + law.sums())
        bound = self.fault_error_bound
        latched = None if finite.all() else running & ~finite
        if self._bounded:
            over = running & (bound > 0.0) & (np.linalg.norm(x, axis=1) > bound)
            latched = over if latched is None else latched | over
        if latched is not None and latched.any():
            self.fault |= latched
            self._latched = True
        faulted = self.fault & live if self._latched else np.zeros(self.N, dtype=bool)
        if faulted.any():
            u[faulted] = 0.0
            x = x.copy()
            x[faulted] = np.nan
            if used is not None:
                used[faulted] = law.vector[faulted]
            saturated = saturated & ~faulted
        return u, x, law.V_s(x) if params else None, used, saturated, faulted


class TrialByTrial:
    """
    N controllers with no batched form (a baseline's), each its own supervisor's step.

    The interface of :class:`BatchController` (``sample``, ``keep``, ``law.n``, ``law.m``,
    ``law.vector``), each trial's step :meth:`Supervisor.sample` itself: one run's numbers
    by construction. A trial not ``live`` (diverged) is left alone: zero effort and state.
    """

    class _Law:
        def __init__(self, controllers):
            first = controllers[0].law
            self.n, self.m = first.n, first.m
            self.controllers = controllers

        @property
        def vector(self) -> np.ndarray:
            return np.array([c.law.state.vector for c in self.controllers])

    def __init__(self, controllers: list, supervisors: list):
        dims = {(c.law.n, c.law.m, c.law.p) for c in controllers}
        if len(dims) != 1:
            raise ValueError(f'trials with different law dimensions: {sorted(dims)}')
        self.controllers, self.supervisors = list(controllers), list(supervisors)
        self.law = self._Law(self.controllers)
        self.N = len(controllers)

    def keep(self, idx: np.ndarray) -> None:
        """Keep only the trials ``idx``."""
        self.controllers = [self.controllers[i] for i in idx]
        self.supervisors = [self.supervisors[i] for i in idx]
        self.law = self._Law(self.controllers)
        self.N = len(idx)

    def sample(self, t_ns: int, positions, velocities, reference, live, params: bool = True):
        """Return what BatchController.sample returns, from each trial's supervisor."""
        law = self.law
        u, x = np.zeros((self.N, law.m)), np.zeros((self.N, law.n))
        V = np.zeros(self.N)
        used = np.zeros((self.N, law.vector.shape[1])) if params else None
        saturated, faulted = np.zeros(self.N, dtype=bool), np.zeros(self.N, dtype=bool)
        for i in np.flatnonzero(live):
            out = self.supervisors[i].sample(t_ns, positions[i], velocities[i], reference)
            u[i], x[i], V[i] = out.u, out.x, out.V_s
            saturated[i], faulted[i] = out.saturated, out.fault
            if params:
                used[i] = out.params
        return u, x, V if params else None, used, saturated, faulted
