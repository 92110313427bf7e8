"""The benchmark's baseline computes the same numbers (timings are printed, never asserted)."""

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.batch import run_batch
from adaptive_ros.config import load_experiment
from adaptive_ros.tools.bench import bench_offline
from adaptive_ros.tools.bench import bench_period
from adaptive_ros.tools.bench import bench_step
from adaptive_ros.tools.bench import EXAMPLES
from adaptive_ros.tools.bench import plain_flexible_joint_batch
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG

LINK_AT_HALF_A_SECOND = 0.7927167556643474     # rad, flexible_joint.yaml at t = 0.5 s


@pytest.mark.parametrize('name', EXAMPLES)
def test_step_equals_the_paper_direct_baseline(name):
    # From the same random parameters (every law moves the effort from the first step), the fast
    # step and the paper-direct one give the same efforts and parameters: measured 2e-16 to 1e-15
    # relative over 300 steps.
    r = bench_step(name, n=300, random_start=True)
    assert r['max_rel_effort_difference'] <= 1e-12
    assert r['max_rel_parameter_difference'] <= 1e-12


@pytest.mark.parametrize('name', EXAMPLES)
def test_offline_loop_equals_the_loop_on_the_baseline(name):
    r = bench_offline(name, steps=500)
    assert r['max_effort_difference'] <= 1e-9


def test_the_plain_batch_baseline_is_the_packages_batch():
    # the straightforward NumPy batch the batched loop is timed beside computes the same run:
    # the link angle half a second into the move within 6.9e-15 relative here (1.7e-16 at
    # 0.3 s, 7.0e-16 after the whole 1.5 s). The tuned flexible joint amplifies rounding (one
    # ulp of K moves its own run by 7.7e-6, test_batch), so the sums in another order part a
    # little; the bound is that figure's decade.
    exp = load_experiment(f'{CONFIG}/flexible_joint.yaml')
    steps = steps_of(0.5, exp.sample_period_ns)
    plain = plain_flexible_joint_batch(2, steps)
    ours = run_batch(build_trials(exp, [{}] * 2), exp.sample_period_ns, steps, record=True)
    link = ours.record['positions'][:, steps, 0]
    assert link[0] == pytest.approx(LINK_AT_HALF_A_SECOND, rel=1e-9)   # moving
    assert np.abs(plain['final_link'] - link).max() <= 1e-13 * np.abs(link).max()


def test_a_control_periods_work_is_timed_on_the_experiments_own_states():
    # the row's sizes are the structure's (the UR5's base parameters: 42), and the time is
    # the supervisor's whole sample, the same run as the offline loop's
    r = bench_period('ur5_1khz', {'regressor': 'base'}, steps=200)
    assert r['dims'] == 'N=6 p=42' and r['example'] == 'ur5_1khz regressor=base'
    assert 0.0 < r['median_us'] <= r['p99_us']
    assert r['share_of_period'] == pytest.approx(r['median_us'] * 1e3 / 1_000_000)
