"""
The hot paths against the plain forms they replace, so an optimisation cannot drift.

- plants integrated on floats == the NumPy RK4 over f, bit for bit, and the generated
  RK4 of any state size == the NumPy one;
- the law's in-place advance == state + dt * derivatives(...) (the reference form of
  (6)-(9)) to rounding, for one input (the fused product) and for several;
- the fused step (u, V_s, then the laws) == effort, advance and V_s in turn;
- the closed-form e^{A t} of the reference model == scipy's expm;
- whole offline runs == the same runs on the paper-direct controller and the NumPy plant.
"""

import numpy as np
import pytest
from scipy.linalg import expm

from adaptive_ros.config import load_experiment
from adaptive_ros.core import AdaptiveLaw
from adaptive_ros.core.adaptive_law import Robustness
from adaptive_ros.core.integrate import rk4_zoh
from adaptive_ros.core.integrate import rk4_zoh_floats
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.models import InputDisturbance
from adaptive_ros.models import PLANTS
from adaptive_ros.references.signals import expm_companion
from adaptive_ros.tools.bench import PaperController
from conftest import CONFIG


# every plant of the package's own equations (MuJoCo steps its own: tests/test_mujoco.py)
@pytest.mark.parametrize('name', sorted(set(PLANTS) - {'mujoco'}))
@pytest.mark.parametrize('disturbed', [False, True])
def test_plant_on_floats_is_the_numpy_rk4_bit_for_bit(name, disturbed):
    rng = np.random.default_rng(1)
    kw = {'disturbance': InputDisturbance(0.3, 0.5, 2.0)} if disturbed else {}
    fast, plain = PLANTS[name](substeps=3, **kw), PLANTS[name](substeps=3, **kw)
    plain.float_path = False
    assert fast.float_path and not plain.float_path
    for _ in range(500):
        u = rng.standard_normal(fast.input_size)
        fast.step(u, 1_000_000)
        plain.step(u, 1_000_000)
        assert np.array_equal(fast.x, plain.x)


@pytest.mark.parametrize('n', [1, 3, 6])
def test_generated_rk4_is_the_numpy_rk4_bit_for_bit(n):
    rng = np.random.default_rng(n)
    A, b = rng.standard_normal((n, n)), rng.standard_normal(n)

    def rhs(t, x, u):            # a nonlinear, time-varying field, on any sequence
        return [float(np.tanh(A[i].dot(np.asarray(x)))) + b[i] * u[0] * np.cos(t)
                for i in range(n)]

    x = rng.standard_normal(n)
    for k in range(20):
        u = rng.standard_normal(1)
        fast = rk4_zoh_floats(rhs, 0.1 * k, x.tolist(), u.tolist(), 0.05, 3)
        x = rk4_zoh(lambda t, x, u: np.array(rhs(t, x, u)), 0.1 * k, x, u, 0.05, 3)
        assert fast == x.tolist()


def _law(m, use_theta2=True, **robust):
    rng = np.random.default_rng(m)
    n, s, d, p = 4, 6, 3, 2
    A_c = -np.eye(n) + 0.3 * np.triu(rng.standard_normal((n, n)), 1)
    spd = [(lambda a: a @ a.T + k * np.eye(k))(rng.standard_normal((k, k))) for k in (s, d, p, d)]
    return AdaptiveLaw(A_c, np.eye(n), rng.standard_normal((n, m)), spd[0], spd[1],
                       rng.standard_normal((n, d)), spd[2], spd[3] if use_theta2 else None,
                       K0=rng.standard_normal((m, s)), theta1_0=rng.standard_normal(p),
                       robustness=Robustness(**robust))


@pytest.mark.parametrize('m', [1, 2])
@pytest.mark.parametrize('use_theta2', [True, False])
def test_advance_is_forward_euler_on_the_derivatives(m, use_theta2):
    law = _law(m, use_theta2)
    rng = np.random.default_rng(7)
    for _ in range(50):
        x, F, w_bar = rng.standard_normal(4), rng.standard_normal(6), rng.standard_normal((3, 2))
        expected = law.state.as_vector() + 1e-3 * law.derivatives(x, F, w_bar).as_vector()
        law.advance(x, F, w_bar, 1e-3)
        assert np.allclose(law.state.as_vector(), expected, rtol=1e-13, atol=1e-15)
    assert use_theta2 or not law.state.theta2_hat.any()


@pytest.mark.parametrize('m', [1, 2])
@pytest.mark.parametrize('use_theta2', [True, False])
@pytest.mark.parametrize('robust', [{}, {'sigma': 0.5}])
def test_fused_step_is_effort_advance_and_V_s_in_turn(m, use_theta2, robust):
    fused, plain = _law(m, use_theta2, **robust), _law(m, use_theta2, **robust)
    rng = np.random.default_rng(3)
    for k in range(60):
        x, F, w_bar = rng.standard_normal(4), rng.standard_normal(6), rng.standard_normal((3, 2))
        dt = 1e-3 * (1 + k % 3)          # dt changes, as in real time
        adapt = k % 7 != 0
        u, V_s = fused.step_with_lyapunov(x, F, w_bar, dt, adapt)
        u_plain = plain.effort(F, w_bar)
        if adapt:
            plain.advance(x, F, w_bar, dt)
        assert np.allclose(u, u_plain, rtol=1e-13, atol=1e-15)
        assert V_s == pytest.approx(plain.V_s(x), rel=1e-14)
        assert np.allclose(fused.state.as_vector(), plain.state.as_vector(),
                           rtol=1e-12, atol=1e-14)
    assert use_theta2 or not fused.state.theta2_hat.any()


def test_sigma_leakage_scales_every_parameter_then_adds_the_laws():
    law = _law(1, sigma=2.0)
    x, F, w_bar = np.ones(4), np.ones(6), np.ones((3, 2))
    before = law.state.as_vector()
    der = law.derivatives(x, F, w_bar).as_vector()
    law.advance(x, F, w_bar, 1e-2)
    assert np.allclose(law.state.as_vector(), before * (1 - 2e-2) + 1e-2 * der, rtol=1e-13)


@pytest.mark.parametrize('a0, a1', [(16.0, 8.0), (10.0, 2.0), (3.0, 8.0)])
def test_closed_form_expm_of_the_reference_model(a0, a1):
    A = np.array([[0.0, 1.0], [-a0, -a1]])
    for t in np.linspace(0.0, 3.0, 31):
        assert np.allclose(expm_companion(a0, a1, t), expm(A * t), rtol=1e-12, atol=1e-14)


# Relative agreement of whole runs, measured 2026-12-15: van der Pol 6.5e-16, one-link 7.4e-14,
# the paper's flexible-joint gains 3.2e-18. The tuned flexible joint (Y = 1e5) amplifies the
# rounding difference of the two orders of operation to 2.3e-6 over its 15 000 stiff steps
# (2.3e-9 with the gains shipped before); its single steps agree to rounding (tests above).
WHOLE_RUN = {'van_der_pol': 1e-12, 'one_link': 1e-12, 'flexible_joint_paper': 1e-12,
             'flexible_joint': 1e-5}


@pytest.mark.parametrize('name', list(WHOLE_RUN))
def test_whole_run_equals_the_plain_implementation(name):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    steps = int(round(exp.duration * 1e9 / exp.sample_period_ns))
    ours = run_closed_loop(*exp.build(), exp.sample_period_ns, steps)
    plant, reference, controller = exp.build()
    plant.float_path = False
    plain = run_closed_loop(plant, reference, PaperController(controller), exp.sample_period_ns,
                            steps)
    for a, b in ((ours.u, plain.u), (ours.x, plain.x), (ours.adaptive, plain.adaptive)):
        assert np.abs(a - b).max() <= WHOLE_RUN[name] * np.abs(b).max()
