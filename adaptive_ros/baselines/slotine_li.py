"""
Slotine-Li adaptive control of a manipulator (Slotine & Li 1987), on the arm structure's model.

With e = q - q_r, the sliding variable and the reference of the passivity-based law

    s = e' + Lambda e,   q_ref' = q_r' - Lambda e,   q_ref'' = q_r'' - Lambda e',
    u = Y(q, q', q_ref', q_ref'') theta_hat - K_D s,
    theta_hat' = -Gamma Y(q, q', q_ref', q_ref'')^T s,

Y pi = M(q) q_ref'' + C(q, q') q_ref' + g(q) + F_v q_ref' (the structure's
``reference_regressor``: the same links' parameters as the paper's law, full or base),
theta_hat(0) = the description's (the paper's law starts from -theta1_hat = the same).
Lambda = lambda I, K_D = kd W (W each joint's mean inertia: s' = -kd s for the nominal
arm, so lambda = kd = p places a double pole at -p like the paper's law's A_c),
Gamma = gamma I. theta_hat advances by forward Euler over the period, held while u
saturates with anti-windup.
"""

from __future__ import annotations

import numpy as np

from adaptive_ros.baselines.base import Baseline
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import Parameter


class SlotineLi(Baseline):
    """Slotine-Li's adaptive law for an arm from its description (module docstring)."""

    PARAMETERS = {
        'lambda_': Parameter(100.0, '1/s: Lambda = lambda_ I, the sliding surface'),
        'kd': Parameter(100.0, "1/s: K_D = kd W, W the joints' mean inertias"),
        'gamma': Parameter(0.0, 'adaptation gain: Gamma = gamma I (0: the nominal model '
                           'held, a passivity-based computed torque)'),
    }

    def check(self) -> None:
        st, g = self.structure, self.gains
        if not hasattr(st, 'reference_regressor'):
            raise ConfigurationError('controller', 'a structure with reference_regressor '
                                     "(the arm's)", type(st).__name__)
        for key in ('lambda_', 'kd'):
            if not g[key] > 0.0:
                raise ConfigurationError(f'gains.{key}', 'a number > 0', g[key])
        if not g['gamma'] >= 0.0:
            raise ConfigurationError('gains.gamma', 'a number >= 0', g['gamma'])
        self._K_D = g['kd'] * st.joint_inertias()
        self._N = st.m

    def initial(self) -> np.ndarray:
        return np.array(self.structure.theta_hat, dtype=float)

    def state_names(self) -> tuple:
        return tuple(f'theta_hat_{i}' for i in range(len(self.structure.theta_hat)))

    def effort(self, t, positions, velocities, reference, x, dt) -> tuple:
        N, lam = self._N, self.gains['lambda_']
        e, e_dot = x[:N], x[N:2 * N]
        r = np.asarray(reference, dtype=float).reshape(-1, 3)
        s = e_dot + lam * e
        Y = self.structure.reference_regressor(positions, velocities, r[:, 1] - lam * e,
                                               r[:, 2] - lam * e_dot)
        theta = self.law.state.vector
        u = Y @ theta - self._K_D * s
        return u, -dt * self.gains['gamma'] * (Y.T @ s)
