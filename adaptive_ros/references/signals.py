"""
Reference signals, each a pure function of time (so any process can sample any t).

A reference publishes the named signals in ``signals``; ``sample(t)`` returns
their values at t seconds as an array (len(signals),).
"""

from __future__ import annotations

import math

import numpy as np

from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import merge_parameters
from adaptive_ros.core.registry import Parameter

#: r_d and its first four derivatives, the signals a tracking structure reads.
TRAJECTORY_SIGNALS = ('r_d', 'r_d_1', 'r_d_2', 'r_d_3', 'r_d_4')


class Reference:
    """
    The base of every reference, the package's and a user's own (``module:Class``).

    A subclass sets ``signals`` (tuple of str: the names it publishes, in order) and
    ``PARAMETERS`` ({name: registry.Parameter}, read as ``self.params``), and implements
    :meth:`sample`, a pure function of time (any process may sample any t, in any order).
    """

    signals: tuple = ()
    PARAMETERS: dict = {}

    def __init__(self, parameters: dict | None = None):
        self.params = merge_parameters('reference', self.PARAMETERS, parameters or {})

    def sample(self, t: float) -> np.ndarray:
        """Return the signals' values at t seconds, (len(signals),)."""
        raise NotImplementedError


class NoReference(Reference):
    """Regulation to the origin: no signal."""

    def sample(self, t):
        return np.zeros(0)


class Constant(Reference):
    """r_d = value, derivatives zero."""

    signals = TRAJECTORY_SIGNALS
    PARAMETERS = {'value': Parameter(0.0, 'set point, rad')}

    def sample(self, t):
        return np.array([self.params['value'], 0.0, 0.0, 0.0, 0.0])


class Step(Reference):
    """r_d = initial before ``time``, final from it on (derivatives zero, impulses omitted)."""

    signals = TRAJECTORY_SIGNALS
    PARAMETERS = {
        'initial': Parameter(0.0, 'value before the step, rad'),
        'final': Parameter(1.0, 'value after the step, rad'),
        'time': Parameter(0.0, 'step time, s'),
    }

    def sample(self, t):
        p = self.params
        return np.array([p['final'] if t >= p['time'] else p['initial'], 0.0, 0.0, 0.0, 0.0])


class Sine(Reference):
    """r_d = offset + amplitude sin(omega t + phase), with analytic derivatives."""

    signals = TRAJECTORY_SIGNALS
    PARAMETERS = {
        'amplitude': Parameter(1.0, 'amplitude, rad'),
        'omega': Parameter(1.0, 'angular frequency, rad/s'),
        'phase': Parameter(0.0, 'phase, rad'),
        'offset': Parameter(0.0, 'offset, rad'),
    }

    def sample(self, t):
        p = self.params
        a, w = p['amplitude'], p['omega']
        s, c = math.sin(w * t + p['phase']), math.cos(w * t + p['phase'])
        return np.array([p['offset'] + a * s, a * w * c, -a * w ** 2 * s,
                         -a * w ** 3 * c, a * w ** 4 * s])


class ReferenceModel(Reference):
    """
    Second-order reference model (27), q_r'' = -a0 q_r - a1 q_r' + r, r = A sin(omega t).

    Solved exactly: x_r(t) = e^{A t} (x_r(0) - x_p(0)) + x_p(t), with x_p the
    sinusoidal steady state and e^{A t} of A = [[0, 1], [-a0, -a1]] in closed form
    (:func:`expm_companion`). Publishes q_r, q_r_dot, r and q_r_ddot (27) itself (what a
    controller that follows q_r'' reads: the baselines'; the paper's structure does not).
    """

    signals = ('q_r', 'q_r_dot', 'r', 'q_r_ddot')
    PARAMETERS = {
        'a0': Parameter(16.0, 'stiffness of (27) (16 in the paper)'),
        'a1': Parameter(8.0, 'damping of (27) (8 in the paper)'),
        'r_amplitude': Parameter(1.0, 'amplitude of r = A sin(omega t)'),
        'r_omega': Parameter(20.0, 'frequency of r, rad/s (20 in the paper)'),
        'q_r0': Parameter(0.0, 'q_r(0), rad'),
        'q_r_dot0': Parameter(0.0, "q_r'(0), rad/s"),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        p = self.params
        if p['a0'] <= 0.0 or p['a1'] <= 0.0:
            raise ConfigurationError('reference.a0/a1', 'positive numbers (a stable model)',
                                     (p['a0'], p['a1']))
        w = p['r_omega']
        self._H = p['r_amplitude'] / complex(p['a0'] - w * w, p['a1'] * w)
        xp0, xp1 = self._particular(0.0)
        self._x0 = (p['q_r0'] - xp0, p['q_r_dot0'] - xp1)

    def _particular(self, t) -> tuple:
        """Return the sinusoidal steady state (q_r, q_r'), floats (NumPy scalars cost here)."""
        w = self.params['r_omega']
        z = self._H * complex(math.cos(w * t), math.sin(w * t))
        return z.imag, (1j * w * z).imag

    def sample(self, t):
        p = self.params
        E = expm_companion(p['a0'], p['a1'], t)
        xp = self._particular(t)
        x0, x1 = self._x0
        q_r = E[0][0] * x0 + E[0][1] * x1 + xp[0]
        q_r_dot = E[1][0] * x0 + E[1][1] * x1 + xp[1]
        r = p['r_amplitude'] * math.sin(p['r_omega'] * t)
        return np.array([q_r, q_r_dot, r, -p['a0'] * q_r - p['a1'] * q_r_dot + r])


def expm_companion(a0: float, a1: float, t: float) -> tuple:
    """
    e^{A t} for A = [[0, 1], [-a0, -a1]], as rows ((e00, e01), (e10, e11)).

    With lam = -a1/2 and delta^2 = a1^2/4 - a0, e^{A t} = e^{lam t} (c I + s (A - lam I)),
    c = cosh(delta t), s = sinh(delta t)/delta (overdamped), c = cos, s = sin/|delta|
    (underdamped), c = 1, s = t (critically damped, the paper's a0 = 16, a1 = 8).
    """
    h = 0.5 * a1
    disc = h * h - a0
    if disc > 0.0:
        dl = math.sqrt(disc)
        c, s = math.cosh(dl * t), math.sinh(dl * t) / dl
    elif disc < 0.0:
        dl = math.sqrt(-disc)
        c, s = math.cos(dl * t), math.sin(dl * t) / dl
    else:
        c, s = 1.0, t
    e = math.exp(-h * t)
    return ((e * (c + s * h), e * s), (-e * s * a0, e * (c - s * h)))


class FlexibleJointTrajectory(Reference):
    """
    The piecewise smooth-velocity move (41)-(42), read as doc/paper.md does.

    r_d = (V_m/2)(t - (T_a/pi) sin(pi t/T_a))                          0 <= t < T_a
          V_m (t - T_a/2)                                              T_a <= t < T_b
          (V_m/2)(t + (T_3/pi) sin(pi (t - T_b)/T_3)) + V_m (T_b - T_a)/2,  T_b <= t < T_c
          V_m (T_c + T_b - T_a)/2                                      t >= T_c
    with T_3 = T_c - T_b. Derivatives up to the fourth are analytic on each piece
    (r_d''' jumps at 0, T_a, T_b, T_c; the impulses of r_d'''' are not represented).
    ``cycles`` > 0 repeats it as a robot repeats a task: the move, a rest of ``hold_time``,
    the same move back (r_d(T_c) - r_d), a rest, ``cycles`` times, then at rest at 0.
    """

    signals = TRAJECTORY_SIGNALS
    PARAMETERS = {
        'V_m': Parameter(2.38, 'cruise velocity V_m, rad/s'),
        'T_a': Parameter(0.333, 'end of the acceleration, s'),
        'T_b': Parameter(0.666, 'start of the deceleration, s'),
        'T_c': Parameter(0.999, 'end of the move, s'),
        'cycles': Parameter(0, "out-and-back cycles, then at rest at 0 (0: the paper's one "
                            'move, then at rest at its end)'),
        'hold_time': Parameter(0.5, 'with cycles > 0: rest after each move, s'),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        p = self.params
        if not 0.0 < p['T_a'] <= p['T_b'] < p['T_c']:
            raise ConfigurationError('reference.T_a/T_b/T_c', '0 < T_a <= T_b < T_c',
                                     (p['T_a'], p['T_b'], p['T_c']))
        if p['cycles'] < 0 or p['hold_time'] < 0.0:
            raise ConfigurationError('reference.cycles/hold_time', 'cycles >= 0, hold_time >= 0',
                                     (p['cycles'], p['hold_time']))
        self._end = self._move(p['T_c'])       # at rest at the move's end: [r_d(T_c), 0, ...]

    def sample(self, t):
        p = self.params
        if p['cycles'] == 0:
            return self._move(t)
        leg = p['T_c'] + p['hold_time']
        if not 0.0 <= t < 2.0 * leg * p['cycles']:
            return np.zeros(5)
        c = math.fmod(t, 2.0 * leg)
        return self._move(c) if c < leg else self._end - self._move(c - leg)

    def _move(self, t):
        """Return [r_d, r_d', r_d'', r_d''', r_d''''] of the single move (41)-(42) at t."""
        p = self.params
        vh, ta, tb, tc = 0.5 * p['V_m'], p['T_a'], p['T_b'], p['T_c']
        if t < 0.0:
            return np.zeros(5)
        if t < ta:
            a = math.pi / ta
            s, c = math.sin(a * t), math.cos(a * t)
            return np.array([vh * (t - s / a), vh * (1.0 - c), vh * a * s,
                             vh * a * a * c, -vh * a ** 3 * s])
        if t < tb:
            return np.array([2.0 * vh * (t - 0.5 * ta), 2.0 * vh, 0.0, 0.0, 0.0])
        if t < tc:
            a = math.pi / (tc - tb)
            s, c = math.sin(a * (t - tb)), math.cos(a * (t - tb))
            return np.array([vh * (t + s / a) + vh * (tb - ta), vh * (1.0 + c), -vh * a * s,
                             -vh * a * a * c, vh * a ** 3 * s])
        return np.array([vh * (tc + tb - ta), 0.0, 0.0, 0.0, 0.0])


#: Per joint of a two-joint move: position, velocity and acceleration.
ARM_SIGNALS = ('q1_r', 'q1_r_dot', 'q1_r_ddot', 'q2_r', 'q2_r_dot', 'q2_r_ddot')


def minimum_jerk(tau: float) -> tuple:
    """
    Return s, ds/dtau, d2s/dtau2 of the minimum-jerk blend s = 10 tau^3 - 15 tau^4 + 6 tau^5.

    It rises from 0 to 1 over tau in [0, 1] with zero velocity and acceleration at both ends.
    """
    t2 = tau * tau
    return (t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - tau) ** 2,
            60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau))


def cycle_blend(t: float, T: float, hold: float, cycles: int) -> tuple:
    """
    Return the blend b(t) from 0 (the start) to 1 (the goal) and its first two derivatives.

    Out over ``T`` (a minimum-jerk leg), a hold of ``hold``, back over ``T``, a hold;
    ``cycles`` of them, then 0. Position, velocity and acceleration are continuous.
    """
    period = 2.0 * (T + hold)
    b = db = ddb = 0.0
    if 0.0 < t < cycles * period:
        c = math.fmod(t, period)
        if c < T:
            b, db, ddb = minimum_jerk(c / T)
        elif c < T + hold:
            b = 1.0
        elif c < 2.0 * T + hold:
            s, ds, dds = minimum_jerk((c - T - hold) / T)
            b, db, ddb = 1.0 - s, -ds, -dds
    return b, db / T, ddb / (T * T)


class PointToPoint(Reference):
    """
    Two joints moved together from start to goal and back, each leg a minimum-jerk blend.

    One cycle: out over ``move_time``, hold ``hold_time``, back over ``move_time``, hold
    ``hold_time``; ``cycles`` of them, then at rest at the start. Position, velocity and
    acceleration are continuous (the jerk jumps at the ends of each leg). Publishes
    ARM_SIGNALS: q1_r, q1_r_dot, q1_r_ddot, then the same of joint 2.
    """

    signals = ARM_SIGNALS
    PARAMETERS = {
        'start_1': Parameter(-1.0, 'joint 1 start (and end) position, rad'),
        'goal_1': Parameter(1.0, 'joint 1 goal position, rad'),
        'start_2': Parameter(1.0, 'joint 2 start (and end) position, rad'),
        'goal_2': Parameter(-1.0, 'joint 2 goal position, rad'),
        'move_time': Parameter(1.5, 'duration of each leg, s'),
        'hold_time': Parameter(0.5, 'rest at the goal and at the start, s'),
        'cycles': Parameter(1, 'out-and-back cycles (then at rest at the start)'),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        p = self.params
        if p['move_time'] <= 0.0 or p['hold_time'] < 0.0 or p['cycles'] < 0:
            raise ConfigurationError('reference.move_time/hold_time/cycles',
                                     'move_time > 0, hold_time >= 0, cycles >= 0',
                                     (p['move_time'], p['hold_time'], p['cycles']))

    def sample(self, t):
        p = self.params
        b, db, ddb = cycle_blend(t, p['move_time'], p['hold_time'], p['cycles'])
        out = []
        for start, goal in ((p['start_1'], p['goal_1']), (p['start_2'], p['goal_2'])):
            span = goal - start
            out += [start + span * b, span * db, span * ddb]
        return np.array(out)


class JointMove(Reference):
    """
    Any number of joints moved together from start to goal and back, minimum-jerk legs.

    ``start`` and ``goal`` list one position per joint; one cycle is out over ``move_time``,
    a hold of ``hold_time``, back over ``move_time``, a hold; ``cycles`` of them, then at rest
    at the start. Publishes q<j>_r, q<j>_r_dot, q<j>_r_ddot for j = 1..N (point_to_point's
    signals for N joints): every joint moving at once, as a robot's test move does.
    """

    PARAMETERS = {
        'start': Parameter(None, "each joint's start (and end) position, rad", 'double_array'),
        'goal': Parameter(None, "each joint's goal position, rad", 'double_array'),
        'move_time': Parameter(1.0, 'duration of each leg, s'),
        'hold_time': Parameter(0.5, 'rest at the goal and at the start, s'),
        'cycles': Parameter(1, 'out-and-back cycles (then at rest at the start)'),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        p = self.params
        if not p['start'] or p['goal'] is None or len(p['goal']) != len(p['start']):
            raise ConfigurationError('reference.start/goal', 'a position per joint in each, '
                                     'as many goals as starts', (p['start'], p['goal']))
        if p['move_time'] <= 0.0 or p['hold_time'] < 0.0 or p['cycles'] < 0:
            raise ConfigurationError('reference.move_time/hold_time/cycles',
                                     'move_time > 0, hold_time >= 0, cycles >= 0',
                                     (p['move_time'], p['hold_time'], p['cycles']))
        self.start = np.array(p['start'], dtype=float)
        self.span = np.array(p['goal'], dtype=float) - self.start
        self.signals = tuple(f'q{j}_r{suffix}' for j in range(1, len(self.start) + 1)
                             for suffix in ('', '_dot', '_ddot'))

    def sample(self, t):
        b, db, ddb = cycle_blend(t, self.params['move_time'], self.params['hold_time'],
                                 self.params['cycles'])
        out = np.empty((len(self.start), 3))
        out[:, 0] = self.start + self.span * b
        out[:, 1] = self.span * db
        out[:, 2] = self.span * ddb
        return out.ravel()


REFERENCES = {
    'none': NoReference,
    'constant': Constant,
    'step': Step,
    'sine': Sine,
    'reference_model': ReferenceModel,
    'flexible_joint_trajectory': FlexibleJointTrajectory,
    'point_to_point': PointToPoint,
    'joint_move': JointMove,
}
