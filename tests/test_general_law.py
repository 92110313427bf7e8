"""
The general (m > 1) path of the adaptive law, against sums written out by hand.

Every example has one input and takes the fused path; this checks the matrix path with
m = 2: the effort (5) and the laws (6)-(9) element by element, step() as forward Euler on
derivatives() with and without each drift protection, and the composite Lyapunov function
(10) on two coupled double integrators whose matching condition holds exactly.
"""

import numpy as np
import pytest

from adaptive_ros.core import AdaptiveLaw
from adaptive_ros.core import AdaptiveState
from adaptive_ros.core.adaptive_law import Robustness

A_c = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                [-4.0, -1.0, -3.0, 0.5], [0.5, -6.0, -0.2, -4.0]])
R = np.array([[3.0, 0.4, 0.1, 0.0], [0.4, 2.0, 0.0, 0.2], [0.1, 0.0, 1.5, 0.3],
              [0.0, 0.2, 0.3, 1.0]])
B0 = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.2], [0.0, 1.0]])
D0 = np.array([[0.0, 0.0], [0.1, 0.0], [1.0, 0.0], [0.3, 1.0]])
Y = np.array([[2.0, 0.3, 0.1], [0.3, 1.0, -0.2], [0.1, -0.2, 1.5]])
Z = np.array([[1.2, -0.4], [-0.4, 0.9]])
P1 = np.array([[2.0, 0.5], [0.5, 1.0]])
P2 = np.array([[1.5, -0.3], [-0.3, 0.8]])
G_hat = np.array([[1.3, 0.2], [-0.1, 0.7]])
STATE = {'K0': [[0.5, -1.0, 0.2], [0.3, 0.1, -0.4]], 'Phi0': [[-0.8, 0.1], [0.2, -1.1]],
         'theta1_0': [0.7, -0.3], 'theta2_0': [0.05, -0.2]}
x = np.array([0.3, -0.2, 0.5, 0.1])
F = np.array([0.4, -1.1, 0.25])
w_bar = np.array([[0.9, -0.3], [0.2, 0.6]])


def law(robustness=None):
    return AdaptiveLaw(A_c, R, B0, Y, Z, D0, P1, P2, G_hat, **STATE, robustness=robustness)


def by_hand(lw):
    """Return u (5) and K', Phi', theta1_hat', theta2_hat' (6)-(9) as sums over indices."""
    K, Phi = np.array(STATE['K0']), np.array(STATE['Phi0'])
    th1, th2 = np.array(STATE['theta1_0']), np.array(STATE['theta2_0'])
    P = lw.P
    n, m, s, d, p = 4, 2, 3, 2, 2
    w_hat = [sum(w_bar[c][q] * th1[q] for q in range(p)) + th2[c] for c in range(d)]
    inner = [sum(K[j][k] * F[k] for k in range(s)) + sum(Phi[j][c] * w_hat[c] for c in range(d))
             for j in range(m)]
    u = [sum(G_hat[i][j] * inner[j] for j in range(m)) for i in range(m)]
    Vd = [2.0 * sum(P[i][j] * x[j] for j in range(n)) for i in range(n)]     # V_s'^T = 2 P x
    bV = [sum(B0[i][j] * Vd[i] for i in range(n)) for j in range(m)]        # B0^T V_s'^T
    dV = [sum(D0[i][c] * Vd[i] for i in range(n)) for c in range(d)]        # D0^T V_s'^T
    FY = [sum(F[c] * Y[c][k] for c in range(s)) for k in range(s)]
    wZ = [sum(w_hat[r] * Z[r][c] for r in range(d)) for c in range(d)]
    P1i, P2i = np.linalg.inv(P1), np.linalg.inv(P2)
    K_dot = [[-0.5 * bV[j] * FY[k] for k in range(s)] for j in range(m)]              # (6)
    Phi_dot = [[-0.5 * bV[j] * wZ[c] for c in range(d)] for j in range(m)]            # (7)
    wT_dV = [sum(w_bar[c][q] * dV[c] for c in range(d)) for q in range(p)]
    th1_dot = [0.5 * sum(P1i[q][r] * wT_dV[r] for r in range(p)) for q in range(p)]  # (8)
    th2_dot = [0.5 * sum(P2i[c][r] * dV[r] for r in range(d)) for c in range(d)]      # (9)
    return np.array(u), AdaptiveState(np.array(K_dot), np.array(Phi_dot), np.array(th1_dot),
                                      np.array(th2_dot))


def test_P_solves_the_lyapunov_equation():
    P = law().P
    np.testing.assert_allclose(A_c.T @ P + P @ A_c, -R, atol=1e-13)


def test_effort_and_laws_equal_the_sums_written_out():
    lw = law()
    u, der = by_hand(lw)
    np.testing.assert_allclose(lw.effort(F, w_bar), u, rtol=1e-14, atol=1e-15)
    got = lw.derivatives(x, F, w_bar)
    for name in ('K', 'Phi', 'theta1_hat', 'theta2_hat'):
        np.testing.assert_allclose(getattr(got, name), getattr(der, name), rtol=1e-13,
                                   atol=1e-15, err_msg=name)
    assert np.abs(der.as_vector()).min() > 1e-3            # every entry takes part


DT = 1e-3
PROTECTIONS = {'none': Robustness(), 'sigma': Robustness(sigma=0.3),
               'e_modification': Robustness(e_modification=0.2),
               'projection_bound': Robustness(projection_bound=0.6),
               'dead_zone (inside)': Robustness(dead_zone=1.0),
               'dead_zone (outside)': Robustness(dead_zone=0.1)}


@pytest.mark.parametrize('case', list(PROTECTIONS))
def test_step_is_forward_euler_on_the_derivatives(case):
    rb = PROTECTIONS[case]
    lw = law(rb)
    old = lw.state.copy()
    der = lw.derivatives(x, F, w_bar)
    u = lw.step(x, F, w_bar, DT)
    np.testing.assert_allclose(u, law().effort(F, w_bar), rtol=1e-15)   # u from the held state
    leak = rb.sigma + rb.e_modification * np.linalg.norm(2.0 * B0.T @ lw.P @ x)
    expected = {}
    for name in ('K', 'Phi', 'theta1_hat', 'theta2_hat'):
        value = (1.0 - DT * leak) * getattr(old, name) + DT * getattr(der, name)
        if rb.projection_bound and np.linalg.norm(value) > rb.projection_bound:
            value = value * rb.projection_bound / np.linalg.norm(value)
        if rb.dead_zone and np.linalg.norm(x) <= rb.dead_zone:
            value = getattr(old, name)
        expected[name] = value
    for name, value in expected.items():
        np.testing.assert_allclose(getattr(lw.state, name), value, rtol=1e-14, atol=1e-16,
                                   err_msg=f'{case}: {name}')
    moved = any(not np.array_equal(getattr(lw.state, n), getattr(old, n)) for n in expected)
    assert moved is (case != 'dead_zone (inside)')
    if case == 'projection_bound':
        assert np.linalg.norm(lw.state.K) == pytest.approx(0.6, rel=1e-14)   # it projected


def test_composite_V_never_increases_for_two_coupled_inputs():
    # x' = A x + B0 (u + w), w = w_bar(t) theta1 + theta2, D0 = B0 (matched), G_hat = I: with K_g =
    # [A_c21 - A21, A_c22 - A22] and Phi* = -I, V (10) falls by x^T R x.
    A21, A22 = np.array([[1.0, 0.5], [0.5, -1.0]]), np.array([[0.2, 0.1], [0.0, -0.3]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [A21, A22]])
    Bm = np.vstack([np.zeros((2, 2)), np.eye(2)])
    Ac = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                   [-2.0, 0.3, -2.0, 0.0], [0.0, -3.0, 0.2, -2.5]])
    lw = AdaptiveLaw(Ac, np.diag([2.0, 2.0, 1.0, 1.0]), Bm, 0.5 * np.eye(4),
                     [[1.0, 0.2], [0.2, 0.5]], Bm, [[4.0, 1.0], [1.0, 3.0]],
                     [[2.0, 0.0], [0.0, 2.0]])
    K_g = np.hstack([Ac[2:, :2] - A21, Ac[2:, 2:] - A22])
    np.testing.assert_allclose(A + Bm @ K_g, Ac, atol=1e-15)
    theta1, theta2 = np.array([0.8, -0.5]), np.array([0.3, 0.1])

    def wb(t):
        return np.array([[np.cos(t), 0.5], [np.sin(2 * t), 1.0]])

    def unpack(z):
        v = z[4:]
        return z[:4], AdaptiveState(v[:8].reshape(2, 4), v[8:12].reshape(2, 2), v[12:14],
                                    v[14:16])

    def rhs(t, z):
        xx, st = unpack(z)
        u = lw.effort(xx, wb(t), st)
        xdot = A @ xx + Bm @ (u + wb(t) @ theta1 + theta2)
        return np.concatenate([xdot, lw.derivatives(xx, xx, wb(t), st).as_vector()])

    def V(z):
        xx, st = unpack(z)
        dK, dPhi = st.K - K_g, st.Phi + np.eye(2)
        e1, e2 = st.theta1_hat - theta1, st.theta2_hat - theta2
        return (xx @ lw.P @ xx + e1 @ lw.P1 @ e1 + e2 @ lw.P2 @ e2
                + np.trace(dK @ np.linalg.inv(lw.Y) @ dK.T)
                + np.trace(dPhi @ np.linalg.inv(lw.Z) @ dPhi.T))

    z = np.concatenate([[1.0, -0.5, 0.0, 0.5], np.zeros(16)])
    h, values, dissipated = 1e-3, [V(z)], 0.0
    for k in range(10_000):
        t = k * h
        k1 = rhs(t, z)
        k2 = rhs(t + h / 2, z + h / 2 * k1)
        k3 = rhs(t + h / 2, z + h / 2 * k2)
        k4 = rhs(t + h, z + h * k3)
        dissipated += h * z[:4] @ lw.R @ z[:4]
        z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        values.append(V(z))
    values = np.array(values)
    # measured: every step lowers V (the largest change -1.5e-6 V(0)); what V lost is what
    # R dissipated to 2.1e-5 (the rectangle rule's error); |x| from 1.22 to 0.76
    assert np.diff(values).max() < 0.0
    assert abs((values[0] - values[-1]) - dissipated) <= 1e-4 * dissipated
    assert np.linalg.norm(z[:4]) < 0.7 * np.linalg.norm([1.0, -0.5, 0.0, 0.5])
