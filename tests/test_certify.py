"""
Certification (adaptive_ros.batch.certify): what a count of fresh plants proves.

The bound against its definitions (the scenario bound at 0 failures, Clopper and Pearson's
beyond), the plants it needs, the verdict and its words on hand-made outcomes, the refusal of
the tuning plants' seed; then adaptive-ros-certify on the one-link robot's shipped 1 kHz
gains over its tune file's envelope, and on gains that lose plants there.
"""

import json
import math

import numpy as np
import pytest
from scipy.stats import beta
from scipy.stats import binom
import yaml

from adaptive_ros.batch.certify import certificate
from adaptive_ros.batch.certify import CertifySpec
from adaptive_ros.batch.certify import fresh
from adaptive_ros.batch.certify import load_certify
from adaptive_ros.batch.certify import plants_needed
from adaptive_ros.batch.certify import rate_bound
from adaptive_ros.batch.tune import load_tune
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.tools import certify as cli
from conftest import CONFIG

TUNE = f'{CONFIG}/tuning/one_link_1khz.yaml'


def test_zero_failures_give_the_scenario_bound():
    # (1 - eps)^N = 1 - confidence, and Clopper-Pearson's bound at k = 0 is the same
    for n in (10, 688, 1000):
        eps = rate_bound(0, n, 0.999)
        assert (1.0 - eps) ** n == pytest.approx(0.001, rel=1e-12)
        assert eps == pytest.approx(beta.ppf(0.999, 1, n), rel=1e-12)
    assert rate_bound(0, 1000, 0.999) == pytest.approx(0.006884, abs=1e-6)


def test_688_plants_are_the_fewest_that_bound_one_percent_at_99_9():
    assert plants_needed(0.01, 0.999) == 688
    assert rate_bound(0, 688, 0.999) <= 0.01 < rate_bound(0, 687, 0.999)
    assert 0.99 ** 688 < 0.001 < 0.99 ** 687


@pytest.mark.parametrize('k', [1, 3, 20])
def test_failures_give_clopper_pearsons_bound(k):
    # at the bound, k or fewer failures of 1 000 have the probability 1 - confidence
    eps = rate_bound(k, 1000, 0.999)
    assert binom.cdf(k, 1000, eps) == pytest.approx(0.001, rel=1e-9)
    assert rate_bound(k, 1000, 0.999) > rate_bound(k - 1, 1000, 0.999)
    assert rate_bound(1000, 1000, 0.999) == 1.0


def outcomes(tracked=0, saturated=0, lost=0):
    return {'outcome': np.array(['tracked'] * tracked + ['saturated'] * saturated
                                + ['lost'] * lost, dtype=object),
            'max_error': np.full(tracked + saturated + lost, 1e-3),
            'failed': np.zeros(tracked + saturated + lost, dtype=bool)}


@pytest.mark.parametrize('counts, passed, opening', [
    ((688, 0, 0), True, 'certified: 0 of 688 fresh plants'),
    ((687, 0, 0), False, 'not certified: 0 of 687'),
    ((999, 1, 0), False, 'NOT certified: 0 lost and 1 saturated of 1000'),
    ((999, 0, 1), False, 'NOT certified: 1 lost and 0 saturated of 1000'),
])
def test_the_verdict_and_its_words(counts, passed, opening):
    campaign = load_tune(TUNE).campaign
    cert = certificate(CertifySpec(seed=5), outcomes(*counts), campaign)
    assert cert['passed'] is passed
    assert cert['statement'].startswith(opening)
    assert cert['plants'] == sum(counts) and cert['plants_needed'] == 688
    assert cert['outcomes']['tracked'] == counts[0]


def test_the_plants_the_gains_were_tuned_on_are_refused():
    campaign = load_tune(TUNE).campaign          # its plants: seed 2
    with pytest.raises(ConfigurationError, match='fresh plants'):
        fresh(campaign, CertifySpec(seed=2), tuned_seed=2)
    again = fresh(campaign, CertifySpec(trials=30, seed=3), tuned_seed=2)
    assert (again.trials, again.seed, again.quantities) == (30, 3, campaign.quantities)


@pytest.mark.parametrize('tree, where', [
    ({'trials': 100}, 'tune.certify'), ({'seed': 1, 'plants': 3}, 'tune.certify'),
    ({'seed': -1}, 'tune.certify.seed'), ({'seed': 1, 'trials': 0}, 'tune.certify.trials'),
    ({'seed': 1, 'rate': 1.0}, 'tune.certify.rate'),
    ({'seed': 1, 'confidence': 0}, 'tune.certify.confidence'),
])
def test_a_bad_certify_mapping_is_refused_by_name(tree, where):
    with pytest.raises(ConfigurationError) as info:
        load_certify(tree)
    assert f"parameter '{where}'" in str(info.value)


def test_the_shipped_one_link_gains_are_certified_on_their_tune_envelope(tmp_path, capsys):
    # 1 000 fresh plants (seed 101; the tune file's are seed 2): all tracked, measured
    assert cli.main([TUNE, '--seed', '101', '--output', str(tmp_path), '--workers', '2']) == 0
    cert = json.loads((tmp_path / 'certificate.json').read_text())
    assert cert['passed'] and cert['plants'] == 1000 and cert['seed'] == 101
    assert cert['outcomes']['tracked'] == 1000
    assert cert['rate_bound'] == rate_bound(0, 1000, 0.999)
    assert capsys.readouterr().out.startswith('certified: 0 of 1000 fresh plants (seed 101)')
    summary = json.loads((tmp_path / 'summary.json').read_text())
    assert summary['max_error'] == cert['max_error']
    assert cli.main([TUNE, '--seed', '2', '--output', str(tmp_path / 'again')]) == 2


def test_gains_that_lose_plants_are_not_certified(tmp_path, capsys):
    # the paper's one-link gains at 1 kHz diverge (doc/robot_rates.md): every plant lost
    tree = {'experiment': f'{CONFIG}/one_link.yaml', 'trials': 1, 'seed': 0,
            'duration': 0.2, 'worst': 0,
            'grid': {'sample_period_ns': [1000000]},
            'draw': {'plant_simulator.parameters.m': {'scale': {'uniform': [0.9, 1.1]}}}}
    path = tmp_path / 'campaign.yaml'
    path.write_text(yaml.safe_dump(tree))
    code = cli.main([str(path), '--seed', '4', '--trials', '50', '--output',
                     str(tmp_path / 'out'), '--workers', '1'])
    cert = json.loads((tmp_path / 'out' / 'certificate.json').read_text())
    assert code == 1 and not cert['passed']
    assert cert['outcomes']['lost'] == 50 and cert['max_error']['p50'] == math.inf
    assert capsys.readouterr().out.startswith('NOT certified: 50 lost and 0 saturated of 50')
    # --resume takes the finished chunks and runs none again: the same certificate
    again = cli.main([str(path), '--seed', '4', '--trials', '50', '--output',
                      str(tmp_path / 'out'), '--workers', '1', '--resume'])
    summary = json.loads((tmp_path / 'out' / 'summary.json').read_text())
    assert again == 1 and summary['chunks_resumed'] == 1
    assert json.loads((tmp_path / 'out' / 'certificate.json').read_text()) == cert


ENVELOPES = [('ur5_1khz', 5.0, 6, 2.0), ('panda_1khz', 3.0, 7, 0.7)]


@pytest.mark.parametrize('arm, rated, joints, friction', ENVELOPES)
def test_each_envelope_draws_what_its_file_says(arm, rated, joints, friction):
    from adaptive_ros.batch.campaign import draw
    from adaptive_ros.batch.campaign import load_campaign
    from adaptive_ros.batch.campaign import overrides
    from adaptive_ros.config import load_experiment
    campaign = load_campaign(f'{CONFIG}/envelopes/{arm}.yaml')   # it builds a first trial
    assert campaign.total == 1000
    exp, values = load_experiment(campaign.experiment_path), draw(campaign)
    plants = [overrides(campaign, exp, values, i)['plant_simulator'] for i in range(1000)]
    assert {p['input_delay'] for p in plants} == {1, 2}
    payload = np.array([p['events.value'][0] for p in plants])
    at = np.array([p['events.time'][0] for p in plants])
    assert 0.0 <= payload.min() and payload.max() <= rated and payload.max() > 0.95 * rated
    assert 0.0 <= at.min() and at.max() <= 2.5
    for kind, high in (('armature', 0.1), ('frictionloss', friction)):
        drawn = np.array([[v for k, v in p.items() if k.startswith(f'parameters.{kind}.')]
                          for p in plants])
        assert drawn.shape == (1000, joints), kind        # every joint, every plant
        assert 0.0 <= drawn.min() and drawn.max() <= high and drawn.max() > 0.95 * high
