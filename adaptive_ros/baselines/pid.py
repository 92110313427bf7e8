"""
PID per joint, as ros2_controllers' pid_controller computes it with control_toolbox's Pid.

For each joint j, with error e_j = q_r,j - q_j and its derivative the velocities' (the
error's, as pid_controller gives ``error_dot`` when the reference has velocities):

    p_j = kp e_j,   i_j <- clamp(i_j + ki e_j dt, -i_clamp, i_clamp),   d_j = kd (q_r,j' - q_j'),
    u_j = w_j (p_j + i_j + d_j)  [+ g_hat_j(q) with ``gravity_feedforward``]

(control_toolbox: ``i_term += i_gain * error * dt``, then the integral clamp). With
anti-windup the integral is not advanced while u saturates (control_toolbox's
``conditional_integration``). w_j is 1, or with ``inertia_scaled`` the joint's mean
inertia from the description (the arm structure's ``joint_inertias``), so that one kp, ki,
kd place every joint's loop alike (kp = p^2, kd = 2 p: a double pole at -p for the nominal
inertia) and a tuner searches three numbers, not three per joint. The gravity feed-forward
is the nominal model's g_hat(q) (the structure's ``gravity``).
"""

from __future__ import annotations

import numpy as np

from adaptive_ros.baselines.base import Baseline
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import Parameter


class PID(Baseline):
    """PID per joint, optionally with gravity feed-forward (see the module docstring)."""

    PARAMETERS = {
        'kp': Parameter([1.0], 'proportional gain(s): one for every joint or one per joint',
                        'double_array'),
        'ki': Parameter([0.0], 'integral gain(s)', 'double_array'),
        'kd': Parameter([0.0], 'derivative gain(s) on the velocity error', 'double_array'),
        'i_clamp': Parameter(0.0, 'bound of |i_term| per joint (0: none)'),
        'inertia_scaled': Parameter(False, "gains times each joint's mean inertia (an arm "
                                    'from its description)'),
        'gravity_feedforward': Parameter(False, "add the nominal model's gravity g_hat(q)"),
    }

    def check(self) -> None:
        st, g = self.structure, self.gains
        N = st.m
        if st.position_errors != N or st.n < 2 * N:
            raise ConfigurationError('controller', "a structure whose x is [e; e'] per "
                                     "joint (PID needs each joint's error and its rate)",
                                     type(st).__name__)
        for key in ('kp', 'ki', 'kd'):
            if len(g[key]) not in (1, N):
                raise ConfigurationError(f'gains.{key}', f'1 or {N} numbers', g[key])
        if g['i_clamp'] < 0.0:
            raise ConfigurationError('gains.i_clamp', 'a number >= 0', g['i_clamp'])
        needs = [name for flag, name in (('inertia_scaled', 'joint_inertias'),
                                         ('gravity_feedforward', 'gravity'))
                 if g[flag] and not hasattr(st, name)]
        if needs:
            raise ConfigurationError('gains', f"a structure with {needs[0]} (the arm's)",
                                     type(st).__name__)
        w = st.joint_inertias() if g['inertia_scaled'] else np.ones(N)
        self._kp, self._ki, self._kd = (np.broadcast_to(g[k], (N,)) * w
                                        for k in ('kp', 'ki', 'kd'))
        self._N = N

    def initial(self) -> np.ndarray:
        return np.zeros(self.structure.m)           # the integral terms i_j

    def state_names(self) -> tuple:
        return tuple(f'i_term_{j}' for j in self.structure.command_joints)

    def effort(self, t, positions, velocities, reference, x, dt) -> tuple:
        N = self._N
        e, e_dot = -x[:N], -x[N:2 * N]
        i_term = self.law.state.vector + self._ki * e * dt
        clamp = self.gains['i_clamp']
        if clamp > 0.0:
            i_term = np.clip(i_term, -clamp, clamp)
        # u from the integral as control_toolbox forms it (this period's error included)
        u = self._kp * e + i_term + self._kd * e_dot
        if self.gains['gravity_feedforward']:
            u = u + self.structure.gravity(positions)
        return u, i_term - self.law.state.vector
