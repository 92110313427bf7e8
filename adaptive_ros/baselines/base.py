"""What a baseline controller shares: the runners' view of a law, the limit, anti-windup."""

from __future__ import annotations

import numpy as np

from adaptive_ros.core.controller import ControlSample
from adaptive_ros.core.registry import merge_parameters


class BaselineState:
    """A baseline's parameters, packed as the runners read them (``vector``)."""

    def __init__(self, vector: np.ndarray):
        self.vector = np.array(vector, dtype=float)

    def as_vector(self) -> np.ndarray:
        return self.vector.copy()


class BaselineLaw:
    """
    The sizes and the state the runners read of a law (recording, the supervisor, batches).

    n = len(x), m efforts, and the baseline's own parameters as theta1_hat's place in the
    record (PID: its integral terms; Slotine-Li: its estimate); K, Phi and theta2 empty.
    ``state_names`` labels them in recordings.
    """

    s = d = 0
    use_theta2 = False

    def __init__(self, n: int, m: int, initial, state_names: tuple):
        self.n, self.m = n, m
        self.initial = np.array(initial, dtype=float)
        self.p = len(self.initial)
        self.state = BaselineState(self.initial)
        self.initial_state = BaselineState(self.initial)
        self.state_names = tuple(state_names)

    def reset(self) -> None:
        self.state.vector[:] = self.initial

    def V_s(self, x) -> float:          # no Lyapunov function of the paper's: 0 in records
        return 0.0


class Baseline:
    """
    A controller beside the paper's law: ``step`` gives u from the structure's x = [e; e'].

    A subclass sets ``PARAMETERS`` (its gains, under ``gains.`` in a file) and implements
    :meth:`effort` (u before the limit, and the parameter update it would make) and may
    override :meth:`check` (what it needs of the structure). ``adapting`` False holds the
    parameters (``start_frozen``); with ``anti_windup`` they are held while u saturates.
    """

    PARAMETERS: dict = {}
    integral_states = 0

    def __init__(self, structure, gains: dict | None = None, effort_limit=None,
                 anti_windup: bool = False):
        self.structure = structure
        self.gains = merge_parameters('gains', self.PARAMETERS, gains or {})
        self.check()
        self.law = BaselineLaw(structure.n, structure.m, self.initial(), self.state_names())
        self.sigma = np.zeros(0)
        self.adapting = True
        self.anti_windup = anti_windup
        self.forward_order = None        # as AdaptiveController's
        self.set_effort_limit(effort_limit)

    def check(self) -> None:
        """Refuse a structure this baseline cannot use (ConfigurationError)."""

    def initial(self) -> np.ndarray:
        """Return the parameters' start (p,)."""
        return np.zeros(0)

    def state_names(self) -> tuple:
        return tuple(f'theta_{i}' for i in range(len(self.initial())))

    def reset(self) -> None:
        self.law.reset()

    def set_effort_limit(self, effort_limit) -> None:
        """Set a new limit (m,) of |u|, from the next step on; None: no limit."""
        m = self.structure.m
        self.effort_limit = None if effort_limit is None else np.asarray(effort_limit, float)
        self._limits = None if effort_limit is None else np.broadcast_to(self.effort_limit, (m,))

    def effort(self, t, positions, velocities, reference, x, dt) -> tuple:
        """Return u (m,) and the parameters' change over this period (p,)."""
        raise NotImplementedError

    def step(self, t: float, positions, velocities, reference, dt: float) -> ControlSample:
        """u(t_k) clipped to the effort limit, then the parameters advance (unless held)."""
        x, _, _ = self.structure.evaluate(t, positions, velocities, reference)
        used = self.law.state.as_vector()
        u, change = self.effort(t, positions, velocities, reference, x, dt)
        saturated = False
        if self._limits is not None:
            clipped = np.clip(u, -self._limits, self._limits)
            saturated = bool((clipped != u).any())      # NaN counts, as in the clip
            u = clipped
        adapt = self.adapting and not (self.anti_windup and saturated)
        if adapt and len(change):
            self.law.state.vector += change
        return ControlSample(u, x, 0.0, used, saturated, adapt)
