"""The adaptive law (5)-(9) against values computed by hand, and its checks."""

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from adaptive_ros.core import AdaptiveLaw
from adaptive_ros.core import ConfigurationError
from adaptive_ros.core.matrices import square_from_flat

A_c = np.array([[0.0, 1.0], [-2.0, -3.0]])
R = np.diag([1.0, 2.0])


def small_law(**kw):
    args = {'A_c': A_c, 'R': R, 'B0': [[0.0], [1.0]], 'Y': np.diag([2.0, 4.0]), 'Z': [[0.5]],
            'D0': [[0.0], [1.0]], 'P1': [[4.0]], 'P2': [[2.0]]}
    args.update(kw)
    return AdaptiveLaw(**args)


def test_lyapunov_equation_25():
    law = small_law()
    assert np.allclose(A_c.T @ law.P + law.P @ A_c + R, 0.0, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(law.P) > 0)


def test_effort_and_laws_by_hand():
    law = small_law(K0=[[1.0, -2.0]], Phi0=[[3.0]], theta1_0=[0.5], theta2_0=[0.25])
    P = solve_continuous_lyapunov(A_c.T, -R)
    x = np.array([0.3, -0.4])
    F = np.array([0.3, 0.7])
    w_bar = np.array([[2.0]])
    # u = K F + Phi (w_bar theta1 + theta2) = (0.3 - 1.4) + 3 (1.0 + 0.25)
    assert law.effort(F, w_bar)[0] == pytest.approx(-1.1 + 3.75)
    vs = 2.0 * P @ x                                   # V_s'^T
    b = vs[1]                                          # B0^T V_s'^T
    der = law.derivatives(x, F, w_bar)
    assert der.K == pytest.approx(np.array([[-0.5 * b * 0.3 * 2.0, -0.5 * b * 0.7 * 4.0]]))
    assert der.Phi == pytest.approx(np.array([[-0.5 * b * 1.25 * 0.5]]))
    assert der.theta1_hat == pytest.approx([0.5 * (1 / 4.0) * 2.0 * b])
    assert der.theta2_hat == pytest.approx([0.5 * (1 / 2.0) * b])


def test_step_is_forward_euler_and_uses_old_parameters():
    law = small_law(K0=[[1.0, 1.0]])
    x, F, w_bar = np.array([1.0, 0.5]), np.array([1.0, 0.5]), np.array([[1.0]])
    before = law.state.copy()
    expected_u = law.effort(F, w_bar)
    der = law.derivatives(x, F, w_bar)
    u = law.step(x, F, w_bar, dt=0.01)
    assert np.array_equal(u, expected_u)
    assert np.array_equal(law.state.K, before.K + 0.01 * der.K)
    assert np.array_equal(law.state.theta2_hat, before.theta2_hat + 0.01 * der.theta2_hat)
    held = law.state.copy()
    law.step(x, F, w_bar, dt=0.01, adapt=False)
    assert np.array_equal(law.state.as_vector(), held.as_vector())


def test_reset_and_restore():
    law = small_law()
    x, F, w_bar = np.array([1.0, 0.5]), np.array([1.0, 0.5]), np.array([[1.0]])
    law.step(x, F, w_bar, 0.1)
    saved = law.state.copy()
    law.step(x, F, w_bar, 0.1)
    law.restore(saved)
    assert np.array_equal(law.state.as_vector(), saved.as_vector())
    law.reset()
    assert np.array_equal(law.state.as_vector(), np.zeros(5))


def test_theta2_switched_off_without_P2():
    law = small_law(P2=None)
    der = law.derivatives(np.array([1.0, 1.0]), np.ones(2), np.ones((1, 1)))
    assert np.array_equal(der.theta2_hat, [0.0])


def test_G_hat_scales_the_effort():
    law = small_law(K0=[[1.0, 0.0]], G_hat=[[0.5]])
    assert law.effort(np.array([2.0, 0.0]), np.zeros((1, 1)))[0] == pytest.approx(1.0)


@pytest.mark.parametrize('kw, name', [
    ({'A_c': [[0.0, 1.0], [2.0, -3.0]]}, 'A_c'),                # unstable
    ({'R': np.diag([1.0, -1.0])}, 'R'),                          # not positive definite
    ({'R': [[1.0, 0.5], [0.0, 1.0]]}, 'R'),                      # not symmetric
    ({'Z': np.eye(2)}, 'Z'),                                     # d = 1 from D0
    ({'Z': [[0.0]]}, 'Z'),
    ({'P1': [[-1.0]]}, 'P1'),
    ({'P2': [[np.nan]]}, 'P2'),
])
def test_bad_matrices_name_the_parameter(kw, name):
    with pytest.raises(ConfigurationError) as err:
        small_law(**kw)
    assert err.value.name == name
    assert f"'{name}'" in str(err.value)


def test_regressor_shapes_are_checked():
    law = small_law()
    with pytest.raises(ConfigurationError, match="'w_bar'"):
        law.check_regressors(np.zeros(2), np.zeros(2), np.zeros((2, 1)))


@pytest.mark.parametrize('values, expected', [
    ([2.0], 2.0 * np.eye(3)),
    ([1.0, 2.0, 3.0], np.diag([1.0, 2.0, 3.0])),
    (list(range(9)), np.arange(9.0).reshape(3, 3)),
])
def test_square_from_flat(values, expected):
    assert np.array_equal(square_from_flat('G', [float(v) for v in values], 3), expected)


def test_square_from_flat_rejects_other_lengths():
    with pytest.raises(ConfigurationError, match="'G'.*1, 3 or 9 numbers"):
        square_from_flat('G', [1.0, 2.0], 3)


@pytest.mark.parametrize('name', ['van_der_pol', 'one_link', 'flexible_joint'])
def test_a_deep_copy_is_a_law_of_its_own(name):
    # copy.deepcopy keeps the fused step's views: the copy steps as the original would, and neither
    # moves the other (a plain deep copy of the views gave NaN efforts).
    import copy

    from adaptive_ros.config import load_experiment
    from conftest import CONFIG
    law = load_experiment(f'{CONFIG}/{name}.yaml').build()[2].law
    rng = np.random.default_rng(3)
    inputs = [(0.01 * rng.standard_normal(law.n), rng.standard_normal(law.s),
               rng.standard_normal((law.d, law.p))) for _ in range(40)]
    for x, F, w in inputs[:20]:
        law.step_with_lyapunov(x, F, w, 1e-4)
    twin = copy.deepcopy(law)
    before = law.state.as_vector().copy()
    for x, F, w in inputs[20:]:
        u_twin, V_twin = twin.step_with_lyapunov(x, F, w, 1e-4)
    assert np.array_equal(law.state.as_vector(), before)        # the original did not move
    for x, F, w in inputs[20:]:
        u, V = law.step_with_lyapunov(x, F, w, 1e-4)
    assert np.array_equal(u, u_twin) and V == V_twin
    assert np.array_equal(law.state.as_vector(), twin.state.as_vector())
    twin.reset()
    assert np.array_equal(twin.state.as_vector(), law.initial_state.as_vector())
    assert not np.array_equal(law.state.as_vector(), law.initial_state.as_vector())


def two_input_law(**kw):
    """Return a law with m = 2, n = 4, s = 3, d = 2, p = 3, off-diagonal gains, G_hat not I."""
    A_c = np.array([[0.0, 1.0, 0.0, 0.0], [-4.0, -2.0, 0.5, 0.0],
                    [0.0, 0.0, 0.0, 1.0], [0.3, 0.0, -9.0, -3.0]])
    spd = lambda a, b, c: np.array([[a, b, 0.0], [b, c, 0.1], [0.0, 0.1, 1.0]])  # noqa: E731
    B0 = np.array([[0.0, 0.0], [1.0, 0.2], [0.0, 0.0], [0.1, 1.0]])
    return AdaptiveLaw(A_c=A_c, R=np.diag([1.0, 2.0, 3.0, 4.0]), B0=B0, Y=spd(2.0, 0.3, 1.5),
                       Z=[[1.0, 0.2], [0.2, 0.5]], D0=B0, P1=spd(3.0, -0.4, 2.0),
                       P2=[[2.0, 0.1], [0.1, 1.0]], G_hat=[[1.5, 0.3], [0.0, 0.8]],
                       K0=np.arange(6.0).reshape(2, 3) / 10, Phi0=[[0.5, -0.2], [0.1, 0.7]],
                       theta1_0=[0.3, -0.1, 0.2], theta2_0=[0.05, -0.4], **kw)


def test_two_input_effort_and_laws_by_hand():
    # The general (m > 1) path of (5)-(9), written out here as the paper reads.
    law = two_input_law()
    x, F = np.array([0.1, -0.2, 0.3, 0.05]), np.array([1.0, -0.5, 2.0])
    w_bar = np.array([[1.0, 0.0, 0.5], [0.2, -1.0, 0.3]])
    K, Phi = law.state.K.copy(), law.state.Phi.copy()
    th1, th2 = law.state.theta1_hat.copy(), law.state.theta2_hat.copy()
    G = np.array([[1.5, 0.3], [0.0, 0.8]])
    w_hat = w_bar @ th1 + th2
    assert np.allclose(law.effort(F, w_bar), G @ (K @ F + Phi @ w_hat), rtol=1e-14)
    Vs = 2 * law.P @ x                                      # V_s'^T
    b = law.B0.T @ Vs                                       # (m,)
    der = law.derivatives(x, F, w_bar)
    assert np.allclose(der.K, -0.5 * np.outer(b, F) @ law.Y, rtol=1e-13)            # (6)
    assert np.allclose(der.Phi, -0.5 * np.outer(b, w_hat) @ law.Z, rtol=1e-13)      # (7)
    g = law.D0.T @ Vs
    assert np.allclose(der.theta1_hat, 0.5 * np.linalg.inv(law.P1) @ w_bar.T @ g,
                       rtol=1e-13)                                                  # (8)
    assert np.allclose(der.theta2_hat, 0.5 * np.linalg.inv(law.P2) @ g, rtol=1e-13)  # (9)
    # and step() is forward Euler on derivatives(), returning the effort before the step
    before = law.state.as_vector().copy()
    u = law.step(x, F, w_bar, 1e-3)
    assert np.allclose(u, G @ (K @ F + Phi @ w_hat), rtol=1e-14)
    assert np.allclose(law.state.as_vector(), before + 1e-3 * der.as_vector(), rtol=1e-13)


@pytest.mark.parametrize('inputs', [1, 2])
def test_a_normalised_step_is_euler_with_dt_over_one_plus_mu_norms(inputs):
    # the fused one-input step and the general step both advance (6)-(9) by
    # dt / (1 + mu (|F|^2 + |w_hat|^2 + |w_bar|^2)); the effort is the unnormalised (5)
    mu, dt = 0.7, 0.01
    if inputs == 1:
        kw = {'K0': [[1.0, -2.0]], 'Phi0': [[3.0]], 'theta1_0': [0.5], 'theta2_0': [0.25]}
        plain, normed = small_law(**kw), small_law(normalisation=mu, **kw)
        x, F, w_bar = np.array([0.3, -0.4]), np.array([0.3, 0.7]), np.array([[2.0]])
    else:
        plain, normed = two_input_law(), two_input_law(normalisation=mu)
        x, F = np.array([0.3, -0.4, 0.2, 0.1]), np.array([0.3, -0.4, 0.2])
        w_bar = np.array([[2.0, 0.5, 0.1], [-1.0, 0.25, 0.3]])
    w_hat = plain.w_hat(w_bar)
    size = F @ F + w_hat @ w_hat + np.sum(w_bar * w_bar)
    expected_u = plain.effort(F, w_bar)
    der = plain.derivatives(x, F, w_bar)
    u = normed.step(x, F, w_bar, dt)
    np.testing.assert_array_equal(u, expected_u)
    step = dt / (1.0 + mu * size)
    for name in ('K', 'Phi', 'theta1_hat', 'theta2_hat'):
        np.testing.assert_allclose(getattr(normed.state, name),
                                   getattr(plain.state, name) + step * getattr(der, name),
                                   rtol=1e-14, atol=1e-16)
    with pytest.raises(ConfigurationError, match='normalisation'):
        small_law(normalisation=-1.0)
