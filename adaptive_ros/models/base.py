"""Plant base class: an ODE integrated under zero-order-hold effort with RK4 substeps."""

from __future__ import annotations

from collections import deque

from dataclasses import dataclass
import math

import numpy as np

from adaptive_ros.core.integrate import rk4_zoh
from adaptive_ros.core.integrate import rk4_zoh_floats
from adaptive_ros.core.matrices import check_finite
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import merge_parameters
from adaptive_ros.core.registry import Parameter


@dataclass(frozen=True)
class ParameterEvent:
    """At ``t_ns`` (simulated time, integer ns) set plant parameter ``name`` to ``value``."""

    t_ns: int
    name: str
    value: float


@dataclass(frozen=True)
class MeasurementNoise:
    """Gaussian noise on the published joint positions and velocities, seeded."""

    position_std: float = 0.0
    velocity_std: float = 0.0
    seed: int = 0

    @property
    def active(self) -> bool:
        return self.position_std > 0.0 or self.velocity_std > 0.0


@dataclass(frozen=True)
class InputDisturbance:
    """
    An unmodelled torque on the plant inputs, constant + amplitude sin(2 pi f t).

    No regressor of the controller describes it: it tests robustness, not adaptation.
    """

    constant: float = 0.0
    amplitude: float = 0.0
    frequency: float = 0.0

    @property
    def active(self) -> bool:
        return self.constant != 0.0 or self.amplitude != 0.0

    def value(self, t: float) -> float:
        return self.constant + self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)


class Plant:
    """
    x' = f(t, x, u) with x (n,), u (m,), and a map from x to named joints.

    The base of every plant, the package's and a user's own (``module:Class``; anything
    else is refused). Subclasses set ``joint_names`` (the published joints),
    ``input_joints`` (the joints the m efforts act on, in u's order), ``state_size`` (n),
    ``input_size`` (m) and ``PARAMETERS`` ({name: registry.Parameter}, read as
    ``self.params``, changed by parameter events), and implement :meth:`rhs` (or :meth:`f`)
    and :meth:`joints`.
    """

    joint_names: tuple = ()
    input_joints: tuple = ()
    state_size: int = 0
    input_size: int = 1
    PARAMETERS: dict = {}
    #: ``equations(t, x, u, p, lib)``: the right-hand side written once for one run and for
    #: many (adaptive_ros.batch): x (n values), u (m values) and the parameters ``p``
    #: (:meth:`derived`) are floats with ``lib = math``, or (N,) arrays, one entry per trial,
    #: with ``lib = numpy``; returns n values of the same kind. None: :meth:`rhs` or
    #: :meth:`f` instead (such a plant is stepped trial by trial in a batch).
    equations = None

    def __init__(self, parameters: dict | None = None, initial_state=None,
                 substeps: int = 4, events=(), noise: 'MeasurementNoise | None' = None,
                 disturbance: 'InputDisturbance | None' = None):
        self.params = merge_parameters('plant', self.PARAMETERS, parameters or {})
        x0 = np.zeros(self.state_size) if initial_state is None or len(initial_state) == 0 \
            else np.asarray(initial_state, dtype=float)
        if x0.shape != (self.state_size,):
            raise ConfigurationError('plant.initial_state', f'{self.state_size} numbers',
                                     list(np.ravel(x0)))
        check_finite('plant.initial_state', x0)
        if int(substeps) < 1:
            raise ConfigurationError('plant.substeps', 'an integer >= 1', substeps)
        for ev in events:
            if ev.name not in self.params:
                raise ConfigurationError('plant.events.parameter', f'one of {sorted(self.params)}',
                                         ev.name)
        self.substeps = int(substeps)
        # Floats when the plant gives rhs and not its own f; set False for the NumPy path
        # (the reference form, and the benchmark's baseline).
        cls = type(self)
        self.float_path = (cls.rhs is not Plant.rhs or cls.equations is not None) \
            and cls.f is Plant.f
        self.events = sorted(events, key=lambda e: e.t_ns)
        self.noise = noise if noise is not None and noise.active else None
        self.disturbance = disturbance if disturbance is not None and disturbance.active \
            else None
        self._initial = (dict(self.params), x0.copy())
        self.input_delay = 0
        self.reset()

    def reset(self) -> None:
        self.params = dict(self._initial[0])
        self._rng = np.random.default_rng(self.noise.seed) if self.noise else None
        self.x = self._initial[1].copy()
        self.t_ns = 0
        self._next_event = 0
        self._p = self.derived(self.params)
        self._apply_events()
        self._pending = deque(np.zeros(self.input_size) for _ in range(self.input_delay))
        self.last_applied = np.zeros(self.input_size)

    def set_input_delay(self, samples: int) -> None:
        """
        Apply each command ``samples`` periods after its state, zero effort until then.

        1 is a robot's loop with its controller in another process: the command of the
        state read at t_k lands during that period and is applied from t_k+1. Resets.
        """
        if not isinstance(samples, int) or samples < 0:
            raise ConfigurationError('plant.input_delay', 'an integer >= 0', samples)
        self.input_delay = samples
        self.reset()

    def delayed(self, u: np.ndarray) -> np.ndarray:
        """Return the command to apply now, given the one just computed (:attr:`input_delay`)."""
        if not self.input_delay:
            return u
        self._pending.append(u)
        self.last_applied = self._pending.popleft()
        return self.last_applied

    @staticmethod
    def derived(p: dict) -> dict:
        """Return what :attr:`equations` reads of the parameters ``p`` (all of them here)."""
        return p

    def _apply_events(self) -> None:
        applied = self._next_event
        while self._next_event < len(self.events) and \
                self.events[self._next_event].t_ns <= self.t_ns:
            ev = self.events[self._next_event]
            self.params[ev.name] = ev.value
            self._next_event += 1
        if applied != self._next_event:
            self._p = self.derived(self.params)

    def rhs(self, t: float, x, u) -> tuple:
        """
        Return x' = f(t, x, u) in scalar form: x (n floats), u (m floats) -> n floats.

        A plant that gives ``rhs`` or :attr:`equations` (and not its own :meth:`f`) is
        integrated on floats (:func:`rk4_zoh_floats`), bit-for-bit as :meth:`f` would be.
        """
        if self.equations is None:
            raise NotImplementedError
        return self.equations(t, x, u, self._p, math)

    def f(self, t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Return x' for state x (n,) and input u (m,) at t, as (n,); :meth:`rhs` by default."""
        return np.array(self.rhs(t, x, u))

    def joints(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and velocities, each (len(joint_names),), from x."""
        raise NotImplementedError

    def measure(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and velocities as a sensor reports them (with seeded noise, if any)."""
        pos, vel = self.joints(self.x)
        if self.noise is not None:
            pos = pos + self.noise.position_std * self._rng.standard_normal(pos.shape)
            vel = vel + self.noise.velocity_std * self._rng.standard_normal(vel.shape)
        return pos, vel

    def _disturbed(self, t, x, u):
        return self.f(t, x, u + self.disturbance.value(t))

    def _disturbed_rhs(self, t, x, u):
        d = self.disturbance.value(t)
        return self.rhs(t, x, [v + d for v in u])

    def step(self, u, dt_ns: int) -> None:
        """Hold u over [t, t + dt) and integrate; parameter events apply at sample times."""
        u = self.delayed(np.asarray(u, dtype=float).reshape(self.input_size))
        t, dt = self.t_ns * 1e-9, dt_ns * 1e-9
        if self.float_path:
            rhs = self.rhs if self.disturbance is None else self._disturbed_rhs
            self.x = np.array(rk4_zoh_floats(rhs, t, self.x.tolist(), u.tolist(), dt,
                                             self.substeps))
        else:
            f = self.f if self.disturbance is None else self._disturbed
            self.x = rk4_zoh(f, t, self.x, u, dt, self.substeps)
        self.t_ns += int(dt_ns)
        self._apply_events()


__all__ = ['InputDisturbance', 'MeasurementNoise', 'Parameter', 'ParameterEvent', 'Plant']
