"""References: continuity and analytic derivatives of (41)-(42); the exact reference model (27)."""

import numpy as np
import pytest

from adaptive_ros.core.integrate import rk4_zoh
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.references import FlexibleJointTrajectory
from adaptive_ros.references import JointMove
from adaptive_ros.references import ReferenceModel
from adaptive_ros.references import Sine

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


def derivative_by_differences(f, t, h=1e-3):
    """
    Richardson's O(h^4) central difference of f at t, and a bound of its error.

    The bound is the difference between the central differences at h and h/2 (which
    exceeds the O(h^2) error of either, and so the O(h^4) error of their combination) plus
    the rounding of the subtraction (a few eps |f| / h).
    """
    d1 = (f(t + h) - f(t - h)) / (2 * h)
    d2 = (f(t + h / 2) - f(t - h / 2)) / h
    rounding = 8 * np.finfo(float).eps * max(abs(f(t + h)), abs(f(t - h)), 1.0) / (h / 2)
    return (4 * d2 - d1) / 3, abs(d2 - d1) + rounding


@pytest.mark.parametrize('t', [0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 0.8, 0.95, 1.2])
@pytest.mark.parametrize('order', [1, 2, 3, 4])
def test_derivatives_match_finite_differences(t, order):
    value, bound = derivative_by_differences(lambda tau: TRAJ.sample(tau)[order - 1], t)
    assert abs(TRAJ.sample(t)[order] - value) <= bound


def test_sine_derivatives():
    s = Sine({'amplitude': 0.5, 'omega': 3.0, 'phase': 0.2, 'offset': 0.1})
    for order in range(1, 5):
        value, bound = derivative_by_differences(lambda tau: s.sample(tau)[order - 1], 0.7)
        assert abs(s.sample(0.7)[order] - value) <= bound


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
    # q_r'' is the derivative of q_r' (what a controller that follows q_r'' reads)
    assert ref.signals[3] == 'q_r_ddot'
    for t in (0.0, 0.31, 2.0):
        value, bound = derivative_by_differences(lambda tau: ref.sample(tau)[1], t)
        assert abs(ref.sample(t)[3] - value) <= bound


@pytest.mark.parametrize('times', [(0.3, 0.7, 1.2), (0.25, 0.25, 0.9)])
def test_other_switch_times_stay_continuous_and_end_where_they_should(times):
    # The paper's times make sin(pi (t + T_b)/(T_c - T_b)) equal sin(pi (t - T_b)/...) at the
    # switches by chance; other times do not, so the pieces must be written as (41)-(42) say.
    ta, tb, tc = times
    traj = FlexibleJointTrajectory({'T_a': ta, 'T_b': tb, 'T_c': tc})
    for t_s in times:
        eps = 1e-9
        assert traj.sample(t_s + eps)[:3] == pytest.approx(traj.sample(t_s - eps)[:3], abs=1e-6)
    assert traj.sample(tc + 1.0)[0] == pytest.approx(2.38 * (tc + tb - ta) / 2, rel=1e-12)
    for t in np.linspace(0.01, tc + 0.2, 23):
        for order in range(1, 5):
            if any(abs(t - s) < 2e-3 for s in times):
                continue
            value, bound = derivative_by_differences(
                lambda tau: traj.sample(tau)[order - 1], t)
            assert abs(traj.sample(t)[order] - value) <= bound


def test_constant_and_step_references():
    from adaptive_ros.references import Constant
    from adaptive_ros.references import Step
    c = Constant({'value': 0.7})
    assert c.signals == ('r_d', 'r_d_1', 'r_d_2', 'r_d_3', 'r_d_4')
    assert c.sample(0.0).tolist() == c.sample(12.5).tolist() == [0.7, 0.0, 0.0, 0.0, 0.0]
    s = Step({'initial': -0.2, 'final': 1.3, 'time': 0.5})
    assert s.sample(0.0).tolist() == s.sample(0.4999).tolist() == [-0.2, 0.0, 0.0, 0.0, 0.0]
    assert s.sample(0.5).tolist() == s.sample(9.0).tolist() == [1.3, 0.0, 0.0, 0.0, 0.0]


def test_a_repeated_flexible_joint_move_goes_back_and_forth_then_rests():
    # cycles = 2, hold 0.5 s: the move, a rest at its end, the move back, a rest at 0, twice
    once = FlexibleJointTrajectory()
    rep = FlexibleJointTrajectory({'cycles': 2, 'hold_time': 0.5})
    end = once.sample(5.0)
    leg = 0.999 + 0.5
    for t in np.linspace(0.0, 2 * leg - 1e-9, 301):
        expected = once.sample(t) if t < leg else end - once.sample(t - leg)
        np.testing.assert_array_equal(rep.sample(t), expected)
        # the 2nd cycle: t + 2 leg rounds t's last bits away (1e-11 relative here)
        np.testing.assert_allclose(rep.sample(t + 2 * leg), expected, rtol=1e-9, atol=1e-9)
    assert not rep.sample(4 * leg).any() and not rep.sample(100.0).any()    # at rest at 0
    # r_d, r_d', r_d'' continuous where the legs meet (the move starts and ends at rest)
    for t_s in (leg, 2 * leg, 3 * leg, 4 * leg):
        jump = rep.sample(t_s - 1e-9)[:3] - rep.sample(t_s)[:3]
        assert np.abs(jump).max() < 1e-6
    with pytest.raises(ConfigurationError):
        FlexibleJointTrajectory({'cycles': -1})


def test_a_joint_move_goes_out_holds_comes_back_holds_and_then_rests():
    start, goal = np.array([0.1, -1.2, 0.7]), np.array([0.6, -0.7, -0.3])
    ref = JointMove({'start': start.tolist(), 'goal': goal.tolist(), 'move_time': 1.0,
                     'hold_time': 0.5, 'cycles': 2})
    span = goal - start

    def at(t):
        return ref.sample(t).reshape(3, 3).T          # rows: q_r, q_r', q_r''

    # mid-leg out and back: half way, at the minimum-jerk blend's peak speed 15/8 span / T
    for t, sign in ((0.5, 1.0), (2.0, -1.0), (3.5, 1.0), (5.0, -1.0)):
        q, v, _ = at(t)
        np.testing.assert_array_equal(q, start + 0.5 * span)
        np.testing.assert_array_equal(v, sign * 1.875 * span)
    # the holds: at the goal after each leg out, at the start after each leg back; at rest
    # at the start once the cycles are done
    for t, where in ((1.2, goal), (1.49, goal), (2.7, start), (4.2, goal), (5.8, start),
                     (6.5, start), (60.0, start)):
        q, v, a = at(t)
        np.testing.assert_allclose(q, where, rtol=0, atol=1e-15)
        assert not v.any() and not a.any(), t
    # position, velocity and acceleration continuous: each the integral of the next
    t = np.arange(0.0, 6.5, 1e-4)
    samples = np.array([at(k) for k in t])                   # (T, 3 signals, 3 joints)
    for lower in (0, 1):
        moved = np.diff(samples[:, lower], axis=0)
        rate = 0.5 * (samples[1:, lower + 1] + samples[:-1, lower + 1]) * 1e-4
        assert np.abs(moved - rate).max() < 1e-6 * np.abs(span).max()
