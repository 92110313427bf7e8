"""References: continuity and analytic derivatives of (41)-(42); the exact reference model (27)."""

import numpy as np
import pytest

from adaptive_ros.core.integrate import rk4_zoh
from adaptive_ros.references import FlexibleJointTrajectory, ReferenceModel, Sine

TRAJ = FlexibleJointTrajectory()
SWITCHES = (0.333, 0.666, 0.999)


def test_final_value():
    assert TRAJ.sample(2.0)[0] == pytest.approx(2.38 * (0.999 + 0.666 - 0.333) / 2)
    assert TRAJ.sample(2.0)[0] == pytest.approx(1.5851, abs=1e-4)


@pytest.mark.parametrize('t_s', SWITCHES)
def test_position_velocity_acceleration_continuous_at_switches(t_s):
    eps = 1e-9
    before, after = TRAJ.sample(t_s - eps), TRAJ.sample(t_s + eps)
    assert after[:3] == pytest.approx(before[:3], abs=1e-6)


def test_jerk_jumps_where_the_paper_says():
    assert TRAJ.sample(1e-12)[3] == pytest.approx(1.19 * (np.pi / 0.333) ** 2, rel=1e-6)
    assert TRAJ.sample(1e-12)[3] == pytest.approx(105.9, abs=0.1)
    assert TRAJ.sample(0.333 - 1e-9)[3] == pytest.approx(-105.9, abs=0.1)
    assert TRAJ.sample(0.333 + 1e-9)[3] == 0.0


@pytest.mark.parametrize('t', [0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 0.8, 0.95, 1.2])
@pytest.mark.parametrize('order', [1, 2, 3, 4])
def test_derivatives_match_finite_differences(t, order):
    h = 1e-5
    # central difference of the (order - 1)-th signal
    diff = (TRAJ.sample(t + h)[order - 1] - TRAJ.sample(t - h)[order - 1]) / (2 * h)
    scale = max(1.0, abs(TRAJ.sample(t)[order]))
    assert TRAJ.sample(t)[order] == pytest.approx(diff, abs=1e-5 * scale * 10 ** order)


def test_sine_derivatives():
    s = Sine({'amplitude': 0.5, 'omega': 3.0, 'phase': 0.2, 'offset': 0.1})
    t, h = 0.7, 1e-6
    for order in range(1, 5):
        diff = (s.sample(t + h)[order - 1] - s.sample(t - h)[order - 1]) / (2 * h)
        assert s.sample(t)[order] == pytest.approx(diff, rel=1e-6)


def test_reference_model_is_the_solution_of_27():
    ref = ReferenceModel()

    def f(t, x, u):
        return np.array([x[1], -16.0 * x[0] - 8.0 * x[1] + np.sin(20.0 * t)])

    x, dt = np.zeros(2), 1e-3
    for k in range(2000):
        x = rk4_zoh(f, k * dt, x, np.zeros(1), dt, 4)
    exact = ref.sample(2.0)
    assert exact[:2] == pytest.approx(x, abs=1e-9)
    assert exact[2] == pytest.approx(np.sin(40.0))
    assert ref.sample(0.0)[:2] == pytest.approx([0.0, 0.0], abs=1e-15)
