"""
The net at run time (core.supervisor: net_saturated_for, net_error_bound, net_reaction).

Its rules sample by sample on the one-link robot (a stretch at the effort limit just longer
than the bound trips it, one sample shorter does not; an error beyond its bound; 'log'
changes nothing; ~/reset clears it and gives the adaptation back), the flag in ~/state and
in a run's recording, a batch with the net equal to each trial's single run, and what it is
for: two-link arms that the shipped 1 kHz gains lose (commands two periods late, their tune
file's margin, on fresh plants) stay within 0.1 rad under the net where the bare law lets
them run away by radians.
"""

import math

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.batch import run_batch
from adaptive_ros.batch.campaign import draw
from adaptive_ros.batch.campaign import figures
from adaptive_ros.batch.campaign import overrides
from adaptive_ros.batch.certify import CertifySpec
from adaptive_ros.batch.certify import fresh
from adaptive_ros.batch.tune import load_tune
from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.supervisor import state_labels
from adaptive_ros.core.supervisor import Supervisor
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.recording.run_file import write_trajectory
from conftest import CONFIG

DT = 100_000                                   # one_link.yaml: 10 kHz
REF = [0.1, 0.2, 0.05]


def one_link(**settings):
    controller = load_experiment(f'{CONFIG}/one_link.yaml').build()[2]
    controller.set_effort_limit([0.5])
    controller.law.state.K[...] = 1e4          # a large effort at once: every sample saturates
    log = []
    sup = Supervisor(controller, DT, log=lambda level, text, key: log.append((level, key, text)),
                     **settings)
    return sup, controller, log


def answer(sup, k, pos=0.0, vel=0.0):
    sup.reference(k * DT, REF)
    (cmd,) = sup.state(k * DT, lambda: ([pos], [vel]), now=0.0)
    return cmd


def test_a_stretch_at_the_limit_longer_than_the_bound_freezes_the_adaptation():
    # 0.4 ms at the limit is allowed: the 5th sample at it (0.5 ms) trips the net
    sup, controller, log = one_link(net_saturated_for=0.00045)
    flags = []
    for k in range(8):
        cmd = answer(sup, k)
        assert cmd.saturated and cmd.kind == 'control'
        flags.append(cmd.net)
    assert flags == [False] * 4 + [True] * 4
    assert not controller.adapting and sup.counts['net'] == 1
    assert [e[:2] for e in log if e[1] == 'net'] == [('error', 'net')]     # once
    assert 'an effort at its limit for 5 samples' in sup.net
    held = controller.law.state.as_vector().copy()
    answer(sup, 8)
    np.testing.assert_array_equal(controller.law.state.as_vector(), held)  # frozen
    assert 'net cleared' in sup.reset()
    assert controller.adapting and sup.net is None and not answer(sup, 9).net


def test_a_stretch_broken_by_a_sample_inside_the_limit_starts_again():
    sup, controller, _ = one_link(net_saturated_for=0.00045)
    for k in range(4):
        answer(sup, k)
    controller.set_effort_limit(None)           # one sample inside the limit
    answer(sup, 4)
    controller.set_effort_limit([0.5])
    assert [answer(sup, k).net for k in range(5, 10)] == [False] * 4 + [True]


def test_an_error_beyond_its_bound_trips_the_net_and_log_changes_nothing():
    sup, controller, log = one_link(net_error_bound=0.15, net_reaction='log')
    assert not answer(sup, 0, pos=0.2).net                  # e = 0.1 rad
    cmd = answer(sup, 1, pos=0.3)                            # e = 0.2 rad
    assert cmd.net and sup.net.startswith('a position error of 0.2 rad')
    assert controller.adapting                               # 'log': reported only
    assert any('nothing changed' in e[2] for e in log if e[1] == 'net')


def test_a_frozen_law_stays_frozen_through_a_reset_when_it_was_frozen_before():
    sup, controller, _ = one_link(net_saturated_for=0.00015)
    sup.freeze(True)
    for k in range(3):
        answer(sup, k)
    assert sup.net is not None
    sup.reset()
    assert not controller.adapting                           # as the operator had it


@pytest.mark.parametrize('key, value, expected', [
    ('net_saturated_for', -1.0, 'a finite number >= 0 (0: off)'),
    ('net_error_bound', math.inf, 'a finite number >= 0 (0: off)'),
    ('net_reaction', 'stop', "one of ['freeze', 'log']"),
])
def test_bad_net_settings_are_refused_by_name(key, value, expected):
    with pytest.raises(ConfigurationError) as info:
        load_experiment(f'{CONFIG}/one_link.yaml',
                        overrides={'adaptive_controller': {key: value}})
    assert f"parameter 'adaptive_controller.{key}': expected {expected}" in str(info.value)


def test_the_flag_is_in_the_state_and_the_recording(tmp_path):
    exp = load_experiment(f'{CONFIG}/one_link.yaml', overrides={'adaptive_controller': {
        'effort_limit': [3.0], 'net_saturated_for': 0.002}})
    plant, reference, controller = exp.build()
    supervisor = exp.supervisor(controller)
    tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 2000, supervisor)
    assert tr.net.any() and not tr.net[0]
    tripped = int(np.argmax(tr.net))
    assert tr.saturated[tripped - 20:tripped + 1].all()      # 21 samples at the limit: 2.1 ms
    labels = state_labels(tr.state_names, tr.x.shape[1])
    assert labels[-4:] == ['saturated', 'fault', 'net', 't']
    write_trajectory(str(tmp_path / 'run.mcap'), tr)
    np.testing.assert_array_equal(read_trajectory(str(tmp_path / 'run.mcap')).net, tr.net)


def lost_arms():
    """Return the two-link 1 kHz experiment and fresh plants of its envelope it loses."""
    spec = load_tune(f'{CONFIG}/tuning/two_link_1khz.yaml')
    campaign = fresh(spec.campaign, CertifySpec(seed=101), tuned_seed=spec.campaign.seed)
    exp, values = load_experiment(campaign.experiment_path), draw(campaign)
    return exp, [overrides(campaign, exp, values, i) for i in (213, 227, 294, 321)]


def largest_error(exp, over, net: float) -> float:
    over = {**over, 'adaptive_controller': {'net_saturated_for': net}}
    plant, reference, controller, supervisor = build_trials(exp, [over])[0]
    tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 4000, supervisor)
    return float(tr.summary()['max_position_error'])


def test_the_net_keeps_arms_the_bare_law_loses_within_a_tenth_of_a_radian():
    # measured: bare 2.29, 1.90, 9.70, 2.02 rad; with the net (5 ms at the limit) 0.016,
    # 0.061, 0.033, 0.045 rad
    exp, arms = lost_arms()
    for over in arms:
        assert largest_error(exp, over, 0.0) > 1.0
        assert largest_error(exp, over, 0.005) < 0.1


def test_a_batch_with_the_net_gives_each_trials_single_run():
    exp, arms = lost_arms()
    over = [{**o, 'adaptive_controller': {'net_saturated_for': 0.005}} for o in arms[:2]]
    trials = build_trials(exp, over)
    cols = figures(run_batch(trials, exp.sample_period_ns, 4000),
                   trials[0][2].structure.error_joints)
    for i, o in enumerate(arms[:2]):
        assert cols['max_error'][i] == largest_error(exp, o, 0.005)
