"""
The safety logic around the controller, apart from ROS: one object for every way of running.

A :class:`Supervisor` answers joint states with efforts. It pairs a state with
the reference of its stamp (lock-step) or with the latest one (real time,
``max_input_age``), answers a repeated stamp with the same command, gives the
safe effort (``stale_policy``: ``hold`` the last or ``zero``) for a rejected or
stale input, latches a fault (a non-finite effort or adaptive parameter, or
|x| above ``fault_error_bound``: zero effort until :meth:`reset`), and commands
zero effort when no state came for ``watchdog_timeout`` (:meth:`watchdog`).
The effort limit and anti-windup are the controller's (core.controller).

The net (``net_saturated_for``, ``net_error_bound``; 0 switches each off) watches what a
plant outside the envelope the gains were made for shows first: an effort at its limit for
longer than ``net_saturated_for`` seconds at a stretch, or a position error beyond
``net_error_bound``. It trips once, logs why, sets the ``net`` flag of ~/state and, with
``net_reaction`` 'freeze', holds the adaptive parameters from the next sample on (the law
goes on with the estimates it had: what the paper's laws (6)-(9) do with a zero gain),
until :meth:`reset`. Unlike a fault, it keeps the arm under control: a fault commands zero.

The adaptive_controller node feeds it from its subscriptions and publishes
what it answers; the offline loop (loop.py) calls :meth:`sample` with each
paired sample. Times are integer nanoseconds (stamps) and seconds of a
monotonic clock (``now``, for the watchdog), both given by the caller.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from dataclasses import replace
import logging
from math import isfinite
from math import nan
import time
from typing import Callable

import numpy as np

from adaptive_ros.core.controller import AdaptiveController
from adaptive_ros.core.controller import sample_period
from adaptive_ros.core.standby import Handover

STALE_POLICIES = ('hold', 'zero')
#: Where the structure's time t starts: at the first state answered ('first_state': a robot's
#: epoch stamps and a simulator's stamps from zero give the same t), or at stamp 0 ('stamp').
TIME_ORIGINS = ('first_state', 'stamp')
#: Real time: the reference a state is answered with (Supervisor's ``reference_timing``).
REFERENCE_TIMINGS = ('latest', 'extrapolate')
#: the flags at the end of the ~/state vector
STATE_FLAGS = ('saturated', 'fault', 'net')
#: What the net does when it trips (Supervisor's ``net_reaction``).
NET_REACTIONS = ('freeze', 'log')
_CACHE = 64   # stamps remembered for pending states, references and answers


def adaptive_state_names(law) -> tuple:
    """Labels of AdaptiveState.as_vector() entries: K_i_j, Phi_i_j, theta1_hat_i, theta2_hat_i."""
    names = [f'K_{i}_{j}' for i in range(law.m) for j in range(law.s)]
    names += [f'Phi_{i}_{j}' for i in range(law.m) for j in range(law.d)]
    names += [f'theta1_hat_{i}' for i in range(law.p)]
    names += [f'theta2_hat_{i}' for i in range(law.d)]
    return tuple(names)


def state_labels(adaptive_names, n: int, integral_states: int = 0,
                 error_joints=()) -> list[str]:
    """
    Names of the ~/state vector: adaptive parameters, V_s, x, the flags, then t.

    x (n,) is sigma_0..sigma_{k-1} (the integral states, k = ``integral_states``), then the
    structure's x: its first entries the position errors of ``error_joints``, named
    e_<joint> (the structure's ``error_joints``), the others x_<i> (i their index in the
    structure's x); t is the structure's time (s since its origin, NaN where the law did not
    step), from which a controller taking over (core.standby) has the origin.
    """
    k, errors = integral_states, len(error_joints)
    return [*adaptive_names, 'V_s', *(f'sigma_{i}' for i in range(k)),
            *(f'e_{joint}' for joint in error_joints),
            *(f'x_{i}' for i in range(errors, n - k)), *STATE_FLAGS, 't']


def state_vector(adaptive, V_s: float, x, saturated: bool, fault: bool,
                 t: float = nan, net: bool = False) -> np.ndarray:
    """Return the ~/state values in the order of :func:`state_labels`."""
    return np.concatenate([adaptive, [V_s], x, [float(saturated), float(fault), float(net),
                                                t]])


class RejectedInput(Exception):
    """An input that cannot be used (a missing joint, short arrays): its reason."""


@dataclass
class Command:
    """
    The answer to one state: effort u (m,) and what ~/state reports with it.

    kind: ``control`` (the law stepped), ``repeat`` (a stamp answered before),
    ``rejected``, ``stale``, ``fault``, ``watchdog`` or ``inactive`` (the safe effort). x (n,)
    and V_s are NaN where the law did not step; params (P,) are the adaptive
    parameters that gave u (held ones otherwise); t the structure's time it was evaluated
    at (NaN where the law did not step); net: the net has tripped.
    """

    t_ns: int
    u: np.ndarray
    x: np.ndarray
    V_s: float
    params: np.ndarray
    saturated: bool
    fault: bool
    kind: str
    t: float = nan
    net: bool = False

    def state(self) -> np.ndarray:
        """Return the ~/state vector (:func:`state_vector`)."""
        return state_vector(self.params, self.V_s, self.x, self.saturated, self.fault, self.t,
                            self.net)


class LogThrottle:
    """
    Let a repeated kind of message through at most once per ``period`` s of ``clock``.

    ``throttle(key)`` is True when a message of kind ``key`` may be logged now. A fault and
    the watchdog come once per event anyway and always pass.
    """

    ONCE_PER_EVENT = ('fault', 'watchdog', 'net')

    def __init__(self, period: float = 1.0, clock: Callable[[], float] = time.monotonic):
        self.period, self.clock = period, clock
        self._last: dict[str, float] = {}

    def __call__(self, key: str) -> bool:
        if key in self.ONCE_PER_EVENT:
            return True
        now = self.clock()
        if now - self._last.get(key, -float('inf')) < self.period:
            return False
        self._last[key] = now
        return True


def python_log() -> Callable[[str, str, str], None]:
    """Return a ``log(level, message, key)`` to Python's logging, throttled by key."""
    throttle = LogThrottle()
    logger = logging.getLogger('adaptive_ros.supervisor')

    def log(level: str, message: str, key: str) -> None:
        if throttle(key):
            logger.log({'debug': 10, 'info': 20, 'warning': 30, 'error': 40}[level], message)
    return log


class Supervisor:
    """
    Stamp pairing, stale inputs, the fault latch and the watchdog around a controller.

    Parameters
    ----------
    controller : the AdaptiveController (its effort limit and anti-windup apply).
    sample_period_ns : nominal sample period.
    lock_step : pair each state with the reference of its stamp; otherwise the
        latest reference, if not older than ``max_input_age``.
    stale_policy, max_input_age, watchdog_timeout, fault_error_bound : as the
        node's parameters of these names (seconds; 0 switches the last two off).
    duration_ns : the run's length; states that stop after it are a clean end.
    time_origin : 'first_state' (default) or 'stamp' (:data:`TIME_ORIGINS`): the structure
        evaluates at t = (stamp - origin) seconds, the origin the stamp of the first sample
        the law steps at, or 0. Kept through ~/reset (the robot's clock goes on).
    reference_timing : real time, :data:`REFERENCE_TIMINGS`: 'latest' answers a state with
        the latest reference sample as it is; 'extrapolate' carries the last two samples'
        line to the state's stamp, r(t) = r_k + (r_k - r_k-1) (t - t_k) / (t_k - t_k-1), so a
        moving reference is not read up to a period (and the transport) old.
    net_saturated_for, net_error_bound, net_reaction : the net (the module docstring): s and
        rad, 0 switching each off; :data:`NET_REACTIONS`.
    log : ``log(level, message, key)`` with level debug/info/warning/error and key the
        event (rejected, stale, saturated, jump, fault, watchdog); if not given, Python's
        logging with each kind at most once a second (:class:`LogThrottle`). A given one
        gets every message, the caller's to throttle by key.

    """

    def __init__(self, controller: AdaptiveController, sample_period_ns: int,
                 lock_step: bool = True, stale_policy: str = 'hold',
                 max_input_age: float = 0.1, watchdog_timeout: float = 0.0,
                 fault_error_bound: float = 0.0, duration_ns: int = 0,
                 log: Callable[[str, str, str], None] | None = None,
                 time_origin: str = 'first_state', reference_timing: str = 'latest',
                 net_saturated_for: float = 0.0, net_error_bound: float = 0.0,
                 net_reaction: str = 'freeze'):
        if time_origin not in TIME_ORIGINS:
            raise ValueError(f'time_origin: one of {TIME_ORIGINS}, not {time_origin!r}')
        if reference_timing not in REFERENCE_TIMINGS:
            raise ValueError(f'reference_timing: one of {REFERENCE_TIMINGS}, not '
                             f'{reference_timing!r}')
        if net_reaction not in NET_REACTIONS:
            raise ValueError(f'net_reaction: one of {NET_REACTIONS}, not {net_reaction!r}')
        self.net_saturated_for, self.net_error_bound = net_saturated_for, net_error_bound
        self.net_reaction = net_reaction
        self.net: str | None = None               # why, once the net has tripped
        self._at_limit = 0                        # samples at the effort limit in a row
        self._adapting_before_net = True
        self.extrapolate = reference_timing == 'extrapolate'
        self.previous_reference: tuple[int, np.ndarray] | None = None
        self.controller = controller
        self.time_origin = time_origin
        self.origin_ns: int | None = None if time_origin == 'first_state' else 0
        self.dt_ns = int(sample_period_ns)
        self.lock_step = lock_step
        self.stale_policy = stale_policy
        self.max_input_age = max_input_age
        self.watchdog_timeout = watchdog_timeout
        self.fault_error_bound = fault_error_bound
        self.duration_ns = int(duration_ns)
        self.log = log or python_log()
        self.m = controller.law.m
        self.fault: str | None = None           # reason, while a fault is latched
        self.last_u = np.zeros(self.m)
        self.last_stamp_ns: int | None = None  # of the last sample the law stepped at
        self.resumed = False                   # the next sample steps by the nominal period
        self.first_stamp_ns: int | None = None
        self.last_state_time: float | None = None
        self.watchdog_tripped = False
        self.references: OrderedDict[int, np.ndarray] = OrderedDict()
        self.pending: OrderedDict[int, tuple] = OrderedDict()
        self.answers: OrderedDict[int, Command] = OrderedDict()
        self.latest_reference: tuple[int, np.ndarray] | None = None
        self.shadowed: OrderedDict[int, tuple] = OrderedDict()   # a standby's states
        self.counts = {'answered': 0, 'rejected': 0, 'stale': 0, 'saturated': 0,
                       'watchdog': 0, 'fault': 0, 'net': 0}

    @property
    def max_input_age(self) -> float:
        return self._max_input_age_ns * 1e-9

    @max_input_age.setter
    def max_input_age(self, seconds: float) -> None:
        self._max_input_age_ns = int(seconds * 1e9)

    # ------------------------------------------------------------------ answers
    def _held(self, t_ns: int, u: np.ndarray, kind: str) -> Command:
        """Return a command without a law step: x and V_s NaN, the parameters held."""
        law = self.controller.law
        return Command(t_ns, u, np.full(law.n, np.nan), np.nan, law.state.as_vector(), False,
                       self.fault is not None, kind, net=self.net is not None)

    def safe_effort(self) -> np.ndarray:
        """Return what is commanded without a valid sample: the last effort ('hold') or zero."""
        if self.fault is None and self.stale_policy == 'hold':
            return self.last_u.copy()
        return np.zeros(self.m)

    def reject(self, t_ns: int | None, reason: str) -> Command | None:
        """Return a rejected input, logged; a rejected state (``t_ns``) gets the safe effort."""
        self.counts['rejected'] += 1
        if t_ns is None:
            self.log('error', f'{reason}: ignored', 'rejected')
            return None
        self.log('error', f'{reason}: sample rejected, {self.stale_policy} effort', 'rejected')
        return self._held(t_ns, self.safe_effort(), 'rejected')

    def _latch(self, reason: str) -> None:
        if self.fault is None:
            self.fault = reason
            self.counts['fault'] += 1
            self.log('error', f'FAULT latched: {reason}; zero effort until ~/reset', 'fault')

    def sample(self, t_ns: int, positions, velocities, reference) -> Command:
        """
        One paired sample: the controller's step, then the fault checks.

        positions, velocities (joints,) in the structure's order; reference
        (signals,). A fault latched here or before gives zero effort.
        """
        if self.fault is not None:
            return self._held(t_ns, np.zeros(self.m), 'fault')
        last = None if self.resumed else self.last_stamp_ns
        self.last_stamp_ns, self.resumed = t_ns, False
        dt, jumped = sample_period(last, t_ns, self.dt_ns, self.lock_step)
        if jumped:
            self.log('warning', f'state stamps jumped by {(t_ns - last) * 1e-9:.6f} s: sample '
                     'timing reset to the nominal period', 'jump')
        if self.origin_ns is None:
            self.origin_ns = t_ns
        t = (t_ns - self.origin_ns) * 1e-9
        out = self.controller.step(t, positions, velocities, reference, dt)
        # one sum tells whether all are finite (an overflowing sum is a divergence too)
        if not (isfinite(float(out.u.sum()))
                and isfinite(float(self.controller.law.state.vector.sum()))):
            self._latch(f'non-finite effort or adaptive parameters at t = {t_ns * 1e-9} s')
        elif self.fault_error_bound > 0.0:
            norm = float(np.linalg.norm(out.x))
            if norm > self.fault_error_bound:
                self._latch(f'|x| = {norm:.4g} above fault_error_bound '
                            f'{self.fault_error_bound} at t = {t_ns * 1e-9} s')
        if self.fault is not None:
            return self._held(t_ns, np.zeros(self.m), 'fault')
        self.last_u = out.u
        self.counts['answered'] += 1
        if out.saturated:
            self.counts['saturated'] += 1
            self.log('warning', f'effort {out.u.tolist()} clipped to effort_limit', 'saturated')
        if self.net_on:
            self._watch(t_ns, out)
        return Command(t_ns, out.u, out.x, out.V_s, out.params, out.saturated, False, 'control',
                       t, self.net is not None)

    @property
    def net_on(self) -> bool:
        """Whether the net watches (either of its bounds is set)."""
        return self.net_saturated_for > 0.0 or self.net_error_bound > 0.0

    def _watch(self, t_ns: int, out) -> None:
        """Check one answered sample against the net's bounds (the module docstring)."""
        self._at_limit = self._at_limit + 1 if out.saturated else 0
        if self.net is not None:
            return
        reason = None
        held_ns = self._at_limit * self.dt_ns           # in ns: 20 samples of 0.1 ms are 2 ms
        if self.net_saturated_for > 0.0 and held_ns > round(self.net_saturated_for * 1e9):
            reason = (f'an effort at its limit for {self._at_limit} samples '
                      f'({held_ns * 1e-9:.4g} s, net_saturated_for {self.net_saturated_for} s)')
        elif self.net_error_bound > 0.0:
            k = self.controller.integral_states
            joints = max(1, len(getattr(self.controller.structure, 'error_joints', ())))
            error = float(np.abs(out.x[k:k + joints]).max())
            if error > self.net_error_bound:
                reason = (f'a position error of {error:.4g} rad (net_error_bound '
                          f'{self.net_error_bound} rad)')
        if reason is None:
            return
        self.net = f'{reason} at t = {t_ns * 1e-9} s'
        self.counts['net'] += 1
        if self.net_reaction == 'freeze':
            self._adapting_before_net = self.controller.adapting
            self.controller.adapting = False
            self.log('error', f'NET tripped: {self.net}; adaptation frozen until ~/reset', 'net')
        else:
            self.log('error', f'NET tripped: {self.net} (net_reaction log: nothing changed)',
                     'net')

    # ------------------------------------------------------------------ inputs
    def state(self, t_ns: int, read: Callable[[], tuple], now: float) -> list[Command]:
        """
        Return a joint state of stamp ``t_ns``, received at monotonic time ``now`` (s).

        ``read()`` returns (positions, velocities) in the structure's order or raises
        :class:`RejectedInput`; it is called only when the state is to be used. The
        answer is [] while a lock-step state waits for its reference.
        """
        self.last_state_time = now
        self.watchdog_tripped = False
        if self.first_stamp_ns is None:
            self.first_stamp_ns = t_ns
        if self.fault is not None:
            return [self._held(t_ns, np.zeros(self.m), 'fault')]
        if t_ns in self.answers and (self.lock_step or t_ns == self.last_stamp_ns):
            return [replace(self.answers[t_ns], kind='repeat')]
        try:
            pos, vel = read()
        except RejectedInput as exc:
            return [self.reject(t_ns, str(exc))]
        if not (all(map(isfinite, pos)) and all(map(isfinite, vel))):
            return [self.reject(t_ns, 'joint_states with a non-finite value')]
        signals = self.controller.structure.reference_signals
        if not signals:
            return [self._answer(t_ns, pos, vel, np.zeros(0))]
        if self.lock_step:
            if t_ns in self.references:
                return [self._answer(t_ns, pos, vel, self.references[t_ns])]
            _remember(self.pending, t_ns, (pos, vel))
            return []
        ref = self.latest_reference
        stale = ref is None or abs(t_ns - ref[0]) > self._max_input_age_ns
        if stale and not self.counts['answered']:
            # Nothing commanded yet, so nothing to hold: a robot's driver keeps what it holds
            # (its brakes, its hold), where a zero effort would drop an arm under gravity.
            self.log('warning', 'no reference yet' if ref is None else
                     f'the reference is older than {self.max_input_age} s' +
                     ': no command until a fresh one comes', 'waiting')
            return []
        if stale:
            self.counts['stale'] += 1
            self.log('warning', f'reference missing or older than {self.max_input_age} s: '
                     f'{self.stale_policy} effort', 'stale')
            return [self._held(t_ns, self.safe_effort(), 'stale')]
        return [self._answer(t_ns, pos, vel, self._real_time_reference(
            t_ns, ref, self.previous_reference))]

    def _real_time_reference(self, t_ns: int, ref: tuple, prev: tuple | None) -> np.ndarray:
        """Return the reference a real-time state of stamp ``t_ns`` is answered with."""
        values = ref[1]
        if self.extrapolate and prev is not None and prev[0] < ref[0]:
            values = values + (values - prev[1]) * ((t_ns - ref[0]) / (ref[0] - prev[0]))
        return values

    def shadow(self, t_ns: int, read: Callable[[], tuple]) -> None:
        """
        Remember a state a standby controller does not answer (core.standby).

        ``read`` and the references it would be answered with, so that :meth:`take_over`
        can repeat the watched controller's last step; read there, not here (a standby
        does next to nothing per state).
        """
        _remember(self.shadowed, t_ns, (read, self.latest_reference, self.previous_reference))

    def newest_shadowed(self) -> int | None:
        """Return the newest stamp :meth:`shadow` kept (None: none)."""
        return max(self.shadowed) if self.shadowed else None

    def reference(self, t_ns: int, values) -> list[Command]:
        """Return a reference sample; in lock-step it answers the state waiting for its stamp."""
        values = np.asarray(values, dtype=float)
        if not all(map(isfinite, values.tolist())):
            self.reject(None, 'reference with a non-finite value')
            return []
        if self.latest_reference is not None and t_ns > self.latest_reference[0]:
            self.previous_reference = self.latest_reference
        self.latest_reference = (t_ns, values)
        if not self.lock_step:
            return []
        _remember(self.references, t_ns, values)
        if t_ns in self.pending:
            pos, vel = self.pending.pop(t_ns)
            return [self._answer(t_ns, pos, vel, values)]
        return []

    def _answer(self, t_ns: int, pos, vel, ref) -> Command:
        cmd = self.sample(t_ns, np.asarray(pos, dtype=float), np.asarray(vel, dtype=float), ref)
        if cmd.kind == 'control':
            _remember(self.answers, t_ns, cmd)
        return cmd

    # ------------------------------------------------------------------ time
    def watchdog(self, now: float) -> Command | None:
        """
        Zero effort once no state came for ``watchdog_timeout`` s (None while they come).

        Logged once per silence: at INFO when the states covered the run's duration
        (a clean end), as an ERROR otherwise.
        """
        if self.watchdog_timeout <= 0.0 or self.last_state_time is None or \
                now - self.last_state_time <= self.watchdog_timeout:
            return None
        if not self.watchdog_tripped:
            self.watchdog_tripped = True
            if self.run_complete():
                self.log('info', f"joint_states ended after the run's duration "
                         f'({self.duration_ns * 1e-9} s): commanding zero effort', 'watchdog')
            else:
                self.counts['watchdog'] += 1
                self.log('error', f'no joint_states for {self.watchdog_timeout} s: '
                         'commanding zero effort', 'watchdog')
        self.last_u = np.zeros(self.m)
        return self._held(self.last_stamp_ns or 0, self.last_u.copy(), 'watchdog')

    def run_complete(self) -> bool:
        """Return the states seen so far cover the experiment's whole duration (a clean end)."""
        return (self.duration_ns > 0 and self.last_stamp_ns is not None and
                self.last_stamp_ns - self.first_stamp_ns >= self.duration_ns)

    # ------------------------------------------------------------------ commands
    def reset(self) -> str:
        """Adaptive parameters and integral states back to their start; a latched fault cleared."""
        self.controller.reset()
        self.answers.clear()
        cleared, self.fault = self.fault, None
        net, self.net, self._at_limit = self.net, None, 0
        if net is not None and self.net_reaction == 'freeze':
            self.controller.adapting = self._adapting_before_net
        return 'adaptive parameters reset to their initial values' + (
            f'; fault cleared ({cleared})' if cleared else '') + (
            f'; net cleared ({net})' if net else '')

    def freeze(self, frozen: bool) -> str:
        """Hold the adaptive parameters (True) or let them adapt again."""
        self.controller.adapting = not frozen
        return 'adaptation frozen' if frozen else 'adaptation running'

    def resume(self) -> None:
        """
        Start answering again after :meth:`deactivate` (a managed node's activation).

        The first sample after it advances the laws by the nominal period, not by the gap
        since the last one answered before (up to ten periods would count as one Euler step,
        taken with the error the link gathered while no one controlled it). The last stamp
        answered stays what the watchdog and a repeated state are judged by.
        """
        self.resumed = True

    def take_over(self, handover: Handover, t_ns: int) -> str:
        """
        Go on from another controller's last reported state (core.standby): bumpless.

        Its adaptive parameters and integral states, its structure's time origin, and its
        latched fault if it had one. Its law steps are then repeated from the states it was
        seen to answer (:meth:`shadow`), so the laws are where its own were: the one of the
        stamp of its last ~/state, and in lock-step every later one before ``t_ns`` (the
        state to be answered now; the simulator moved on, so they were answered, their
        ~/state lost with the process). The first sample answered steps the laws by the
        nominal period, as after :meth:`resume`. Returns what was taken, for the log.
        """
        law, controller = self.controller.law, self.controller
        law.state.vector[:] = handover.params
        if handover.sigma is not None and controller.integral_states:
            controller.sigma = handover.sigma.copy()
        if handover.origin_ns is not None:
            self.origin_ns = handover.origin_ns
        self.resumed = True
        if handover.fault:
            self._latch('taken over from a controller with a fault latched')
        last, answered = handover.t_ns, []
        if handover.stepped and self.fault is None and last in self.shadowed:
            answered = sorted(k for k in self.shadowed if last <= k < t_ns) \
                if self.lock_step else [last]
        signals = bool(controller.structure.reference_signals)
        repeated = 0
        for k in answered:
            read, latest, previous = self.shadowed[k]
            try:
                pos, vel = read()
            except RejectedInput:
                break
            pos, vel = np.asarray(pos, dtype=float), np.asarray(vel, dtype=float)
            if not signals:
                ref = np.zeros(0)
            elif self.lock_step:
                ref = self.references.get(k)
            elif latest is None or abs(k - latest[0]) > self._max_input_age_ns:
                ref = None
            else:
                ref = self._real_time_reference(k, latest, previous)
            if ref is None:
                break
            before = max((j for j in self.shadowed if j < k), default=None)
            dt = sample_period(before, k, self.dt_ns, self.lock_step)[0]
            if self.origin_ns is None:
                self.origin_ns = k
            controller.step((k - self.origin_ns) * 1e-9, pos, vel, ref, dt)
            self.last_stamp_ns, repeated = k, repeated + 1
        self.shadowed.clear()
        return (f'adaptive parameters of stamp {last * 1e-9:.6f} s, '
                + (f'{repeated} of its steps repeated' if repeated else
                   'its last step not repeated')
                + ', time origin ' + ('its own first state' if handover.origin_ns is None else
                                      f'{handover.origin_ns * 1e-9:.6f} s')
                + (', fault latched' if handover.fault else ''))

    def deactivate(self) -> Command:
        """
        Return the safe effort on leaving control (a managed node's deactivation).

        It is zero, at the last stamp answered.
        """
        self.last_u = np.zeros(self.m)
        self.pending.clear()
        return self._held(self.last_stamp_ns or 0, self.last_u.copy(), 'inactive')


def _remember(cache: OrderedDict, key, value) -> None:
    cache[key] = value
    while len(cache) > _CACHE:
        cache.popitem(last=False)
