"""
The composite Lyapunov function (10) never increases where the matching condition holds.

Van der Pol with d = p = 1 (D0 = B0, w_bar = cos(omega t), theta1 = q): the
plant's B = B0 and D = B0, so Psi = 1 and K_g = [-(mu + beta), mu] gives
f + B K_g F = A_c x. The closed loop (plant and laws (6)-(9)) is integrated
jointly with RK4 at a fine step, so V follows its continuous-time derivative
V' = -x^T R x.
"""

import numpy as np
import pytest

from adaptive_ros.core import AdaptiveLaw
from adaptive_ros.core import AdaptiveState

MU, Q, OMEGA, BETA = 5.0, 5.0, 2.463, 0.8
# the sampled fused step's largest rise of V in one sample, measured 1.16e-12 of V(0); with the
# sign of the theta1_hat law flipped it is 6.4e-6 and V grows by 174 in 4 s
MAX_SAMPLED_INCREASE = 1e-11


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


def composite_V(law, x, st, K_g, Psi, theta1, theta2):
    dK, dPhi = st.K - K_g, st.Phi + Psi
    return (x @ law.P @ x + (st.theta1_hat - theta1) @ law.P1 @ (st.theta1_hat - theta1)
            + (st.theta2_hat - theta2) @ law.P2 @ (st.theta2_hat - theta2)
            + np.trace(dK @ np.linalg.inv(law.Y) @ dK.T)
            + np.trace(dPhi @ np.linalg.inv(law.Z) @ dPhi.T))


def test_composite_V_never_increases_under_the_sampled_fused_step():
    # The law as the controller runs it (step_with_lyapunov: u, then the forward-Euler laws) on the
    # plant integrated under zero-order hold, sampled at 10 kHz: V (10) falls by what R dissipates,
    # and no sample raises it by more than the sampling's own second-order error
    # (MAX_SAMPLED_INCREASE).
    law = make_law()
    K_g = np.array([[-(MU + BETA), MU]])
    Psi, theta1, theta2 = np.array([[1.0]]), np.array([Q]), np.array([0.0])
    x, dt, substeps = np.array([1.0, 1.0]), 1e-4, 4

    def plant(t, x, u):
        return np.array([x[1], MU * (1 - x[0] ** 2) * x[1] - x[0] + u + Q * np.cos(OMEGA * t)])

    V0 = composite_V(law, x, law.state, K_g, Psi, theta1, theta2)
    values, dissipated = [V0], 0.0
    for k in range(40_000):
        t = k * dt
        F = np.array([x[1], x[0] ** 2 * x[1]])
        u, V_s = law.step_with_lyapunov(x, F, np.array([[np.cos(OMEGA * t)]]), dt)
        assert V_s == pytest.approx(x @ law.P @ x, rel=1e-12)
        dissipated += dt * x @ law.R @ x
        h = dt / substeps
        for j in range(substeps):                      # RK4 under the held effort
            s = t + j * h
            k1 = plant(s, x, u[0])
            k2 = plant(s + h / 2, x + h / 2 * k1, u[0])
            k3 = plant(s + h / 2, x + h / 2 * k2, u[0])
            k4 = plant(s + h, x + h * k3, u[0])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        values.append(composite_V(law, x, law.state, K_g, Psi, theta1, theta2))
    values = np.array(values)
    assert np.diff(values).max() <= MAX_SAMPLED_INCREASE * V0
    assert abs((values[0] - values[-1]) - dissipated) <= 0.01 * dissipated
