"""
The configurations for a robot's 1 kHz and 500 Hz loops, run offline on their nominal plants.

Each starts from the nominal model (K0, Phi0, theta1_0) with gains from adaptive-ros-tune;
the arms' plants apply each command a period late (input_delay 1), as a robot loop with its
controller in another process does; at 500 Hz the laws are normalised. The runs are
deterministic: each is held to its measured figure, and to the issue's bound. The campaigns
of doc/robot_rates.md measure the same configurations over +-20 % plants, frozen against adapting.
"""

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.models.two_link import ARM_PARAMETERS
from adaptive_ros.models.two_link import base_parameters
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG

# configuration: (measured max |e| per joint (rad), the bound, measured max |u| per joint,
# the effort bound)
CASES = {'one_link_1khz': ((1.218e-04,), 1e-3, (10.40,), None),
         'one_link_500hz': ((8.620e-05,), 1e-3, (13.48,), None),
         'flexible_joint_1khz': ((2.967e-06,), 1e-2, (0.6176,), 3.0),
         'two_link_1khz': ((6.800e-05, 3.266e-04), 1e-3, (37.99, 16.25), None),
         'two_link_1khz_margin': ((6.864e-05, 4.785e-04), 1e-3, (37.99, 16.25), None),
         'two_link_500hz': ((2.109e-04, 6.150e-04), 1e-3, (38.00, 16.25), None)}


def run(name, **controller):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    plant, reference, ctl, sup = build_trials(exp, [{'adaptive_controller': controller}])[0]
    return run_closed_loop(plant, reference, ctl, exp.sample_period_ns,
                           steps_of(exp.duration, exp.sample_period_ns), sup)


@pytest.mark.parametrize('name', sorted(CASES))
def test_a_robot_rate_configuration_meets_its_bound(name):
    measured, bound, effort, effort_bound = CASES[name]
    rec = run(name)
    assert rec.diverged_at_ns is None and not rec.fault.any()
    k = rec.integral_states                                       # past sigma, if any
    error = np.abs(rec.x[:, k:k + len(measured)]).max(axis=0)
    assert (error <= bound).all()
    np.testing.assert_allclose(error, measured, rtol=1e-3)    # its figures, to their digits
    np.testing.assert_allclose(np.abs(rec.u).max(axis=0), effort, rtol=1e-3)
    if effort_bound is not None:
        assert np.abs(rec.u).max() <= effort_bound


def test_the_one_link_arm_adapts_past_its_nominal_start():
    # after the mass change (at 0.5 s) the laws frozen at the nominal start keep 1.5 times
    # the error of the adapting ones (measured, deterministic: held to the figures)
    adapting, frozen = run('one_link_1khz'), run('one_link_1khz', start_frozen=True)
    late = adapting.t_ns >= 1_000_000_000
    assert (frozen.adaptive == frozen.adaptive[0]).all()          # held from the start
    assert np.abs(adapting.x[late, 0]).max() == pytest.approx(1.214e-04, rel=1e-3)
    assert np.abs(frozen.x[late, 0]).max() == pytest.approx(1.881e-04, rel=1e-3)


def nominal_start(name):
    """Return (K_g, Phi, theta1) the file's nominal plant and A_c imply (doc/paper.md)."""
    p = load_experiment(f'{CONFIG}/{name}.yaml').nodes
    c = p['adaptive_controller']
    n = int(round(len(c['A_c']) ** 0.5))
    a = np.array(c['A_c']).reshape(n, n)[-1]          # the driven row: e_n' = a e
    if name.startswith('two_link'):                  # A + B0 K_g = A_c, Phi = -I, theta1 = -a
        arm = {k: p['plant_simulator'][f'parameters.{k}'] for k in ARM_PARAMETERS}
        return (np.array(c['A_c']).reshape(n, n)[2:].ravel(), [-1.0, 0.0, 0.0, -1.0],
                [-v for v in base_parameters(arm)])
    if name.startswith('one_link'):
        m, l, d, g, phi = (p['plant_simulator'][f'parameters.{k}']
                           for k in ('m', 'l', 'd', 'g', 'phi'))
        ml2 = m * l * l
        assert ml2 == 1.0                             # G_hat = I: K_g in units of m l^2 = 1
        return ([a[0], a[1] + d / ml2], [-1.0],
                [16.0, 8.0 - d / ml2, -(g / l) * np.cos(phi), (g / l) * np.sin(phi), -1.0])
    return flexible_joint_start(a, c['integral_states'], p)


def flexible_joint_start(a, k, nodes):
    """(K_g, Phi, theta1) of the flexible joint for A_c's last row a with k integral states."""
    s = nodes['adaptive_controller']   # the structure's nominal parameters
    I, J, K, mgl = (s[f'parameters.{key}'] for key in ('I', 'J', 'K', 'mgl'))
    beta = nodes['plant_simulator']['parameters.beta']
    IJ = I * J
    a_sigma, a = list(a[:k]), a[k:]                  # sigma's gains are A_c's own
    return (a_sigma + [a[0], a[1] + K * beta / IJ, a[2] + K / I + K / J, a[3] + beta / J,
                       K * mgl / IJ, mgl / I, beta * mgl / IJ, -mgl / I], [-1.0],
            [-K * beta / IJ, -(K / I + K / J), -beta / J, -1.0])


def companion(p, n):
    """Return A_c (n, n), the companion form of (s + p)^n, row-major as a list."""
    A_c = np.eye(n, k=1)
    A_c[-1] = -np.poly(np.full(n, -p))[:0:-1]
    return A_c.ravel().tolist()


def test_integral_action_removes_the_offset_the_state_map_leaves():
    # On a plant whose gravity term is 20 % above the nominal one the state map measures
    # th1'' wrong at the top of the move; without integral action the loop settles where
    # A_c's last row balances that against e1 and the link stays off, with it sigma takes the
    # offset up and e1 goes to zero. Same poles, the same nominal start, 1 s of hold after
    # the move (measured, deterministic: held to the figures).
    exp = load_experiment(f'{CONFIG}/flexible_joint_1khz.yaml')
    nodes = exp.nodes
    c = nodes['adaptive_controller']
    n = int(round(len(c['A_c']) ** 0.5))
    p = -np.roots(np.r_[1.0, -np.array(c['A_c'][-1:-n - 1:-1])]).real.mean()
    A_c = companion(p, n - 1)
    without = {'integral_states': 0, 'A_c': A_c, 'R': c['R'][1:], 'B0': c['B0'][1:],
               'D0': c['D0'][1:], 'K0': flexible_joint_start(A_c[-(n - 1):], 0, nodes)[0]}
    ends = []
    for controller in ({}, without):
        over = {'plant_simulator': {'parameters.mgl': 0.6}, 'adaptive_controller': controller}
        trial = build_trials(exp, [over])[0]
        rec = run_closed_loop(*trial[:3], exp.sample_period_ns,
                              steps_of(2.5, exp.sample_period_ns), trial[3])
        assert rec.diverged_at_ns is None and not rec.fault.any()
        e1 = rec.positions[:, 0] - rec.reference[:, 0]
        ends.append(np.abs(e1[rec.t_ns >= 2_000_000_000]).max())
    print(f'max |e1| in the last 0.5 s: integral {ends[0]:.4e}, none {ends[1]:.4e}')
    assert ends == pytest.approx([1.488e-06, 4.791e-02], rel=1e-3)


@pytest.mark.parametrize('name', sorted(CASES))
def test_the_nominal_start_is_the_model_s(name):
    # K0, Phi0 and theta1_0 as written in the file are the feedback linearisation the nominal
    # plant implies with the file's A_c (to the digits the file gives them)
    c = load_experiment(f'{CONFIG}/{name}.yaml').nodes['adaptive_controller']
    K_g, Phi, theta1 = nominal_start(name)
    np.testing.assert_allclose(c['K0'], K_g, rtol=1e-6)
    np.testing.assert_allclose(c['Phi0'], Phi, rtol=0, atol=0)
    np.testing.assert_allclose(c['theta1_0'], theta1, rtol=1e-12)


def run_late(name, delay):
    """Run ``name`` with its commands applied ``delay`` periods after their states."""
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    trial = build_trials(exp, [{'plant_simulator': {'input_delay': delay}}])[0]
    return run_closed_loop(*trial[:3], exp.sample_period_ns,
                           steps_of(exp.duration, exp.sample_period_ns), trial[3])


@pytest.mark.parametrize('name, error', [('one_link_1khz', (2.264e-04,)),
                                         ('two_link_1khz_margin', (9.217e-05, 4.973e-04))])
def test_the_margin_gains_track_with_the_commands_four_periods_late(name, error):
    # searched with the commands three periods late: at four they still meet the bound
    # (measured, deterministic), where two_link_1khz.yaml's, searched at two, lose it at three
    rec = run_late(name, 4)
    assert rec.diverged_at_ns is None and not rec.saturated.any()
    np.testing.assert_allclose(np.abs(rec.x[:, :len(error)]).max(axis=0), error, rtol=1e-3)


def test_the_high_bandwidth_arm_loses_the_bound_three_periods_late():
    rec = run_late('two_link_1khz', 3)
    assert np.abs(rec.x[:, :2]).max() > 0.5 and rec.saturated.sum() > 1000
