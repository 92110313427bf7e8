"""A structure (x, F, w_bar) joined to the adaptive law: one sampled controller step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adaptive_ros.core.adaptive_law import AdaptiveLaw


@dataclass
class ControlSample:
    """
    What one step computed: effort u (m,), state x (n,), V_s(x), parameters used for u.

    ``saturated``: u was clipped to the effort limit; ``adapted``: the laws advanced.
    """

    u: np.ndarray
    x: np.ndarray
    V_s: float
    params: np.ndarray            # AdaptiveState.as_vector() of the parameters used for u
    saturated: bool = False
    adapted: bool = True


def sample_period(last_ns: int | None, t_ns: int, nominal_ns: int, lock_step: bool,
                  max_gap_factor: float = 10.0) -> tuple[float, bool]:
    """
    Seconds to advance the laws at stamp ``t_ns``, and whether the timing was reset.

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


def with_integral(sigma: np.ndarray, x: np.ndarray, F: np.ndarray) -> tuple:
    """
    Return x and F with the integral states sigma in front: [sigma, x], [sigma, F].

    sigma (k,) or (N, k); x (n,) or (N, n); F (s,) or (N, s): one run or N trials.
    """
    return np.concatenate([sigma, x], axis=-1), np.concatenate([sigma, F], axis=-1)


class AdaptiveController:
    """
    Structure + AdaptiveLaw. The structure is any object with ``evaluate``.

    ``step(t, positions, velocities, reference, dt)``: positions/velocities
    (len(structure.joint_names),) in the structure's joint order, reference
    (len(structure.reference_signals),).

    ``integral_states`` k > 0 adds integral action: sigma (k,), the time integral of the
    structure's first k states (the position errors of the package's structures), stands in
    front of its x and of its F, so the law works on x = [sigma, x_s] (n = n_s + k) and
    K F holds a gain on sigma (s = s_s + k). sigma' = x_s[:k] is a chain of integrators in
    the A of (14) like the structure's own, so Theorem 2.1 covers it; a steady error the
    structure's state map cannot see (a nominal stiffness or gravity term) no longer stays.
    It advances by forward Euler with the laws' dt, and holds where anti-windup holds them.
    """

    def __init__(self, structure, law: AdaptiveLaw, effort_limit=None,
                 anti_windup: bool = False, integral_states: int = 0):
        self.structure = structure
        self.law = law
        # A position-dependent input gain (Structure.input_gain) multiplies the law's u.
        self._input_gain = getattr(structure, 'input_gain', None)
        self.adapting = True
        self.set_effort_limit(effort_limit)
        self.anti_windup = anti_windup
        self.integral_states = int(integral_states)
        self.sigma = np.zeros(self.integral_states)
        #: u's entries in the forward command's order (command_joints reordered), or None
        self.forward_order = None

    def reset(self) -> None:
        """Adaptive parameters back to their initial values, the integral states to zero."""
        self.law.reset()
        self.sigma = np.zeros(self.integral_states)

    def set_effort_limit(self, effort_limit) -> None:
        """Set a new limit (m,) of |u|, from the next step on; None: no limit."""
        self.effort_limit = None if effort_limit is None else np.asarray(effort_limit, float)
        self._limits = None if effort_limit is None else \
            tuple(float(v) for v in np.broadcast_to(self.effort_limit, (self.law.m,)))

    def step(self, t: float, positions, velocities, reference, dt: float) -> ControlSample:
        """
        u(t_k) clipped to the effort limit.

        Then the laws advance, unless frozen or (anti-windup) the effort saturated.
        """
        x, F, w_bar = self.structure.evaluate(t, positions, velocities, reference)
        k = self.integral_states
        if k:
            error = x[:k]
            x, F = with_integral(self.sigma, x, F)
        law = self.law
        used = law.state.as_vector()
        if not self.anti_windup:         # whether to adapt is known before u: one fused step
            u, V_s = law.step_with_lyapunov(x, F, w_bar, dt, self.adapting)
            u = self._gained(positions, u)
            if k:
                self.sigma = self.sigma + dt * error
            return ControlSample(u, x, V_s, used, self._clip(u), self.adapting)
        w_hat = law.w_hat(w_bar)
        u = self._gained(positions, u=law.effort(F, w_bar, w_hat=w_hat))
        saturated = self._clip(u)
        adapt = self.adapting and not saturated
        if adapt:
            law.advance(x, F, w_bar, dt, w_hat)
        if k and not saturated:
            self.sigma = self.sigma + dt * error
        return ControlSample(u, x, law.V_s(x), used, saturated, adapt)

    def _gained(self, positions, u: np.ndarray) -> np.ndarray:
        """Return u (m,) times the structure's input_gain(positions) if it has one."""
        gain = self._input_gain(positions) if self._input_gain is not None else None
        return u if gain is None else gain.dot(u)

    def _clip(self, u: np.ndarray) -> bool:
        """Clip u (m,) in place to the effort limit; True if it was clipped (or is NaN)."""
        if self._limits is None:
            return False
        saturated = False
        for i, lim in enumerate(self._limits):    # float comparisons: np.clip costs 10 us here
            ui = float(u[i])
            if ui > lim or ui < -lim:
                u[i] = lim if ui > lim else -lim
                saturated = True
            elif ui != ui:                        # NaN passes, flagged, as with np.clip
                saturated = True
        return saturated
