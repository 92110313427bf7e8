"""
adaptive-ros-tune: a gain search on a Monte-Carlo set, reproducible and resumable.

Small searches on the one-link example (6 plants over 0.1 s per candidate). A seed gives the
same study; the best candidate's cost is what its gains cost when measured again; best.yaml
runs as an experiment of its own; a study resumes from its storage up to ``candidates``.
"""

import json
import math

import numpy as np
import pytest
import yaml

from adaptive_ros.batch.campaign import run_chunk
from adaptive_ros.batch.tune import apply_gains
from adaptive_ros.batch.tune import candidate
from adaptive_ros.batch.tune import cost
from adaptive_ros.batch.tune import load_tune
from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.tools import tune as cli
from conftest import CONFIG

SPEC = {'experiment': f'{CONFIG}/one_link.yaml',
        'campaign': {'trials': 6, 'seed': 2, 'chunk': 3, 'duration': 0.1,
                     'draw': {'plant_simulator.parameters.m': {'uniform': [0.8, 1.2]}}},
        'search': {'adaptive_controller.Y': [0.3, 3.0], 'adaptive_controller.Z': [0.3, 3.0]},
        'cost': {'percentile': 95, 'effort_limit': 200.0},
        'sampler': 'tpe', 'candidates': 6, 'seed': 4}


def write(tmp_path, **changes) -> str:
    path = tmp_path / 'tune.yaml'
    path.write_text(yaml.safe_dump({**SPEC, **changes}))
    return str(path)


def run(tmp_path, name, **changes) -> dict:
    out = tmp_path / name
    assert cli.main([write(tmp_path, **changes), '--output', str(out), '--workers', '1']) == 0
    return json.loads((out / 'report.json').read_text())


@pytest.fixture(scope='module')
def study(tmp_path_factory):
    d = tmp_path_factory.mktemp('tune')
    return d, run(d, 'a')


def test_the_best_candidate_costs_what_its_gains_cost(study):
    d, report = study
    assert report['candidates'] == 6 and len(report['history']) == 6
    best = report['best']
    assert best['cost'] == min(h['cost'] for h in report['history'])
    spec = load_tune(str(d / 'tune.yaml'))
    again, _ = cost(spec, run_chunk(spec.campaign, 0, spec.campaign.total,
                                    candidate(spec, best['factors'])))
    assert again == best['cost']


def test_best_yaml_is_an_experiment_with_the_best_gains(study):
    d, report = study
    exp = load_experiment(report['best_yaml'])
    base = load_experiment(f'{CONFIG}/one_link.yaml')
    for name, factor in report['best']['factors'].items():
        param = name.split('.', 1)[1]
        np.testing.assert_allclose(exp.nodes['adaptive_controller'][param],
                                   np.array(base.nodes['adaptive_controller'][param]) * factor,
                                   rtol=1e-15)


def test_the_same_seed_gives_the_same_study(study):
    d, report = study
    again = run(d, 'b')
    assert again['history'] == report['history']
    assert again['best']['factors'] == report['best']['factors']


def test_a_study_resumes_from_its_storage(tmp_path):
    first = run(tmp_path, 'r', candidates=3)
    resumed = run(tmp_path, 'r', candidates=6)
    assert resumed['candidates'] == 6
    assert resumed['history'][:3] == first['history']


def test_cma_es_searches_too(tmp_path):
    report = run(tmp_path, 'c', sampler='cmaes')
    assert report['sampler'] == 'cmaes' and report['candidates'] == 6
    assert report['best']['cost'] < 1.0          # a feasible candidate was found


@pytest.mark.parametrize('name', ['van_der_pol', 'one_link', 'flexible_joint', 'two_link'])
def test_a_factor_on_A_c_scales_its_poles_in_its_form(name):
    from adaptive_ros.batch.tune import derivative_orders
    from adaptive_ros.batch.tune import scaled_poles
    p = load_experiment(f'{CONFIG}/{name}.yaml').nodes['adaptive_controller']
    n = int(round(len(p['A_c']) ** 0.5))
    A_c, B0 = np.array(p['A_c']).reshape(n, n), np.array(p['B0']).reshape(n, -1)
    K0 = None if p['K0'] is None else np.array(p['K0']).reshape(B0.shape[1], -1)
    c = 1.490809838317501                # a factor a tuner drew (1.5 hid a rounding)
    new, K0_new = scaled_poles(A_c, c, B0, K0)
    # poles times the factor: the characteristic polynomial's k-th coefficient times 1.5^k (its
    # repeated roots, the flexible joint's fourfold -80, are too ill-conditioned to compare)
    np.testing.assert_allclose(np.poly(new), np.poly(A_c) * c ** np.arange(n + 1),
                               rtol=1e-12)
    order = derivative_orders(A_c)
    chain = [(i, j) for i in range(n) for j in range(n) if A_c[i, j] == 1.0
             and np.count_nonzero(A_c[i]) == 1]
    assert all(new[i, j] == 1.0 for i, j in chain)                  # the chains stay
    if K0 is not None:                   # the arm: A = [[0, I], [0, 0]], so A_c' = A + B0 K0'
        A = np.zeros((n, n))
        A[:2, 2:] = np.eye(2)
        np.testing.assert_allclose(A + B0 @ K0_new, new, rtol=1e-15)
        assert list(order) == [0, 0, 1, 1]


# ------------------------------------------------------------------ the objective itself
def test_the_cost_is_the_percentile_of_the_max_errors_asked_for(tmp_path):
    # a skewed set: its median, its 95th percentile and its largest all differ
    err = np.array([1e-4] * 15 + [2e-4, 5e-4, 1e-3, 4e-3, 9e-3])
    columns = {'max_error': err, 'max_effort': np.full(20, 10.0),
               'failed': np.zeros(20, bool), 'saturated_samples': np.zeros(20, int),
               'outcome': np.full(20, 'tracked', dtype=object)}
    for pct in (95, 50, 80):
        spec = load_tune(write(tmp_path, cost={'percentile': pct, 'effort_limit': 50.0}))
        # the percentile by its definition: linear between the sorted values around rank
        rank = pct / 100 * (len(err) - 1)
        lo, frac = int(np.floor(rank)), rank - np.floor(rank)
        s = np.sort(err)
        expected = s[lo] + frac * (s[min(lo + 1, len(s) - 1)] - s[lo])
        value, figures = cost(spec, columns)
        assert value == pytest.approx(expected, rel=1e-12), pct
        assert figures[f'p{pct}_max_error'] == value
    assert cost(load_tune(write(tmp_path)), columns)[0] == pytest.approx(0.00425, rel=1e-12)


def test_a_trial_over_the_effort_limit_or_failed_makes_the_candidate_infeasible(tmp_path):
    spec = load_tune(write(tmp_path, cost={'percentile': 95, 'effort_limit': 50.0}))
    base = {'max_error': np.full(10, 1e-4), 'max_effort': np.full(10, 50.0),
            'failed': np.zeros(10, bool), 'saturated_samples': np.array([0] * 9 + [3]),
            'outcome': np.array(['tracked'] * 9 + ['saturated'], dtype=object)}
    assert cost(spec, base)[0] == pytest.approx(1e-4)            # at the limit: feasible
    over = dict(base, max_effort=np.array([50.0] * 8 + [50.5, 60.0]))
    value, figures = cost(spec, over)
    assert value == 1.2 and figures['over_effort_limit'] == 2    # 1 + the share that broke it
    failed = dict(over, failed=np.array([True] + [False] * 9))
    assert cost(spec, failed)[0] == 1.3 and cost(spec, failed)[1]['failed'] == 1
    nan = dict(base, max_effort=np.array([np.nan] + [10.0] * 9))  # a trial with no figure
    assert cost(spec, nan)[0] == 1.1
    # saturated samples count only when bounded: at the bound feasible, over it not
    for bound, expected in ((3, 1e-4), (2, 1.1), (0, 1.1)):
        spec = load_tune(write(tmp_path, cost={'effort_limit': 50.0,
                                               'saturated_samples': bound}))
        assert cost(spec, base)[0] == pytest.approx(expected), bound
    assert cost(spec, base)[1]['saturated'] == 1
    # the set's outcomes are reported beside the cost, not in it
    assert cost(spec, base)[1]['outcomes'] == {
        'tracked': 9, 'saturated': 1, 'lost': 0, 'tracked_share': 0.9, 'saturated_share': 0.1,
        'lost_share': 0.0}


def test_every_gain_is_searched_log_uniformly_in_its_bounds(study):
    # the study's own record of each candidate: Optuna's distribution of each factor is the
    # log-uniform one between the file's bounds, and each gain tried is the start's times it
    import optuna
    d, report = study
    storage = f"sqlite:///{d / 'a' / 'study.db'}"
    trials = optuna.load_study(study_name='adaptive_ros', storage=storage).trials
    base = load_experiment(f'{CONFIG}/one_link.yaml').nodes['adaptive_controller']
    spec = load_tune(str(d / 'tune.yaml'))
    for trial in trials:
        for name, (low, high) in SPEC['search'].items():
            dist = trial.distributions[name]
            assert isinstance(dist, optuna.distributions.FloatDistribution)
            assert (dist.low, dist.high, dist.log) == (low, high, True)
            assert low <= trial.params[name] <= high
        gains = candidate(spec, trial.params)['adaptive_controller']
        for name in SPEC['search']:
            param = name.split('.', 1)[1]
            assert gains[param] == [v * trial.params[name] for v in base[param]]
    # the start itself came first (every factor 1), then the search's own
    assert trials[0].params == dict.fromkeys(SPEC['search'], 1.0)
    assert any(t.params != trials[0].params for t in trials[1:])


def test_a_K0_shorter_than_x_is_refused_by_the_pole_scaling():
    from adaptive_ros.batch.tune import scaled_poles
    A_c = np.array([[0.0, 1.0], [-4.0, -4.0]])
    with pytest.raises(ValueError, match='^K0 of 1 columns: F must begin with the 2 of x$'):
        scaled_poles(A_c, 1.5, np.array([[0.0], [1.0]]), np.array([[-4.0]]))


def test_a_searched_A_c_moves_every_pole_and_K0_follows_into_the_file():
    # every shipped law's tune file searches A_c: a candidate's poles are the start's times
    # the factor, K0 moves with it so that A_c - B0 K0 (the nominal plant K_g cancels) stays,
    # and what --apply writes over several lines reads back as the candidate's values
    spec = load_tune(f'{CONFIG}/tuning/two_link_1khz.yaml')
    start = load_experiment(spec.campaign.experiment_path,
                            overrides=spec.start).nodes['adaptive_controller']
    factors = {g.name: 1.0 for g in spec.gains}
    factors.update({'adaptive_controller.A_c': 1.3, 'adaptive_controller.Y': 2.0})
    gains = candidate(spec, factors)['adaptive_controller']
    B0 = np.array(start['B0']).reshape(4, 2)
    A_c0, K00 = np.array(start['A_c']).reshape(4, 4), np.array(start['K0']).reshape(2, 4)
    A_c, K0 = np.array(gains['A_c']).reshape(4, 4), np.array(gains['K0']).reshape(2, 4)
    np.testing.assert_allclose(np.poly(A_c), np.poly(A_c0) * 1.3 ** np.arange(5), rtol=1e-12)
    np.testing.assert_allclose(A_c - B0 @ K0, A_c0 - B0 @ K00, atol=1e-9)
    assert gains['Y'] == [2.0 * v for v in start['Y']] and gains['R'] == start['R']
    with open(spec.campaign.experiment_path, encoding='utf-8') as fh:
        text = fh.read()
    added = {'sigma': [0.25, 0.5]}             # a gain the file does not set: a line of its own
    new = apply_gains(text, {'adaptive_controller': {**added, **gains}})
    assert len(new.split('\n')) == len(text.split('\n')) + 1     # each list on its lines
    tree = yaml.safe_load(new)
    written = tree['/**/adaptive_controller']['ros__parameters']
    for key, value in {**gains, **added}.items():
        assert written[key] == value, key


GAIN = 'tune.search.adaptive_controller.Y'
BOUNDS = '[low, high] with 0 < low < high'
# a change to a good file: the parameter named, what it expects, what it was given
REFUSED = [
    ({'search': {'plant_simulator.nothing': [0.5, 2.0]}}, 'tune.search.plant_simulator.nothing',
     "'node.parameter' the experiment sets", 'plant_simulator.nothing'),
    ({'search': {'controller.Y': [0.5, 2.0]}}, 'tune.search.controller.Y',
     "'node.parameter' the experiment sets", 'controller.Y'),
    ({'search': {'adaptive_controller.structure': [0.5, 2.0]}},
     'tune.search.adaptive_controller.structure',
     'a gain the experiment sets (numbers to scale)', 'one_link'),
    ({'search': {'adaptive_controller.Y': [0.5]}}, GAIN, BOUNDS, [0.5]),
    ({'search': {'adaptive_controller.Y': [2.0, 0.5]}}, GAIN, BOUNDS, [2.0, 0.5]),
    ({'search': {'adaptive_controller.Y': [0.0, 0.5]}}, GAIN, BOUNDS, [0.0, 0.5]),
    ({'search': {'adaptive_controller.Y': ['a', 0.5]}}, GAIN, BOUNDS, ['a', 0.5]),
    ({'search': {'adaptive_controller.Y': [0.5, math.inf]}}, GAIN, BOUNDS, [0.5, math.inf]),
    ({'search': {'adaptive_controller.Y': 0.5}}, GAIN, BOUNDS, 0.5),
    ({'search': {}}, 'tune.search', 'at least one gain', {}),
    # an A_c whose chains of integrators cycle is not Hurwitz: the experiment refuses it
    ({'start': {'adaptive_controller.A_c': [0.0, 1.0, 1.0, 0.0]},
      'search': {'adaptive_controller.A_c': [0.5, 2.0]}}, 'adaptive_controller.A_c',
     'a Hurwitz matrix (every eigenvalue with negative real part)',
     '[[0. 1.]\n [1. 0.]] with eigenvalues [ 1. -1.]'),
    ({'start': {'plant_simulator.nothing': 1.0}}, 'tune.start.plant_simulator.nothing',
     "'node.parameter' the experiment has", 'plant_simulator.nothing'),
    ({'cost': {'median': 1}}, 'tune.cost', "a mapping of ['effort_limit', 'objective', "
     "'percentile', 'refuse', 'saturated_samples']", {'median': 1}),
    ({'cost': {'objective': 'p99'}}, 'tune.cost.objective',
     "one of ['percentile', 'cvar95', 'worst']", 'p99'),
    ({'cost': {'refuse': ['failed']}}, 'tune.cost.refuse', "a list of 'lost', 'saturated'",
     ['failed']),
    ({'certify': {'trials': 10}}, 'tune.certify',
     "a mapping of ['trials', 'seed', 'rate', 'confidence'] with a 'seed'", {'trials': 10}),
    ({'cost': {'percentile': 101}}, 'tune.cost.percentile', 'a number 0-100', 101),
    ({'cost': {'percentile': 'p95'}}, 'tune.cost.percentile', 'a number 0-100', 'p95'),
    ({'cost': {'effort_limit': 0}}, 'tune.cost.effort_limit', 'a number > 0', 0),
    ({'cost': {'effort_limit': '80'}}, 'tune.cost.effort_limit', 'a number > 0', '80'),
    ({'cost': {'saturated_samples': -1}}, 'tune.cost.saturated_samples', 'an integer >= 0', -1),
    ({'cost': {'saturated_samples': True}}, 'tune.cost.saturated_samples', 'an integer >= 0',
     True),
    ({'sampler': 'grid'}, 'tune.sampler', "one of ['tpe', 'cmaes']", 'grid'),
    ({'candidates': 0}, 'tune.candidates', 'an integer >= 1', 0),
    ({'candidates': True}, 'tune.candidates', 'an integer >= 1', True),
    ({'seed': -1}, 'tune.seed', 'an integer >= 0', -1),
    ({'seed': 1.5}, 'tune.seed', 'an integer >= 0', 1.5),
]


@pytest.mark.parametrize('change, name, expected, received', REFUSED,
                         ids=[f'{i}-{r[1]}' for i, r in enumerate(REFUSED)])
def test_a_bad_tune_file_is_refused_naming_what_it_expected(tmp_path, change, name, expected,
                                                            received):
    # in this process (tests/test_bad_input.py runs the executable on some of these): the
    # whole message, so that a refusal that names the wrong entry fails here
    with pytest.raises(ConfigurationError) as err:
        load_tune(write(tmp_path, **change))
    assert str(err.value) == str(ConfigurationError(name, expected, received))


def test_apply_writes_each_gain_in_its_own_line_nested_ones_too():
    # a structure's parameter (parameters.poles) in the section's parameters: mapping, a
    # node's own gain in its line; every other line, comments and all, as it was
    text = open(f'{CONFIG}/ur5_1khz.yaml', encoding='utf-8').read()
    new = apply_gains(text, {'adaptive_controller': {'parameters.poles': 150.0,
                                                     'P1': [0.01]}})
    changed = [(a, b) for a, b in zip(text.split('\n'), new.split('\n')) if a != b]
    assert len(new.split('\n')) == len(text.split('\n')) and len(changed) == 2, changed
    assert changed[0][1].startswith('      poles: 150.0 ') and '# A_c' in changed[0][1]
    assert changed[1][1] == '    P1: [0.01]'
    tree = yaml.safe_load(new)['/**/adaptive_controller']['ros__parameters']
    assert tree['parameters']['poles'] == 150.0 and tree['P1'] == [0.01]
    # a name the section has no mapping for is refused, naming it
    with pytest.raises(ConfigurationError, match="'adaptive_controller.structure.poles'.*a "
                       "mapping structure: in the node's section"):
        apply_gains(text, {'adaptive_controller': {'structure.poles': 1.0}})


@pytest.mark.parametrize('old, value, new', [
    # a value that outgrows the room before its comment pushes the comment along
    ('    Y: [1.0]  # c', [1.2345678901234567], '    Y: [1.2345678901234567]  # c'),
    # a comment whose column would take the line past the width comes two spaces after it
    ('    Y: [1.0]' + ' ' * 78 + '# a comment of 21 ch', [2.0],
     '    Y: [2.0]  # a comment of 21 ch'),
])
def test_apply_keeps_a_comment_where_it_fits(old, value, new):
    text = f'/**/adaptive_controller:  \n  ros__parameters:\n{old}\n'    # blanks after the name
    assert apply_gains(text, {'adaptive_controller': {'Y': value}}).split('\n')[2] == new


def test_apply_adds_what_a_section_lacks_at_its_end_and_still_finds_the_rest():
    text = ('/**/adaptive_controller:\n  ros__parameters:\n    Y: [1.0]\n'
            '/**/plant_simulator:\n  ros__parameters:\n    Y: [5.0]\n')
    new = apply_gains(text, {'adaptive_controller': {'sigma': [0.5], 'Y': [2.0]}})
    assert new == text.replace('    Y: [1.0]\n', '    Y: [2.0]\n    sigma: [0.5]\n')


def test_a_file_apply_cannot_write_is_refused_before_the_search(tmp_path):
    # after a search of an hour the file must still be whole: it is checked first, and
    # written whole or not at all
    target = tmp_path / 'ur5.yaml'
    original = open(f'{CONFIG}/ur5_1khz.yaml', encoding='utf-8').read().replace(
        '    parameters:\n      description', '    params:\n      description', 1)
    target.write_text(original)
    tune = tmp_path / 'tune.yaml'
    tune.write_text(open(f'{CONFIG}/tuning/ur5_1khz.yaml', encoding='utf-8').read().replace(
        'experiment: ../ur5_1khz.yaml', f'experiment: {CONFIG}/ur5_1khz.yaml'))
    out = tmp_path / 'out'
    code = cli.main([str(tune), '--output', str(out), '--apply', str(target)])
    assert code == 2
    assert target.read_text() == original
    assert not (out / 'study.db').exists()


def test_no_candidate_meeting_the_specification_is_said_and_never_applied(tmp_path, capsys):
    # An effort limit no candidate can keep (the one-link arm holds ~8 N·m against gravity):
    # every candidate breaks it, the tuner says so with the best one's gains and what it
    # broke, writes no best.yaml, leaves --apply's file as it was and exits 1.
    target = tmp_path / 'one_link.yaml'
    original = open(f'{CONFIG}/one_link.yaml', encoding='utf-8').read()
    target.write_text(original)
    out = tmp_path / 'out'
    code = cli.main([write(tmp_path, cost={'percentile': 95, 'effort_limit': 1.0},
                           candidates=3), '--output', str(out), '--workers', '1',
                     '--apply', str(target)])
    said = capsys.readouterr().err
    assert code == 1
    assert target.read_text() == original and not (out / 'best.yaml').exists()
    report = json.loads((out / 'report.json').read_text())
    best = report['best']
    assert best['feasible'] is False and best['cost'] == 2.0     # all 6 plants over the limit
    assert 'no candidate of 3 meets the specification' in said
    assert '6 of 6 plants over the effort limit 1' in said
    # the gains themselves, not factors: the start's Y times its factor
    Y = load_experiment(f'{CONFIG}/one_link.yaml').nodes['adaptive_controller']['Y']
    assert best['gains']['adaptive_controller']['Y'] == [
        y * best['factors']['adaptive_controller.Y'] for y in Y]
    assert f"adaptive_controller.Y = [{best['gains']['adaptive_controller']['Y'][0]:.4g}]" \
        in said


def test_a_feasible_best_is_printed_as_gains(study, capsys):
    d, report = study
    assert report['best']['feasible'] is True
    assert report['best']['gains'] == candidate(load_tune(str(d / 'tune.yaml')),
                                                report['best']['factors'])


def test_a_tail_objective_costs_the_cvar_or_the_worst_of_every_plant(tmp_path):
    err = np.array([1e-4] * 15 + [2e-4, 5e-4, 1e-3, 4e-3, 9e-3])
    columns = {'max_error': err, 'max_effort': np.full(20, 10.0),
               'failed': np.zeros(20, bool), 'saturated_samples': np.zeros(20, int),
               'outcome': np.full(20, 'tracked', dtype=object)}
    cvar = load_tune(write(tmp_path, cost={'objective': 'cvar95'}))
    assert cost(cvar, columns)[0] == 9e-3                # the worst 5 % of 20: one plant
    worst = load_tune(write(tmp_path, cost={'objective': 'worst'}))
    assert cost(worst, columns)[0] == 9e-3
    columns['max_error'] = np.array([1e-4] * 10 + [2e-3] * 10)
    assert cost(cvar, columns)[0] == 2e-3 and cost(worst, columns)[0] == 2e-3
    # a refused outcome makes the candidate infeasible: 1 + the share that broke it
    refuse = load_tune(write(tmp_path, cost={'objective': 'cvar95',
                                             'refuse': ['lost', 'saturated']}))
    columns['outcome'] = np.array(['tracked'] * 18 + ['saturated', 'lost'], dtype=object)
    value, figures = cost(refuse, columns)
    assert value == 1.1 and figures['refused'] == 2
    assert cost(cvar, columns)[0] == 2e-3                # not refused: the tail alone


def test_the_winner_is_certified_on_fresh_plants_and_applied_only_if_it_passes(tmp_path):
    config = tmp_path / 'one_link.yaml'
    config.write_text(open(f'{CONFIG}/one_link.yaml', encoding='utf-8').read())
    before = config.read_text()
    # 6 fresh plants cannot bound 1 % at 99.9 %: not certified, nothing applied, exit 1
    path = write(tmp_path, certify={'trials': 6, 'seed': 9}, candidates=2)
    out = tmp_path / 'few'
    assert cli.main([path, '--output', str(out), '--workers', '1', '--apply', str(config)]) == 1
    report = json.loads((out / 'report.json').read_text())
    cert = json.loads((out / 'certificate.json').read_text())
    assert report['certificate'] == cert and not cert['passed']
    assert cert['plants'] == 6 and cert['seed'] == 9 and cert['outcomes']['tracked'] == 6
    assert cert['statement'].startswith('not certified: 0 of 6 fresh plants (seed 9)')
    assert config.read_text() == before and (out / 'best.yaml').exists()
    # a bar six plants can meet: certified, then applied
    path = write(tmp_path, certify={'trials': 6, 'seed': 9, 'rate': 0.7, 'confidence': 0.99},
                 candidates=2)
    out = tmp_path / 'met'
    assert cli.main([path, '--output', str(out), '--workers', '1', '--apply', str(config)]) == 0
    assert json.loads((out / 'certificate.json').read_text())['passed']
    assert config.read_text() != before
    # the tuning plants' own seed is refused before anything runs
    with pytest.raises(ConfigurationError, match='fresh plants'):
        load_tune(write(tmp_path, certify={'seed': 2}))
