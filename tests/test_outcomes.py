"""
Each trial's outcome (adaptive_ros.batch.outcomes): tracked, saturated or lost.

The rules on hand-made columns, at and around each bound; the stretch at the limit the batch
counts held to the single run's record of the same trial, on a clamped plant (the one-link
robot's effort limit, which its largest |u| can never pass, so only the samples at the limit
can show the saturation); tails over every plant, the lost ones counted.
"""

import math

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.batch import run_batch
from adaptive_ros.batch.campaign import figures
from adaptive_ros.batch.outcomes import all_plant_errors
from adaptive_ros.batch.outcomes import classify
from adaptive_ros.batch.outcomes import counts
from adaptive_ros.batch.outcomes import load_outcomes
from adaptive_ros.batch.outcomes import OutcomeSpec
from adaptive_ros.batch.outcomes import tail
from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.loop import longest_run
from adaptive_ros.loop import run_closed_loop
from conftest import CONFIG

DT = 1e-3


def columns(**over):
    base = {'max_error': [0.01], 'failed': [False], 'saturated_samples': [0],
            'longest_saturated_samples': [0], 'samples': [1001]}
    base.update({k: [v] for k, v in over.items()})
    return base


@pytest.mark.parametrize('over, expected', [
    ({}, 'tracked'),
    ({'max_error': 0.05}, 'tracked'),                         # at the bound: not beyond it
    ({'max_error': 0.0500001}, 'lost'),
    ({'max_error': 86.9}, 'lost'),                            # a runaway that stayed finite
    ({'max_error': math.nan}, 'lost'),
    ({'max_error': math.inf}, 'lost'),
    ({'failed': True, 'max_error': 0.001}, 'lost'),           # diverged or faulted
    ({'saturated_samples': 1, 'longest_saturated_samples': 1}, 'saturated'),
    ({'failed': True, 'saturated_samples': 9, 'longest_saturated_samples': 9}, 'lost'),
], ids=['tracked', 'at the error bound', 'just beyond it', 'finite runaway', 'nan', 'inf',
        'failed', 'one sample at the limit', 'lost before saturated'])
def test_the_default_bounds(over, expected):
    assert classify(OutcomeSpec(), columns(**over), DT).tolist() == [expected]


@pytest.mark.parametrize('longest, total, expected', [
    (20, 20, 'tracked'),          # 20 ms at a stretch, 2 % of the samples: both at the bound
    (21, 21, 'saturated'),        # a stretch longer than 20 ms
    (5, 21, 'saturated'),         # short stretches, but on more than 2 % of the samples
    (5, 20, 'tracked'),
])
def test_a_stretch_at_the_limit_and_a_share_of_samples(longest, total, expected):
    spec = OutcomeSpec(saturated_for=0.02, saturated_share=0.02)
    got = classify(spec, columns(saturated_samples=total, longest_saturated_samples=longest,
                                 samples=1000), DT)
    assert got.tolist() == [expected]


def test_counts_and_shares():
    got = counts(np.array(['tracked', 'lost', 'tracked', 'saturated'], dtype=object))
    assert got == {'tracked': 2, 'saturated': 1, 'lost': 1, 'tracked_share': 0.5,
                   'saturated_share': 0.25, 'lost_share': 0.25}


def test_tails_count_every_plant_a_lost_one_without_an_error_as_infinite():
    err = np.linspace(1.0, 100.0, 100)
    failed = np.zeros(100, dtype=bool)
    finite = tail(all_plant_errors({'max_error': err, 'failed': failed}))
    for q in (50, 95, 99):
        assert finite[f'p{q}'] == float(np.percentile(err, q))
    assert finite['max'] == 100.0 and finite['cvar95'] == float(err[-5:].mean())
    # the worst plant diverged: p99 interpolates towards it, p95 and p50 do not reach it
    failed[-1] = True
    got = tail(all_plant_errors({'max_error': err, 'failed': failed}))
    assert got['p99'] == got['max'] == got['cvar95'] == math.inf
    assert got['p95'] == finite['p95'] and got['p50'] == finite['p50']
    # on a value exactly: that value, though +inf follows it (NumPy would give NaN)
    three = tail(np.array([1.0, 2.0, math.inf]))
    assert three['p50'] == 2.0 and three['p95'] == math.inf


@pytest.mark.parametrize('tree, where', [
    ({'lost_error': 0.0}, 'lost_error'), ({'lost_error': -1.0}, 'lost_error'),
    ({'saturated_for': -0.1}, 'saturated_for'), ({'saturated_share': 1.5}, 'saturated_share'),
    ({'saturated_share': True}, 'saturated_share'), ({'lost_error': 'far'}, 'lost_error'),
    ({'lost_eror': 0.1}, ''), ([0.05], ''),
])
def test_bad_bounds_are_refused_by_name(tree, where):
    with pytest.raises(ConfigurationError) as info:
        load_outcomes(tree)
    assert f"parameter 'campaign.outcomes{'.' + where if where else ''}':" in str(info.value)


def test_bounds_by_default_and_as_given():
    assert load_outcomes(None) == OutcomeSpec(0.05, 0.0, 0.0)
    assert load_outcomes({'lost_error': math.inf, 'saturated_for': 0.01}) == \
        OutcomeSpec(math.inf, 0.01, 0.0)


def test_a_clamped_plant_saturates_by_its_samples_at_the_limit_as_its_single_run_records():
    exp = load_experiment(f'{CONFIG}/one_link_1khz.yaml')
    # measured: 9 N m is at the limit on 339 samples (the longest stretch 174), 10 N m on 3,
    # 30 N m never (the largest |u| is 10.4 N m)
    limits = [9.0, 10.0, 30.0]
    over = [{'adaptive_controller': {'effort_limit': [lim]}} for lim in limits]
    steps = 500
    trials = build_trials(exp, over)
    batch = run_batch(trials, exp.sample_period_ns, steps)
    cols = figures(batch, trials[0][2].structure.error_joints)
    for i, o in enumerate(over):
        plant, reference, controller, supervisor = build_trials(exp, [o])[0]
        single = run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps,
                                 supervisor)
        assert cols['saturated_samples'][i] == np.count_nonzero(single.saturated)
        assert cols['longest_saturated_samples'][i] == longest_run(single.saturated) == \
            single.summary()['longest_saturated_samples']
    assert cols['saturated_samples'].tolist() == [339, 3, 0]
    assert cols['longest_saturated_samples'].tolist() == [174, 3, 0]
    # the clamp holds every effort at or below its limit: a screen on |u| above the limit
    # could never trip; the samples at the limit do
    assert (cols['max_effort'] <= np.array(limits)).all()
    assert classify(OutcomeSpec(), cols, DT).tolist() == ['saturated', 'saturated', 'tracked']
    # 3 ms at the limit is allowed by a 5 ms stretch and a 1 % share; 174 ms is not
    brief = OutcomeSpec(saturated_for=0.005, saturated_share=0.01)
    assert classify(brief, cols, DT).tolist() == ['saturated', 'tracked', 'tracked']
