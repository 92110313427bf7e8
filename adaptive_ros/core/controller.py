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
