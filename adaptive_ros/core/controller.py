"""A structure (x, F, w_bar) joined to the adaptive law: one sampled controller step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adaptive_ros.core.adaptive_law import AdaptiveLaw, AdaptiveState


@dataclass
class ControlSample:
    """What one step computed: effort u (m,), state x (n,), V_s(x), parameters used for u."""

    u: np.ndarray
    x: np.ndarray
    V_s: float
    params: AdaptiveState


def sample_period(last_ns: int | None, t_ns: int, nominal_ns: int, lock_step: bool,
                  max_gap_factor: float = 10.0) -> tuple[float, bool]:
    """Seconds to advance the laws at stamp ``t_ns``, and whether the timing was reset.

    Lock-step and the first sample use the nominal period. In real time the gap
    between stamps is used, unless the clock went backwards or jumped by more than
    ``max_gap_factor`` periods: then the nominal period (a huge dt would wreck the
    Euler step of (6)-(9)).
    """
    if lock_step or last_ns is None:
        return nominal_ns * 1e-9, False
    gap = t_ns - last_ns
    if gap <= 0 or gap > max_gap_factor * nominal_ns:
        return nominal_ns * 1e-9, True
    return gap * 1e-9, False


class AdaptiveController:
    """Structure + AdaptiveLaw. The structure is any object with ``evaluate``.

    ``step(t, positions, velocities, reference, dt)``: positions/velocities
    (len(structure.joint_names),) in the structure's joint order, reference
    (len(structure.reference_signals),).
    """

    def __init__(self, structure, law: AdaptiveLaw):
        self.structure = structure
        self.law = law
        self.adapting = True

    def step(self, t: float, positions, velocities, reference, dt: float) -> ControlSample:
        x, F, w_bar = self.structure.evaluate(t, positions, velocities, reference)
        used = self.law.state.copy()
        u = self.law.step(x, F, w_bar, dt, adapt=self.adapting)
        return ControlSample(u, x, self.law.V_s(x), used)
