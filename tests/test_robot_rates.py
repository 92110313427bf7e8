"""
The configurations for a robot's 1 kHz loop, run offline on their nominal plants.

Each starts from the nominal model (K0, Phi0, theta1_0) with gains from adaptive-ros-tune;
the arms' plants apply each command a period late (input_delay 1), as a robot loop with its
controller in another process does; at 500 Hz the laws are normalised. The runs are deterministic: each is held
to its measured figure, and to the issue's bound. The campaigns of the README measure the
same configurations over +-20 % plants, frozen against adapting.
"""

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from conftest import CONFIG

# configuration: (measured max |e| per joint (rad), the bound, measured max |u| per joint,
# the effort bound)
CASES = {'one_link_1khz': ((4.512e-05,), 1e-3, (10.98,), None),
         'one_link_500hz': ((8.802e-05,), 1e-3, (13.28,), None),
         'flexible_joint_1khz': ((1.143e-05,), 1e-2, (0.5086,), 3.0),
         'two_link_1khz': ((2.660e-04, 8.159e-04), 1e-3, (38.00, 16.26), None)}


def run(name, **controller):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    plant, reference, ctl, sup = build_trials(exp, [{'adaptive_controller': controller}])[0]
    steps = int(round(exp.duration * 1e9 / exp.sample_period_ns))
    return run_closed_loop(plant, reference, ctl, exp.sample_period_ns, steps, sup)


@pytest.mark.parametrize('name', sorted(CASES))
def test_a_robot_rate_configuration_meets_its_bound(name):
    measured, bound, effort, effort_bound = CASES[name]
    rec = run(name)
    assert rec.diverged_at_ns is None and not rec.fault.any()
    error = np.abs(rec.x[:, :len(measured)]).max(axis=0)
    assert (error <= bound).all()
    np.testing.assert_allclose(error, measured, rtol=1e-3)    # its figures, to their digits
    np.testing.assert_allclose(np.abs(rec.u).max(axis=0), effort, rtol=1e-3)
    if effort_bound is not None:
        assert np.abs(rec.u).max() <= effort_bound


def test_the_one_link_arm_adapts_past_its_nominal_start():
    # after the mass change (at 0.5 s) the laws frozen at the nominal start keep 2.9 times
    # the error of the adapting ones (measured, deterministic: held to the figures)
    adapting, frozen = run('one_link_1khz'), run('one_link_1khz', start_frozen=True)
    late = adapting.t_ns >= 1_000_000_000
    assert (frozen.adaptive == frozen.adaptive[0]).all()          # held from the start
    assert np.abs(adapting.x[late, 0]).max() == pytest.approx(4.482e-05, rel=1e-3)
    assert np.abs(frozen.x[late, 0]).max() == pytest.approx(1.309e-04, rel=1e-3)
