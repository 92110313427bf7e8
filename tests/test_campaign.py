"""
adaptive-ros-campaign: a campaign's table, its reproducibility, its worst trials, Ctrl-C, Dask.

Small campaigns on the one-link example (0.2 s, 40 trials in chunks of 10). The table of a
seed is the same with one local worker, two, or a Dask cluster on loopback; each row is what
the single-run runner gives for its drawn values; the worst trials' experiment files re-run
to the same figures; an interrupted campaign leaves a valid table of the chunks finished.
"""

import io
import json
import math
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

from adaptive_ros.batch import build_trials
from adaptive_ros.batch.campaign import draw
from adaptive_ros.batch.campaign import load_campaign
from adaptive_ros.batch.campaign import overrides
from adaptive_ros.batch.campaign import run_chunk
from adaptive_ros.batch.outcomes import all_plant_errors
from adaptive_ros.batch.outcomes import counts
from adaptive_ros.batch.outcomes import tail
from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.loop import longest_run
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools import campaign as cli
from conftest import CONFIG

SPEC = {'experiment': f'{CONFIG}/one_link.yaml', 'trials': 40, 'seed': 11, 'chunk': 10,
        'duration': 0.2, 'worst': 2,
        'draw': {'plant_simulator.parameters.m': {'uniform': [0.7, 1.3]},
                 'adaptive_controller.Y': {'scale': {'log_uniform': [0.3, 3.0]}}}}


def write(tmp_path, **changes) -> str:
    path = tmp_path / 'campaign.yaml'
    path.write_text(yaml.safe_dump({**SPEC, **changes}))
    return str(path)


def table(directory) -> dict:
    return pq.read_table(os.path.join(directory, 'trials.parquet')).to_pydict()


def assert_same(a: dict, b: dict) -> None:
    assert list(a) == list(b)
    for key in a:                  # NaN (did not diverge, no fault) equals NaN here
        np.testing.assert_array_equal(np.array(a[key]), np.array(b[key]), err_msg=key)


@pytest.fixture(scope='module')
def local(tmp_path_factory):
    d = tmp_path_factory.mktemp('campaign')
    spec = write(d)
    assert cli.main([spec, '--output', str(d / 'out'), '--workers', '2']) == 0
    return spec, d / 'out'


def test_one_row_per_trial_with_the_drawn_values_and_figures(local):
    spec, out = local
    rows = table(out)
    assert rows['trial'] == list(range(40))
    values = draw(load_campaign(spec))
    assert rows['plant_simulator.parameters.m'] == list(values['plant_simulator.parameters.m'])
    for key in ('max_error', 'final_error', 'max_effort', 'max_abs_x0', 'max_abs_u0',
                'saturated_samples', 'longest_saturated_samples', 'samples', 'diverged_at_s',
                'fault_at_s', 'failed', 'outcome'):
        assert len(rows[key]) == 40, key
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['trials_done'] == 40 and not summary['interrupted']
    assert summary['failed'] == sum(rows['failed'])
    assert summary['outcomes'] == counts(np.array(rows['outcome'], dtype=object))
    assert summary['max_error'] == tail(all_plant_errors(rows))
    assert set(summary['spearman_max_error']) == set(SPEC['draw'])
    for name in summary['figures']:
        assert os.path.getsize(name) > 0


def test_a_row_is_the_single_run_of_its_drawn_values(local):
    spec, out = local
    rows = table(out)
    campaign = load_campaign(spec)
    exp, values = load_experiment(campaign.experiment_path), draw(campaign)
    for i in (0, 17, 39):
        plant, reference, controller, supervisor = build_trials(
            exp, [overrides(campaign, exp, values, i)])[0]
        tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 2000,
                             supervisor)
        ok = ~tr.fault
        assert rows['failed'][i] == bool(tr.fault.any())
        assert rows['max_error'][i] == pytest.approx(np.abs(tr.x[ok, 0]).max(), rel=1e-9)
        assert rows['max_effort'][i] == pytest.approx(np.abs(tr.u).max(), rel=1e-9)


def test_the_worst_trials_rerun_alone_to_the_same_figures(local):
    _, out = local
    summary = json.loads((out / 'summary.json').read_text())
    rows = table(out)
    assert len(summary['worst']) == 2
    for entry in summary['worst']:
        i = entry['trial']
        tr = read_trajectory(entry['mcap'])              # the recording opens
        ok = ~tr.fault
        assert entry['max_error'] == rows['max_error'][i]
        assert np.abs(tr.x[ok, 0]).max() == pytest.approx(rows['max_error'][i], rel=1e-9)
    errors = [e for e, f in zip(rows['max_error'], rows['failed']) if not f]
    if not any(e['failed'] for e in summary['worst']):
        assert summary['worst'][0]['max_error'] == max(errors)


def test_the_same_seed_gives_the_same_table_with_any_number_of_workers(local, tmp_path):
    spec, out = local
    assert cli.main([spec, '--output', str(tmp_path / 'one'), '--workers', '1']) == 0
    assert_same(table(tmp_path / 'one'), table(out))


def listening(procs) -> list[str]:
    """Return the addresses the processes (and their children) listen on."""
    import psutil
    out = []
    for proc in procs:
        p = psutil.Process(proc.pid)
        for q in [p, *p.children(recursive=True)]:
            out += [c.laddr.ip for c in q.net_connections(kind='inet')
                    if c.status == psutil.CONN_LISTEN]
    return out


@pytest.fixture
def dask_cluster(tmp_path):
    """Return the address of a Dask scheduler and two workers, each a process, on loopback."""
    from dask.distributed import Client
    bin_dir = os.path.dirname(sys.executable)
    info = tmp_path / 'scheduler.json'
    # --dashboard-address too: without it the HTTP server (health, metrics) binds every
    # interface even with --no-dashboard
    procs = [subprocess.Popen([os.path.join(bin_dir, 'dask'), 'scheduler', '--host',
                               '127.0.0.1', '--port', '0', '--dashboard-address', '127.0.0.1:0',
                               '--scheduler-file', str(info)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not info.exists() or not info.read_text().strip():
            assert time.monotonic() < deadline and procs[0].poll() is None
            time.sleep(0.1)
        time.sleep(0.2)
        for _ in range(2):
            procs.append(subprocess.Popen(
                [os.path.join(bin_dir, 'dask'), 'worker', '--scheduler-file', str(info),
                 '--host', '127.0.0.1', '--nworkers', '1', '--nthreads', '1',
                 '--dashboard-address', '127.0.0.1:0'],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        address = json.loads(info.read_text())['address']
        with Client(address, timeout='10s') as client:
            client.wait_for_workers(2, timeout=60)
            workers = client.scheduler_info()['workers']
            hosts = {w.split('://')[1].rsplit(':', 1)[0] for w in workers}
        assert address.startswith('tcp://127.0.0.1:') and hosts == {'127.0.0.1'}
        assert listening(procs) and all(ip == '127.0.0.1' for ip in listening(procs))
        yield address
        with Client(address, timeout='10s') as client:
            client.shutdown()            # the scheduler stops its workers: no SIGINT grace
    finally:
        for proc in reversed(procs):
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        for proc in procs:
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()


def test_a_dask_cluster_on_loopback_gives_the_same_table(local, dask_cluster, tmp_path):
    # a scheduler and two workers as separate processes, bound to 127.0.0.1
    spec, out = local
    assert cli.main([spec, '--output', str(tmp_path / 'dask'), '--scheduler',
                     dask_cluster]) == 0
    assert_same(table(tmp_path / 'dask'), table(out))


@pytest.mark.parametrize('stop', [signal.SIGINT, signal.SIGTERM], ids=['ctrl_c', 'sigterm'])
def test_a_stop_leaves_a_valid_table_of_the_chunks_finished(tmp_path, stop):
    spec = write(tmp_path, trials=400, chunk=10, duration=0.5)
    out = tmp_path / 'out'
    proc = subprocess.Popen([sys.executable, '-m', 'adaptive_ros.tools.campaign', spec,
                             '--output', str(out), '--workers', '1'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            # SIGINT handled as a terminal does, even if this test was started
                            # from a shell that ignores it in background jobs (a child inherits
                            # an ignored signal)
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while not (out / 'trials.parquet').exists():       # the first chunk is in
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.05)
    time.sleep(0.5)
    proc.send_signal(stop)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    rows = table(out)
    done = len(rows['trial'])
    assert 0 < done < 400 and done % 10 == 0
    assert rows['trial'] == list(range(done))             # the chunks in order
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['interrupted'] and summary['trials_done'] == done


def test_grid_points_compare_on_the_same_plants_frozen_or_adapting(tmp_path):
    # a switch and a list as grid values; every grid point gets the same draws, so the
    # frozen laws are compared with the adapting ones plant by plant
    spec = write(tmp_path, trials=6, chunk=12, worst=1, grid={
        'adaptive_controller.start_frozen': [False, True],
        'adaptive_controller.Z': [[8000.0]]})
    assert cli.main([spec, '--output', str(tmp_path / 'out'), '--workers', '1']) == 0
    rows = table(tmp_path / 'out')
    frozen = np.array(rows['adaptive_controller.start_frozen'])
    assert frozen.tolist() == [False] * 6 + [True] * 6
    m = np.array(rows['plant_simulator.parameters.m'])
    np.testing.assert_array_equal(m[:6], m[6:])
    assert rows['adaptive_controller.Z'] == [[8000.0]] * 12
    err = np.array(rows['max_error'])
    assert (err[6:] != err[:6]).all()          # the switch reached the controller


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_the_progress_line_goes_to_stderr_as_it_is_when_the_campaign_runs(tmp_path,
                                                                          monkeypatch):
    # on a terminal: trials done, the rate and the time left, on stderr as it is when the
    # campaign runs (a stream bound at import wrote elsewhere, and raised once it was closed)
    spec = write(tmp_path, trials=4, chunk=2, worst=1)
    terminal = _Terminal()
    monkeypatch.setattr(sys, 'stderr', terminal)
    assert cli.main([spec, '--output', str(tmp_path / 'out'), '--workers', '1']) == 0
    lines = terminal.getvalue().split('\r')
    assert re.fullmatch(r'campaign: 2/4 trials, [\d.,]+ trials/s, [\d,]+ s left ', lines[1])
    assert re.fullmatch(r'campaign: 4/4 trials, [\d.,]+ trials/s, 0 s left \n', lines[2])


def test_no_progress_line_where_stderr_is_no_terminal(tmp_path, capsys):
    spec = write(tmp_path, trials=2, chunk=2, worst=1)
    assert cli.main([spec, '--output', str(tmp_path / 'out'), '--workers', '1']) == 0
    assert 'trials/s' not in capsys.readouterr().err


NODES = "['plant_simulator', 'reference_generator', 'adaptive_controller']"
KEYS = ("one of ['chunk', 'draw', 'duration', 'experiment', 'grid', 'outcomes', 'seed', "
        "'trials', 'worst']")
DIST = ("one of ['uniform', 'normal', 'log_uniform'] (optionally under 'scale'), e.g. "
        '{uniform: [0.8, 1.2]}')
M = 'plant_simulator.parameters.m'
# a change to a good campaign: the parameter named, what it expects, what it was given
REFUSED = [
    ({'budget': 3}, 'campaign.budget', KEYS, 'budget'),
    ({'experiment': None}, 'campaign.experiment', 'a value', None),
    ({'trials': 0}, 'campaign.trials', 'an integer >= 1', 0),
    ({'trials': True}, 'campaign.trials', 'an integer >= 1', True),
    ({'seed': -1}, 'campaign.seed', 'an integer >= 0', -1),
    ({'chunk': 0}, 'campaign.chunk', 'an integer >= 1', 0),
    ({'worst': -1}, 'campaign.worst', 'an integer >= 0', -1),
    ({'worst': 1.5}, 'campaign.worst', 'an integer >= 0', 1.5),
    ({'duration': 0}, 'campaign.duration', 'a finite number > 0', 0),
    ({'duration': math.inf}, 'campaign.duration', 'a finite number > 0', math.inf),
    ({'duration': '1 s'}, 'campaign.duration', 'a finite number > 0', '1 s'),
    ({'draw': {'controller.Y': {'uniform': [1, 2]}}}, 'campaign.draw.controller.Y',
     f"'node.parameter' with a node of {NODES}", 'controller.Y'),
    ({'draw': {'adaptive_controller': {'uniform': [1, 2]}}}, 'campaign.draw.adaptive_controller',
     f"'node.parameter' with a node of {NODES}", 'adaptive_controller'),
    ({'draw': {M: {'beta': [1, 2]}}}, f'campaign.draw.{M}', DIST, {'beta': [1, 2]}),
    ({'draw': {M: {'uniform': [1, 2], 'normal': [1, 0.1]}}}, f'campaign.draw.{M}', DIST,
     {'normal': [1, 0.1], 'uniform': [1, 2]}),
    ({'draw': {M: 0.9}}, f'campaign.draw.{M}', DIST, 0.9),
    ({'draw': {M: {'uniform': [1]}}}, f'campaign.draw.{M}', 'two finite numbers', [1]),
    ({'draw': {M: {'uniform': [1, math.nan]}}}, f'campaign.draw.{M}', 'two finite numbers',
     [1, math.nan]),
    ({'draw': {M: {'uniform': ['a', 1]}}}, f'campaign.draw.{M}', 'two finite numbers', ['a', 1]),
    ({'draw': {M: {'uniform': [1.2, 0.8]}}}, f'campaign.draw.{M}', 'low < high', [1.2, 0.8]),
    ({'draw': {M: {'log_uniform': [0, 1]}}}, f'campaign.draw.{M}',
     'positive bounds for log_uniform', [0, 1]),
    ({'draw': {M: {'normal': [1, -0.1]}}}, f'campaign.draw.{M}', 'a standard deviation >= 0',
     [1, -0.1]),
    ({'grid': {'adaptive_controller.Z': []}}, 'campaign.grid.adaptive_controller.Z',
     'a non-empty list of values', []),
    ({'grid': {M: [0.9, 1.1]}}, 'campaign.grid', 'quantities not also drawn',
     ['adaptive_controller.Y', M, M]),
    ({'draw': {}, 'grid': {'adaptive_controller.Z': [[1.0]]}}, 'campaign.trials',
     '1, or a draw that makes the trials differ', '40 trials and nothing drawn'),
    ({'draw': {'adaptive_controller.Y': {'scale': {'normal': [-1.0, 0.1]}}}},
     'campaign.draw.adaptive_controller.Y', 'factors > 0 (that keep Y positive definite)',
     '-1.192 among the draws'),                  # the smallest of the seeded draws
    ({'draw': {'plant_simulator.parameters.mass': {'uniform': [1, 2]}}},
     'campaign.plant_simulator.parameters.mass', 'a parameter of plant_simulator in the '
     'experiment', 'parameters.mass'),
    ({'outcomes': {'lost_error': 0}}, 'campaign.outcomes.lost_error',
     'a number > 0 (rad; .inf: no bound)', 0),
    ({'draw': {'adaptive_controller.structure': {'scale': {'uniform': [1, 2]}}}},
     'campaign.adaptive_controller.structure', 'a number or list of numbers set in the '
     'experiment (to scale)', 'one_link'),
]


@pytest.mark.parametrize('change, name, expected, received', REFUSED,
                         ids=[f'{i}-{r[1]}' for i, r in enumerate(REFUSED)])
def test_a_bad_campaign_is_refused_naming_what_it_expected(tmp_path, change, name, expected,
                                                           received):
    # in this process (tests/test_bad_input.py runs the executable on some of these): the
    # whole message, so that a refusal that names the wrong entry fails here
    tree = {**SPEC, **change}
    if tree['experiment'] is None:
        del tree['experiment']
    (tmp_path / 'c.yaml').write_text(yaml.safe_dump(tree))
    with pytest.raises(ConfigurationError) as err:
        load_campaign(str(tmp_path / 'c.yaml'))
    assert str(err.value) == str(ConfigurationError(name, expected, received))


def test_a_campaign_that_sets_only_its_draw_takes_the_documented_defaults(tmp_path):
    # the format's defaults (adaptive_ros.batch.campaign): 100 trials, seed 0, chunks of 250,
    # the 3 worst rerun, the experiment's own duration; seed 0 and worst 0 are accepted
    (tmp_path / 'c.yaml').write_text(yaml.safe_dump({'experiment': SPEC['experiment'],
                                                     'draw': SPEC['draw']}))
    c = load_campaign(str(tmp_path / 'c.yaml'))
    exp = load_experiment(SPEC['experiment'])
    assert (c.trials, c.seed, c.chunk, c.worst, c.duration) == (100, 0, 250, 3, exp.duration)
    (tmp_path / 'c.yaml').write_text(yaml.safe_dump({**SPEC, 'seed': 0, 'worst': 0}))
    assert (load_campaign(str(tmp_path / 'c.yaml')).seed,
            load_campaign(str(tmp_path / 'c.yaml')).worst) == (0, 0)


@pytest.mark.parametrize('text, expected, received', [
    ('[1, 2]\n', "a mapping of ['chunk', 'draw', 'duration', 'experiment', 'grid', "
     "'outcomes', 'seed', 'trials', 'worst']", 'list'),
    ('trials: [1\n', 'a well-formed YAML file', 'while parsing a flow sequence'),
])
def test_a_campaign_that_is_no_mapping_is_refused_naming_its_file(tmp_path, text, expected,
                                                                  received):
    path = tmp_path / 'c.yaml'
    path.write_text(text)
    with pytest.raises(ConfigurationError) as err:
        load_campaign(str(path))
    assert str(err.value) == str(ConfigurationError(str(path), expected, received))


def test_a_section_the_experiment_has_is_not_written_over():
    from adaptive_ros.batch.campaign import with_sections
    text = '/plant_simulator:\n  ros__parameters:\n    substeps: 4\n'
    with pytest.raises(ConfigurationError) as err:
        with_sections(text, {'plant_simulator': {'substeps': 8}})
    assert str(err.value) == str(ConfigurationError(
        '/plant_simulator', 'a section name the experiment does not use', '/plant_simulator'))


def test_the_error_of_an_integral_controller_is_the_link_s_not_sigma(tmp_path):
    # flexible_joint_1khz's x is [sigma, e1, ...]: a row's max_error and final_error, and the
    # one run's summary, are e1's
    spec = write(tmp_path, experiment=f'{CONFIG}/flexible_joint_1khz.yaml', trials=2, chunk=2,
                 worst=0, duration=0.3,
                 draw={'plant_simulator.parameters.mgl': {'uniform': [0.4, 0.6]}})
    campaign = load_campaign(spec)
    rows = run_chunk(campaign, 0, 2)
    exp, values = load_experiment(campaign.experiment_path), draw(campaign)
    for i in (0, 1):
        trial = build_trials(exp, [overrides(campaign, exp, values, i)])[0]
        tr = run_closed_loop(*trial[:3], exp.sample_period_ns, 300, trial[3])
        e1 = np.abs(tr.positions[:, 0] - tr.reference[:, 0])
        assert tr.integral_states == 1 and rows['max_abs_x0'][i] != rows['max_error'][i]
        assert rows['max_error'][i] == rows['max_abs_x1'][i] == pytest.approx(e1.max(),
                                                                              rel=1e-9)
        assert rows['final_error'][i] == rows['final_abs_x1'][i]
        assert tr.summary()['max_position_error'] == np.abs(tr.x[:, 1]).max()


# ------------------------------------------------------------------ outcomes, independently
def edited(tmp_path, name, **params) -> str:
    """Return a copy of config/<name>.yaml with ``params`` ({'node.key': value}) written in."""
    tree = yaml.safe_load(open(f'{CONFIG}/{name}.yaml', encoding='utf-8'))
    for key, value in params.items():
        node, _, param = key.partition('.')
        section = tree['/**' if node == '/**' else f'/**/{node}']['ros__parameters']
        *parents, last = param.split('.')
        for part in parents:
            section = section.setdefault(part, {})
        section[last] = value
    path = tmp_path / f'{name}_{len(list(tmp_path.iterdir()))}.yaml'
    path.write_text(yaml.safe_dump(tree))
    return str(path)


def single_run(path, duration):
    exp = load_experiment(path)
    plant, reference, controller = exp.build()
    return run_closed_loop(plant, reference, controller, exp.sample_period_ns,
                           int(round(duration * 1e9 / exp.sample_period_ns)),
                           exp.supervisor(controller))


#: the one-link example over a grid whose points end in each way a trial can: a plant whose
#: damping is so negative that it overflows within a few samples diverges under the laws
#: frozen at zero (zero effort) and faults first under the adapting ones (their parameters
#: go non-finite); an effort limit below gravity's torque saturates; the rest track
FAILING = {'experiment': f'{CONFIG}/one_link.yaml', 'trials': 2, 'seed': 5, 'chunk': 5,
           'duration': 0.05, 'worst': 4,
           'draw': {'plant_simulator.parameters.m': {'uniform': [0.8, 1.2]},
                    'adaptive_controller.Y': {'scale': {'log_uniform': [0.5, 2.0]}}},
           'grid': {'plant_simulator.parameters.d': [1.0, -1.0e13],
                    'adaptive_controller.start_frozen': [False, True],
                    'adaptive_controller.effort_limit': [[1000.0], [5.0]]}}


@pytest.fixture(scope='module')
def failing(tmp_path_factory):
    d = tmp_path_factory.mktemp('failing')
    spec = d / 'campaign.yaml'
    spec.write_text(yaml.safe_dump(FAILING))
    assert cli.main([str(spec), '--output', str(d / 'out'), '--workers', '1']) == 0
    return d, table(d / 'out'), json.loads((d / 'out' / 'summary.json').read_text())


def test_failing_trials_are_their_single_runs_failures(failing, tmp_path):
    # each row against the single run of an experiment file written here with its values
    # (not through the campaign's own overrides): diverged, faulted and saturated alike
    _, rows, summary = failing
    kinds = set()
    for i in range(len(rows['trial'])):
        path = edited(tmp_path, 'one_link', **{
            'plant_simulator.parameters.m': float(rows['plant_simulator.parameters.m'][i]),
            'plant_simulator.parameters.d': float(rows['plant_simulator.parameters.d'][i]),
            'adaptive_controller.Y': [6000.0 * float(rows['adaptive_controller.Y'][i])],
            'adaptive_controller.start_frozen': bool(rows['adaptive_controller.start_frozen'][i]),
            'adaptive_controller.effort_limit': list(rows['adaptive_controller.effort_limit'][i])})
        tr = single_run(path, FAILING['duration'])
        fault = bool(tr.fault.any())
        # a trial is followed to its first failure: a plant that overflows after its
        # controller faulted (zero effort on a plant that diverges by itself) is the fault's
        diverged = tr.diverged_at_ns is not None and not (
            fault and tr.t[np.argmax(tr.fault)] * 1e9 < tr.diverged_at_ns)
        assert rows['failed'][i] == (diverged or fault), i
        if diverged:
            assert rows['diverged_at_s'][i] == pytest.approx(tr.diverged_at_ns * 1e-9), i
            kinds.add('diverged')
        else:
            assert np.isnan(rows['diverged_at_s'][i]), i
        if fault:
            assert rows['fault_at_s'][i] == pytest.approx(tr.t[np.argmax(tr.fault)]), i
            kinds.add('fault')
        else:
            assert np.isnan(rows['fault_at_s'][i]), i
        assert rows['saturated_samples'][i] == int(tr.saturated.sum()), i
        assert rows['longest_saturated_samples'][i] == longest_run(tr.saturated), i
        lost = diverged or fault or not rows['max_error'][i] <= 0.05
        assert rows['outcome'][i] == ('lost' if lost else 'saturated' if tr.saturated.any()
                                      else 'tracked'), i
        if tr.saturated.any():
            kinds.add('saturated')
        if not (diverged or fault):
            assert rows['max_error'][i] == pytest.approx(np.abs(tr.x[:, 0]).max(), rel=1e-9)
            kinds.add('ok')
    assert kinds == {'diverged', 'fault', 'saturated', 'ok'}         # every kind is here
    assert summary['failed'] == sum(rows['failed']) > 0
    assert 0 < summary['failed'] < len(rows['trial'])


def test_the_worst_are_the_failed_trials_first_earliest_first(failing):
    _, rows, summary = failing
    failed = [i for i, f in enumerate(rows['failed']) if f]
    when = {i: np.nanmin([rows['diverged_at_s'][i], rows['fault_at_s'][i]]) for i in failed}
    # the earliest failure first; of failures at one sample, the largest error so far
    expected = sorted(failed, key=lambda i: (when[i], -rows['max_error'][i]))[:FAILING['worst']]
    assert [w['trial'] for w in summary['worst']] == [rows['trial'][i] for i in expected]
    assert all(w['failed'] for w in summary['worst'])


def test_the_correlations_are_spearmans_over_the_trials_that_did_not_fail(failing):
    # ranks computed here (ties averaged) and correlated as Pearson's: Spearman's rho
    _, rows, summary = failing
    ok = ~np.array(rows['failed'])
    err = np.array(rows['max_error'])[ok]

    def ranks(a):
        order = np.argsort(a, kind='stable')
        r = np.empty(len(a))
        r[order] = np.arange(len(a))
        for v in np.unique(a):                       # ties share their mean rank
            r[a == v] = r[a == v].mean()
        return r
    for name in ('plant_simulator.parameters.m', 'adaptive_controller.Y'):
        x = np.array(rows[name], dtype=float)[ok]
        expected = np.corrcoef(ranks(x), ranks(err))[0, 1]
        assert summary['spearman_max_error'][name] == pytest.approx(expected, rel=1e-9), name
    # a quantity that takes one value over the good trials has no correlation to give
    assert 'plant_simulator.parameters.d' not in summary['spearman_max_error'] or \
        summary['spearman_max_error']['plant_simulator.parameters.d'] is None


#: the two-link arm across its payload (at 1 s): every position error of both joints
ARM = {'experiment': f'{CONFIG}/two_link.yaml', 'trials': 3, 'seed': 3, 'chunk': 3,
       'duration': 1.1, 'worst': 1,
       'draw': {'plant_simulator.parameters.m2': {'scale': {'uniform': [0.8, 1.2]}},
                'plant_simulator.initial_state': {'scale': {'uniform': [0.9999, 1.0001]}}}}


def test_an_arms_error_is_the_largest_of_its_joints_and_each_joints_by_name(tmp_path):
    spec = tmp_path / 'arm.yaml'
    spec.write_text(yaml.safe_dump(ARM))
    assert cli.main([str(spec), '--output', str(tmp_path / 'out'), '--workers', '1']) == 0
    rows = table(tmp_path / 'out')
    base = load_experiment(f'{CONFIG}/two_link.yaml').nodes['plant_simulator']
    for i in range(ARM['trials']):
        # the scale on the list parameter written in by hand: it must reach the plant
        x0 = [v * float(rows['plant_simulator.initial_state'][i])
              for v in base['initial_state']]
        path = edited(tmp_path, 'two_link', **{
            'plant_simulator.parameters.m2':
                base['parameters.m2'] * float(rows['plant_simulator.parameters.m2'][i]),
            'plant_simulator.initial_state': x0})
        tr = single_run(path, ARM['duration'])
        names = list(tr.reference_names)
        e = np.abs(tr.positions - tr.reference[:, [names.index('q1_r'), names.index('q2_r')]])
        per_joint = e.max(axis=0)
        assert rows['max_error.shoulder'][i] == pytest.approx(per_joint[0], rel=1e-9)
        assert rows['max_error.elbow'][i] == pytest.approx(per_joint[1], rel=1e-9)
        assert rows['max_error'][i] == pytest.approx(per_joint.max(), rel=1e-9)
        assert rows['final_error'][i] == pytest.approx(e[-1].max(), rel=1e-9)
        assert per_joint[1] > per_joint[0]          # the elbow's is the larger: not x_0 alone


def test_a_killed_campaign_resumes_without_redoing_a_chunk_to_the_same_file(local, tmp_path):
    # SIGKILL after a few chunks: each finished chunk is a readable file of its own; --resume
    # runs only the others and writes the very file of an unbroken run (the local fixture's,
    # two workers: the same seed gives the same table)
    spec, unbroken = local
    out = tmp_path / 'out'
    proc = subprocess.Popen([sys.executable, '-m', 'adaptive_ros.tools.campaign', spec,
                             '--output', str(out), '--workers', '1'],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    chunks = out / 'chunks'
    deadline = time.monotonic() + 120
    while len(list(chunks.glob('chunk_*.parquet'))) < 2:
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.01)
    proc.kill()
    proc.wait(30)
    kept = sorted(p.name for p in chunks.glob('chunk_*.parquet'))
    assert 2 <= len(kept) < 4, kept                      # 4 chunks of 10 trials
    for name in kept:                                    # each readable, each its own trials
        i = int(name[len('chunk_'):-len('.parquet')])
        trials = pq.read_table(chunks / name).to_pydict()['trial']
        assert trials == list(range(10 * i, 10 * i + 10))
    before = {p.name: p.stat().st_mtime_ns for p in chunks.glob('chunk_*.parquet')}
    assert cli.main([spec, '--output', str(out), '--workers', '1', '--resume']) == 0
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['chunks_resumed'] == len(kept)
    assert {n: (chunks / n).stat().st_mtime_ns for n in before} == before   # not redone
    assert (out / 'trials.parquet').read_bytes() == (unbroken / 'trials.parquet').read_bytes()
    # another campaign's chunks are not taken: its own run starts afresh
    other = write(tmp_path, seed=12)
    assert cli.main([other, '--output', str(out), '--workers', '1', '--resume']) == 0
    assert json.loads((out / 'summary.json').read_text())['chunks_resumed'] == 0
    assert table(out)['trial'] == list(range(40))
    # nor those of the same plants judged by other outcome bounds (their outcome column)
    bounds = write(tmp_path, seed=12, outcomes={'lost_error': 1.0})
    assert cli.main([bounds, '--output', str(out), '--workers', '1', '--resume']) == 0
    assert json.loads((out / 'summary.json').read_text())['chunks_resumed'] == 0
