"""
The controller's structural knowledge of each example: x, F(x) and w_bar(x, t).

A structure reads named joints and named reference signals and returns

    x      (n,)    the state the Lyapunov function V_s = x^T P x is built on
                   (the tracking error e for the tracking examples, (21)),
    F      (s,)    the regressor of the K F term of (15),
    w_bar  (d, p)  the disturbance regressor of Assumption 2.1 (2).

It never sees the plant's true parameters; only what the paper lets the
controller know (structure, a forcing frequency, nominal values for a map).
"""

from __future__ import annotations

import math

import numpy as np

from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import merge_parameters
from adaptive_ros.core.registry import Parameter
from adaptive_ros.models.two_link import ARM_PARAMETERS
from adaptive_ros.models.two_link import base_parameters
from adaptive_ros.models.two_link import inertia
from adaptive_ros.models.two_link import regressor
from adaptive_ros.models.two_link import regressor_batch
from adaptive_ros.references.signals import ARM_SIGNALS
from adaptive_ros.references.signals import TRAJECTORY_SIGNALS


def common_to_trials(w_bar: np.ndarray, trials: int) -> np.ndarray:
    """
    Return one (d, p) w_bar as (trials, d, p), read-only, without copying (stride 0).

    What ``np.broadcast_to`` returns, built by the array constructor: a third of its cost,
    once per step of a batch.
    """
    w_bar = np.ascontiguousarray(w_bar, dtype=float)
    out = np.ndarray((trials,) + w_bar.shape, float, w_bar, 0, (0,) + w_bar.strides)
    out.flags.writeable = False
    return out


class Structure:
    """
    The base of every structure, the package's and a user's own (``module:Class``).

    A subclass sets, as class or instance attributes:

    - ``joint_names`` (tuple of str): the joints it reads from joint_states, in the order
      :meth:`evaluate` receives them; ``command_joints``: the joints its m efforts go to;
    - ``reference_signals`` (tuple of str): the reference signals it reads, in that order;
    - ``n, s, d, p, m``: the sizes of x, F, w (rows of w_bar), theta1 (columns of w_bar), u;
    - ``position_errors``: how many of x's first entries are position errors, those of the
      first joints of ``joint_names`` in turn (1 by default: x_0 of the first joint), so that
      a run's error is read per joint (:attr:`error_joints`);
    - ``PARAMETERS``: {name: registry.Parameter} it accepts under ``parameters.`` (nominal
      values the paper lets the controller know), read as ``self.params``;

    and implements :meth:`evaluate`; :meth:`G_hat` if its input gain is not the identity,
    :meth:`input_gain` if it depends on the joint positions. The configuration names only a
    subclass of this class; anything else is refused.
    """

    joint_names: tuple = ()
    command_joints: tuple = ()
    reference_signals: tuple = ()
    n = s = d = p = 0
    m = 1
    position_errors = 1
    PARAMETERS: dict = {}

    def __init__(self, parameters: dict | None = None):
        self.params = merge_parameters('structure', self.PARAMETERS, parameters or {})

    @property
    def error_joints(self) -> tuple:
        """Return the joints whose position errors x[:position_errors] are, in that order."""
        return tuple(self.joint_names[:self.position_errors])

    def G_hat(self) -> np.ndarray | None:
        """Known input-gain normaliser of Theorem 2.1, (m, m); None means identity."""
        return None

    def input_gain(self, positions: np.ndarray) -> np.ndarray | None:
        """
        Return a position-dependent input gain (m, m) the effort is multiplied by, or None.

        Called with the positions :meth:`evaluate` received: u = input_gain(q) G_hat (K F +
        Phi w_hat). Theorem 2.1 takes G_hat constant; a gain that follows q (a nominal inertia
        matrix) keeps B G_hat(q) near B0 where a constant one cannot. None (this default):
        the constant G_hat alone.
        """
        return None

    def evaluate(self, t: float, positions: np.ndarray, velocities: np.ndarray,
                 reference: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return x (n,), F (s,), w_bar (d, p) at time t.

        t in s (the structure's time origin is the stamps'), from positions and velocities
        (len(joint_names),) in ``joint_names`` order and reference
        (len(reference_signals),) in ``reference_signals`` order.
        """
        raise NotImplementedError

    def evaluate_batch(self, t: float, positions: np.ndarray, velocities: np.ndarray,
                       reference: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return X (N, n), F (N, s), W_bar (N, d, p): :meth:`evaluate` for N trials at once.

        positions, velocities (N, len(joint_names)); the reference (len(reference_signals),)
        is the trials' common one. This default calls :meth:`evaluate` per trial; the
        package's structures override it with the same arithmetic on arrays (a test holds
        the two equal).
        """
        out = [self.evaluate(t, q, w, reference) for q, w in zip(positions, velocities)]
        return tuple(np.array([o[i] for o in out]) for i in range(3))

    def input_gain_batch(self, positions: np.ndarray) -> np.ndarray | None:
        """Return :meth:`input_gain` for N trials, (N, m, m), or None."""
        if type(self).input_gain is Structure.input_gain:
            return None
        gains = [self.input_gain(q) for q in positions]
        return None if gains[0] is None else np.array(gains)


class VanDerPolStructure(Structure):
    """
    Example A (23): x = [v, v'], F = [x2, x1^2 x2], w_bar = cos(omega t) I_d.

    ``disturbance_dim`` 2 is the paper's choice (theta1 = [0, q], D0 = I_2);
    1 is the scalar matched form of doc/paper.md (D0 = B0).
    """

    joint_names = command_joints = ('oscillator',)
    n, s = 2, 2
    PARAMETERS = {
        'omega': Parameter(2.463, 'known forcing frequency omega, rad/s'),
        'disturbance_dim': Parameter(2, 'd = p: 2 as in the paper (D0 = I), 1 matched (D0 = B0)'),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        k = self.params['disturbance_dim']
        if k not in (1, 2):
            raise ConfigurationError('structure.disturbance_dim', '1 or 2', k)
        self.d = self.p = int(k)
        self._eye = np.eye(self.d)

    def evaluate(self, t, positions, velocities, reference):
        x = np.array([positions[0], velocities[0]])
        F = np.array([x[1], x[0] * x[0] * x[1]])
        return x, F, math.cos(self.params['omega'] * t) * self._eye

    def evaluate_batch(self, t, positions, velocities, reference):
        x = np.stack([positions[:, 0], velocities[:, 0]], axis=1)
        F = np.stack([x[:, 1], x[:, 0] * x[:, 0] * x[:, 1]], axis=1)
        return x, F, common_to_trials(math.cos(self.params['omega'] * t) * self._eye, len(x))


class OneLinkStructure(Structure):
    """
    Example B (28)-(30), corrected (doc/paper.md).

    x = e = [q - q_r, q' - q_r'],  F = e,  w_bar = [[q_r, q_r', cos q, sin q, r]] (d = 1).
    """

    joint_names = command_joints = ('link',)
    reference_signals = ('q_r', 'q_r_dot', 'r')
    n, s, d, p = 2, 2, 1, 5

    def evaluate(self, t, positions, velocities, reference):
        q, qd = positions[0], velocities[0]
        q_r, q_r_dot, r = reference[0], reference[1], reference[2]
        e = np.array([q - q_r, qd - q_r_dot])
        w_bar = np.array([[q_r, q_r_dot, math.cos(q), math.sin(q), r]])
        return e, e.copy(), w_bar

    def evaluate_batch(self, t, positions, velocities, reference):
        q, qd = positions[:, 0], velocities[:, 0]
        q_r, q_r_dot, r = float(reference[0]), float(reference[1]), float(reference[2])
        e = np.stack([q - q_r, qd - q_r_dot], axis=1)
        ones = np.ones_like(q)
        w_bar = np.stack([q_r * ones, q_r_dot * ones, np.cos(q), np.sin(q), r * ones], axis=1)
        return e, e.copy(), w_bar[:, None, :]


class OneLinkArmStructure(Structure):
    """
    Example B's robot as an arm: what a controller that uses a model (the baselines) knows.

    The nominal model is the plant's (26) at the nominal parameters (``parameters``: the
    plant's names, the paper's nominal values), M q'' + F_v q' + g(q) = u with M = m l^2,
    F_v = d and g(q) = m g l cos(q + phi), linear in pi = [m l^2, d, m l cos(phi),
    m l sin(phi)]:

        Y(q, q', a) = [a, q', g cos(q), -g sin(q)]    (g the nominal gravity),

    and, as :class:`adaptive_ros.structures.ArmStructure` forms any arm, x = [q - q_r,
    q' - q_r'], F = x, w_bar = M_hat^-1 Y(q, q', q_r'') (d = 1), input_gain M_hat. The
    reference gives q_r'' (the reference model's ``q_r_ddot``). tests/test_structures.py
    holds Y pi to the plant's equations.
    """

    joint_names = command_joints = ('link',)
    reference_signals = ('q_r', 'q_r_dot', 'q_r_ddot')
    n, s, d, p, m = 2, 2, 1, 4, 1
    PARAMETERS = {
        'm': Parameter(1.0, 'nominal link mass, kg'),
        'l': Parameter(1.0, 'nominal link length, m'),
        'd': Parameter(1.0, 'nominal viscous friction, N m s/rad'),
        'g': Parameter(9.8, 'gravity, m/s^2'),
        'phi': Parameter(math.pi / 6, 'nominal surface tilt phi, rad'),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        p = self.params
        if not (p['m'] > 0.0 and p['l'] > 0.0):
            raise ConfigurationError('structure.m/l', 'positive numbers', (p['m'], p['l']))
        self._M = p['m'] * p['l'] ** 2
        self.theta_hat = np.array([self._M, p['d'], p['m'] * p['l'] * math.cos(p['phi']),
                                   p['m'] * p['l'] * math.sin(p['phi'])])

    def reference_regressor(self, q, v, v_ref, a_ref) -> np.ndarray:
        """Return Y (1, 4) with Y pi = M q_ref'' + F_v q_ref' + g(q) (one joint: no C)."""
        g, q = self.params['g'], float(q[0])
        return np.array([[float(a_ref[0]), float(v_ref[0]), g * math.cos(q), -g * math.sin(q)]])

    def gravity(self, positions) -> np.ndarray:
        """Return the nominal gravity torque g_hat(q) (1,)."""
        zero = np.zeros(1)
        return self.reference_regressor(positions, zero, zero, zero) @ self.theta_hat

    def inertia(self, q) -> np.ndarray:
        """Return M_hat (1, 1): the link's m l^2, the same at every q."""
        return np.array([[self._M]])

    def joint_inertias(self) -> np.ndarray:
        """Return the joint's inertia (1,)."""
        return np.array([self._M])

    def evaluate(self, t, positions, velocities, reference):
        q, qd = positions[0], velocities[0]
        x = np.array([q - reference[0], qd - reference[1]])
        Y = self.reference_regressor(positions, velocities, velocities, reference[2:3])
        return x, x.copy(), Y / self._M

    def input_gain(self, positions):
        return self.inertia(positions)


class FlexibleJointStructure(Structure):
    """
    Example C (37)-(40), corrected (doc/paper.md).

    From link (th1) and motor (th2) measurements and nominal K, I, mgl:
        x = [th1, th1', th1'', th1'''],
        th1''  = (K (th2 - th1) - mgl sin th1) / I,
        th1''' = (K (th2' - th1') - mgl cos th1 th1') / I.
    e = x - [r_d, r_d', r_d'', r_d'''],
    F = [e1, e2, e3, e4, sin x1, x3 cos x1, x2 cos x1, x2^2 sin x1]   (s = 8),
    w_bar: ``linear``    last row [r_d', r_d'', r_d''', r_d''''], other rows zero
                         (d = p = 4, the layout of (38), D0 = I_4): what the derivation
                         leaves over once K_g F gives A_c e is the one term
                         -(K beta/IJ) r_d' - (K/I + K/J) r_d'' - (beta/J) r_d''' - r_d''''
                         of the fourth equation, i.e. this row times a constant theta1;
           ``linear_matched``  the same row as w_bar (1, 4) with D0 = B0 (d = 1, as example
                         B): B G_hat Psi = D0 holds for theta2_hat too;
           ``diagonal``  diag(r_d', r_d'', r_d''', r_d'''')              (d = p = 4, D0 = I_4):
                         disturbances in every equation, three of which no constant theta1
                         can match (kept to compare; the proof does not cover it);
           ``paper``     (38): last row [-sin r_d, r_d' cos r_d, -r_d'' cos r_d,
                         r_d'^2 sin r_d, sin r_d], other rows zero     (d = 4, p = 5).
    G_hat = I J / K (nominal).
    """

    joint_names = ('link', 'motor')
    command_joints = ('motor',)
    reference_signals = TRAJECTORY_SIGNALS
    n, s = 4, 8
    REGRESSORS = {'linear': (4, 4), 'linear_matched': (1, 4), 'diagonal': (4, 4),
                  'paper': (4, 5)}   # (d, p)
    PARAMETERS = {
        'I': Parameter(0.00067478, 'nominal link inertia used by the state map and G_hat'),
        'J': Parameter(0.007362, 'nominal motor inertia used by G_hat'),
        'K': Parameter(3.0, 'nominal joint stiffness used by the state map and G_hat'),
        'mgl': Parameter(0.5, 'nominal gravity torque coefficient used by the state map'),
        'regressor': Parameter('linear', "w_bar: 'linear' (the row the derivation leaves, "
                               "last row, d = 4), 'linear_matched' (that row, d = 1, D0 = B0), "
                               "'diagonal' (d = 4) or 'paper' (38)"),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        kind = self.params['regressor']
        if kind not in self.REGRESSORS:
            raise ConfigurationError('structure.regressor', f'one of {sorted(self.REGRESSORS)}',
                                     kind)
        self.d, self.p = self.REGRESSORS[kind]
        self._kind = kind

    def G_hat(self):
        p = self.params
        return np.array([[p['I'] * p['J'] / p['K']]])

    def evaluate(self, t, positions, velocities, reference):
        p = self.params
        th1, th2 = float(positions[0]), float(positions[1])
        w1, w2 = float(velocities[0]), float(velocities[1])
        s1, c1 = math.sin(th1), math.cos(th1)
        x3 = (p['K'] * (th2 - th1) - p['mgl'] * s1) / p['I']
        x4 = (p['K'] * (w2 - w1) - p['mgl'] * c1 * w1) / p['I']
        r = reference.tolist()
        e = [th1 - r[0], w1 - r[1], x3 - r[2], x4 - r[3]]
        F = np.array(e + [s1, x3 * c1, w1 * c1, w1 * w1 * s1])
        return np.array(e), F, self._w_bar(r)

    def _w_bar(self, r: list) -> np.ndarray:
        """Return w_bar (d, p) of the reference r = [r_d, r_d', ..., r_d''''] (floats)."""
        if self._kind == 'linear':
            w_bar = np.zeros((4, 4))
            w_bar[3] = r[1:5]
        elif self._kind == 'linear_matched':
            w_bar = np.array([r[1:5]])
        elif self._kind == 'diagonal':
            w_bar = np.zeros((4, 4))
            w_bar.flat[::5] = r[1:5]
        else:
            sr, cr = math.sin(r[0]), math.cos(r[0])
            w_bar = np.zeros((4, 5))
            w_bar[3] = [-sr, r[1] * cr, -r[2] * cr, r[1] * r[1] * sr, sr]
        return w_bar

    def evaluate_batch(self, t, positions, velocities, reference):
        p = self.params
        th1, th2 = positions[:, 0], positions[:, 1]
        w1, w2 = velocities[:, 0], velocities[:, 1]
        s1, c1 = np.sin(th1), np.cos(th1)
        x3 = (p['K'] * (th2 - th1) - p['mgl'] * s1) / p['I']
        x4 = (p['K'] * (w2 - w1) - p['mgl'] * c1 * w1) / p['I']
        r = reference.tolist()
        # F written column by column (e its first four: a view), no stack or concatenate:
        # the same operations per element as evaluate
        F = np.empty((len(th1), 8), order='F')
        for k, (a, b) in enumerate(((th1, r[0]), (w1, r[1]), (x3, r[2]), (x4, r[3]))):
            np.subtract(a, b, out=F[:, k])
        F[:, 4] = s1
        np.multiply(x3, c1, out=F[:, 5])
        np.multiply(w1, c1, out=F[:, 6])
        np.multiply(w1 * w1, s1, out=F[:, 7])
        w_bar = self._w_bar(r)          # the trials' common reference: formed once, broadcast
        return F[:, :4], F, common_to_trials(w_bar, len(F))


class TwoLinkStructure(Structure):
    """
    Example D: the two-link arm (models.two_link) tracking q_r, from a nominal model.

    With M_hat(q) and the regressor Y of the nominal base parameters a_hat:
        x = [e1, e2, e1', e2'],  e = q - q_r,  F = x  (s = 4),
        w_bar = M_hat(q)^-1 Y(q, q', q_r'')        (d = 2, p = 7),
        input_gain(q) = M_hat(q),  B0 = D0 = [0; I2].
    With tau = M_hat(q) v and M = M_hat, e'' = v + w with w = -M_hat^-1 Y a = w_bar theta1,
    theta1 = -a: K_g = [-Kp I, -Kd I], Phi* = -I, theta1* = -a match exactly. A payload (or
    any M != M_hat) leaves e'' = M^-1 M_hat v - M^-1 Y a: B G(q) is M^-1 M_hat, near I but
    not constant, and the disturbance only near w_bar theta1 (doc/paper.md, example D).
    """

    joint_names = command_joints = ('shoulder', 'elbow')
    reference_signals = ARM_SIGNALS
    n, s, d, p, m = 4, 4, 2, 7, 2
    position_errors = 2
    PARAMETERS = {name: Parameter(spec.default, 'nominal ' + spec.description)
                  for name, spec in ARM_PARAMETERS.items()}

    def __init__(self, parameters=None):
        super().__init__(parameters)
        self.a_hat = base_parameters(self.params)
        self._last_inertia = None        # (positions, M_hat entries) of the last batch

    def input_gain(self, positions):
        m11, m12, m22 = inertia(self.a_hat, float(positions[1]))
        return np.array([[m11, m12], [m12, m22]])

    def evaluate(self, t, positions, velocities, reference):
        q1, q2 = float(positions[0]), float(positions[1])
        w1, w2 = float(velocities[0]), float(velocities[1])
        r = reference.tolist()
        x = np.array([q1 - r[0], q2 - r[3], w1 - r[1], w2 - r[4]])
        m11, m12, m22 = inertia(self.a_hat, q2)
        det = m11 * m22 - m12 * m12
        M_inv = np.array([[m22, -m12], [-m12, m11]]) / det
        return x, x.copy(), M_inv @ regressor(q1, q2, w1, w2, r[2], r[5])

    def input_gain_batch(self, positions):
        # M_hat of the positions evaluate_batch was just given: formed there (the batch asks
        # for both at each sample), held with the very array it came from
        if self._last_inertia is not None and self._last_inertia[0] is positions:
            m11, m12, m22 = self._last_inertia[1]
        else:
            m11, m12, m22 = inertia(self.a_hat, positions[:, 1], np)
        out = np.empty((len(m11), 2, 2))         # entry by entry (nested stacks cost 2.4x)
        out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = m11, m12, m12, m22
        return out

    def evaluate_batch(self, t, positions, velocities, reference):
        q1, q2 = positions[:, 0], positions[:, 1]
        w1, w2 = velocities[:, 0], velocities[:, 1]
        r = reference.tolist()
        x = np.empty((4, len(q1))).T            # column-major, as the batched law's arrays
        np.subtract(q1, r[0], out=x[:, 0])
        np.subtract(q2, r[3], out=x[:, 1])
        np.subtract(w1, r[1], out=x[:, 2])
        np.subtract(w2, r[4], out=x[:, 3])
        c2 = np.cos(q2)                          # once, for M_hat and Y
        m11, m12, m22 = inertia(self.a_hat, q2, np, c2)
        self._last_inertia = (positions, (m11, m12, m22))
        det = m11 * m22 - m12 * m12
        Y = regressor_batch(q1, q2, w1, w2, r[2], r[5], c2)
        # M_hat^-1 Y by hand, the 2 x 2 product's terms in evaluate's order
        i11, i12, i22 = (m22 / det)[:, None], (-m12 / det)[:, None], (m11 / det)[:, None]
        w_bar = np.empty((2, 7, len(q1))).transpose(2, 0, 1)     # Y's layout
        w_bar[:, 0] = i11 * Y[:, 0] + i12 * Y[:, 1]
        w_bar[:, 1] = i12 * Y[:, 0] + i22 * Y[:, 1]
        return x, x.copy(order='F'), w_bar


STRUCTURES = {
    'van_der_pol': VanDerPolStructure,
    'one_link': OneLinkStructure,
    'one_link_arm': OneLinkArmStructure,
    'flexible_joint': FlexibleJointStructure,
    'two_link': TwoLinkStructure,
}
