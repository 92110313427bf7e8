"""The composite Lyapunov function (10) never increases where the matching condition holds.

Van der Pol with d = p = 1 (D0 = B0, w_bar = cos(omega t), theta1 = q): the
plant's B = B0 and D = B0, so Psi = 1 and K_g = [-(mu + beta), mu] gives
f + B K_g F = A_c x. The closed loop (plant and laws (6)-(9)) is integrated
jointly with RK4 at a fine step, so V follows its continuous-time derivative
V' = -x^T R x.
"""

import numpy as np

from adaptive_ros.core import AdaptiveLaw, AdaptiveState

MU, Q, OMEGA, BETA = 5.0, 5.0, 2.463, 0.8


def make_law():
    A_c = np.array([[0.0, 1.0], [-1.0, -BETA]])
    return AdaptiveLaw(A_c=A_c, R=np.diag([0.005, 12.5]), B0=[[0.0], [1.0]], Y=np.eye(2),
                       Z=[[0.5]], D0=[[0.0], [1.0]], P1=[[100.0]], P2=[[25.0]])


def test_composite_V_never_increases():
    law = make_law()
    K_g = np.array([[-(MU + BETA), MU]])
    Psi = np.array([[1.0]])
    theta1, theta2 = np.array([Q]), np.array([0.0])
    n = 2

    def unpack(z):
        return z[:n], AdaptiveState(z[2:4].reshape(1, 2), z[4:5].reshape(1, 1), z[5:6], z[6:7])

    def rhs(t, z):
        x, st = unpack(z)
        F = np.array([x[1], x[0] ** 2 * x[1]])
        w_bar = np.array([[np.cos(OMEGA * t)]])
        u = law.effort(F, w_bar, st)
        w = w_bar @ theta1 + theta2
        f = np.array([x[1], MU * (1 - x[0] ** 2) * x[1] - x[0]])
        xdot = f + np.array([0.0, 1.0]) * (u[0] + w[0])
        der = law.derivatives(x, F, w_bar, st)
        return np.concatenate([xdot, der.as_vector()])

    def V(z):
        x, st = unpack(z)
        dK, dPhi = st.K - K_g, st.Phi + Psi
        return (x @ law.P @ x + (st.theta1_hat - theta1) @ law.P1 @ (st.theta1_hat - theta1)
                + (st.theta2_hat - theta2) @ law.P2 @ (st.theta2_hat - theta2)
                + np.trace(dK @ np.linalg.inv(law.Y) @ dK.T)
                + np.trace(dPhi @ np.linalg.inv(law.Z) @ dPhi.T))

    z = np.concatenate([[1.0, 1.0], np.zeros(5)])
    h, steps = 1e-3, 20_000
    values = [V(z)]
    dissipated = 0.0
    for k in range(steps):
        t = k * h
        k1 = rhs(t, z)
        k2 = rhs(t + h / 2, z + h / 2 * k1)
        k3 = rhs(t + h / 2, z + h / 2 * k2)
        k4 = rhs(t + h, z + h * k3)
        x = z[:2]
        dissipated += h * x @ law.R @ x
        z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        values.append(V(z))
    values = np.array(values)
    increases = np.diff(values)
    assert increases.max() <= 1e-9 * values[0]
    # V' = -x^T R x: what V lost is what R dissipated (rectangle rule, so loosely).
    assert dissipated > 1.0
    assert abs((values[0] - values[-1]) - dissipated) <= 0.02 * dissipated
    # and the plant state itself was regulated.
    assert np.linalg.norm(z[:2]) < 0.5 * np.sqrt(2.0)
