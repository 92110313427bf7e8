"""
The baselines beside the paper's law: PID (control_toolbox's form) and Slotine-Li.

Each reproduces a step computed by hand; PID's integral clamp and anti-windup, and
Slotine-Li's regressor and update, are held to their equations at random states (the
regressor against Pinocchio's M(q), Coriolis matrix and gravity, computed apart); a batch
of baseline trials is the one-run loop's, number for number; the comparison command runs on
a few plants.
"""

import json
import os

import numpy as np
import pytest
import yaml

from adaptive_ros.baselines import PID
from adaptive_ros.baselines import SlotineLi
from adaptive_ros.batch.loop import build_trials
from adaptive_ros.batch.loop import run_batch
from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.structures import ArmStructure
from adaptive_ros.structures import OneLinkStructure
from adaptive_ros.tools import compare
from conftest import CONFIG

TWO_LINK = f'{CONFIG}/models/two_link.urdf'
UR5 = 'example-robot-data/robots/ur_description/urdf/ur5_robot.urdf'


def two_link():
    return ArmStructure({'description': TWO_LINK})


def test_pid_reproduces_a_step_computed_by_hand():
    st = two_link()
    pid = PID(st, {'kp': [2.0, 3.0], 'ki': [4.0], 'kd': [0.5], 'i_clamp': 0.0})
    q, v = np.array([0.1, -0.2]), np.array([0.3, 0.0])
    ref = np.array([[0.5, 1.0, 0.0], [0.0, -1.0, 0.0]]).ravel()    # q_r, q_r', q_r''
    out = pid.step(0.0, q, v, ref, 0.01)
    # e = q_r - q = [0.4, 0.2], e' = [0.7, -1.0]; i = ki e dt = [0.016, 0.008]
    np.testing.assert_allclose(out.u, [2.0 * 0.4 + 0.016 + 0.5 * 0.7,
                                       3.0 * 0.2 + 0.008 - 0.5], rtol=1e-15)
    np.testing.assert_allclose(pid.law.state.vector, [0.016, 0.008], rtol=1e-15)
    out = pid.step(0.01, q, v, ref, 0.01)         # the integral goes on from there
    np.testing.assert_allclose(pid.law.state.vector, [0.032, 0.016], rtol=1e-15)
    np.testing.assert_allclose(out.params, [0.016, 0.008], rtol=1e-15)   # what u used before


def test_pid_gravity_feedforward_is_the_nominal_models_gravity():
    st = two_link()
    plain = PID(st, {'kp': [1.0]})
    fed = PID(st, {'kp': [1.0], 'gravity_feedforward': True})
    q = np.array([0.3, -0.7])
    ref = np.zeros(6)
    diff = fed.step(0.0, q, np.zeros(2), ref, 0.001).u - \
        plain.step(0.0, q, np.zeros(2), ref, 0.001).u
    # g(q) of example D's arm: links of 1 m and 1 kg, centres at mid-length, g = 9.81
    g = 9.81
    c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
    np.testing.assert_allclose(diff, [(0.5 + 1.0) * g * c1 + 0.5 * g * c12, 0.5 * g * c12],
                               rtol=1e-12)


def test_pid_integral_is_clamped_and_held_while_saturated_with_anti_windup():
    rng = np.random.default_rng(4)
    st = two_link()
    for _ in range(20):
        clamp, ki = rng.uniform(0.1, 1.0), rng.uniform(10.0, 100.0)
        q, v = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        ref = rng.uniform(-1, 1, 6)
        e = ref.reshape(2, 3)[:, 0] - q
        free = PID(st, {'kp': [1.0], 'ki': [ki], 'i_clamp': clamp})
        start = rng.uniform(-clamp, clamp, 2)
        free.law.state.vector[:] = start
        free.step(0.0, q, v, ref, 0.01)
        np.testing.assert_allclose(free.law.state.vector,
                                   np.clip(start + ki * e * 0.01, -clamp, clamp), rtol=1e-14)
        assert np.all(np.abs(free.law.state.vector) <= clamp)
        # saturated: held with anti-windup, advanced without
        held = PID(st, {'kp': [1e6], 'ki': [ki], 'i_clamp': clamp}, effort_limit=[1.0, 1.0],
                   anti_windup=True)
        held.law.state.vector[:] = start
        out = held.step(0.0, q, v, ref, 0.01)
        assert out.saturated and not out.adapted
        np.testing.assert_array_equal(held.law.state.vector, start)
        assert np.all(np.abs(out.u) <= 1.0)
        windup = PID(st, {'kp': [1e6], 'ki': [ki], 'i_clamp': clamp}, effort_limit=[1.0, 1.0])
        windup.law.state.vector[:] = start
        windup.step(0.0, q, v, ref, 0.01)
        np.testing.assert_allclose(windup.law.state.vector,
                                   np.clip(start + ki * e * 0.01, -clamp, clamp), rtol=1e-14)


def test_pid_gains_are_scaled_by_each_joints_inertia_and_the_file_holds_and_resets_them():
    # inertia_scaled: kp, ki and kd each times the joint's mean inertia, by hand
    st = two_link()
    w = st.joint_inertias()
    assert abs(w[0] - w[1]) > 0.1 * w[1]                   # the joints differ
    pid = PID(st, {'kp': [2.0], 'ki': [4.0], 'kd': [0.5], 'inertia_scaled': True})
    q, v = np.array([0.1, -0.2]), np.array([0.3, 0.0])
    ref = np.array([[0.5, 1.0, 0.0], [0.0, -1.0, 0.0]]).ravel()
    e, e_dot = np.array([0.4, 0.2]), np.array([0.7, -1.0])
    out = pid.step(0.0, q, v, ref, 0.01)
    np.testing.assert_allclose(pid.law.state.vector, w * 4.0 * e * 0.01, rtol=1e-15)
    v = ref.reshape(2, 3)[:, 1]
    np.testing.assert_allclose(out.u, w * (2.0 * e + 4.0 * e * 0.01 + 0.5 * e_dot), rtol=1e-15)
    # a file's start_frozen holds the integral; released, it moves; reset puts it back
    exp = load_experiment(f'{CONFIG}/two_link_1khz_pid.yaml',
                          overrides={'adaptive_controller': {'start_frozen': True}})
    controller = exp.build()[2]
    assert not controller.adapting
    start = controller.law.state.vector.copy()
    near = ref.reshape(2, 3)[:, 0] + np.array([1e-4, -2e-4])     # within the effort limits
    out = controller.step(0.0, near, v, ref, 0.001)
    assert not out.adapted and not out.saturated
    np.testing.assert_array_equal(controller.law.state.vector, start)
    controller.adapting = True
    assert controller.step(0.001, near, v, ref, 0.001).adapted
    assert np.abs(controller.law.state.vector - start).min() > 0.0
    controller.reset()
    np.testing.assert_array_equal(controller.law.state.vector, start)


def independent_slotine_li(st, q, v, ref, lam, kd, gamma, theta, dt):
    """Slotine-Li's u and its theta_hat after one step from Pinocchio's M, C and g."""
    import pinocchio as pin
    model, data = st.model, st.data
    r = ref.reshape(-1, 3)
    e, e_dot = q - r[:, 0], v - r[:, 1]
    s = e_dot + lam * e
    v_ref, a_ref = r[:, 1] - lam * e, r[:, 2] - lam * e_dot
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    C = pin.computeCoriolisMatrix(model, data, q, v)
    g = pin.computeGeneralizedGravity(model, data, q)
    friction = np.asarray(model.damping) * v_ref
    tau_model = M @ a_ref + C @ v_ref + g + friction
    K_D = kd * st.joint_inertias()
    return tau_model, s, K_D


# the UR5 (no damping in its description) and the two-link arm (0.5 N m s/rad a joint: the
# friction column, at the reference velocity, in Slotine-Li's regressor)
@pytest.mark.parametrize('description, regressor', [(UR5, 'full'), (UR5, 'base'),
                                                    (TWO_LINK, 'full')])
def test_slotine_li_regressor_and_update_follow_their_equations(description, regressor):
    st = ArmStructure({'description': description, 'regressor': regressor})
    N = len(st.joint_names)
    rng = np.random.default_rng(9)
    lam, kd, gamma, dt = 50.0, 80.0, 0.3, 1e-3
    for _ in range(10):
        q, v = rng.uniform(-2, 2, N), rng.uniform(-2, 2, N)
        ref = rng.uniform(-1, 1, 3 * N)
        sl = SlotineLi(st, {'lambda_': lam, 'kd': kd, 'gamma': gamma})
        theta = sl.law.state.vector.copy()                 # the description's parameters
        tau_model, s, K_D = independent_slotine_li(st, q, v, ref, lam, kd, gamma, theta, dt)
        out = sl.step(0.0, q, v, ref, dt)
        # u = Y theta_hat - K_D s, Y theta_hat the model's torque at the reference motion
        np.testing.assert_allclose(out.u, tau_model - K_D * s, rtol=1e-9,
                                   atol=1e-9 * np.abs(tau_model).max())
        r = ref.reshape(-1, 3)
        e, e_dot = q - r[:, 0], v - r[:, 1]
        Y = st.reference_regressor(q, v, r[:, 1] - lam * e, r[:, 2] - lam * e_dot)
        np.testing.assert_allclose(Y @ theta, tau_model, rtol=1e-9,
                                   atol=1e-9 * np.abs(tau_model).max())
        # theta_hat' = -Gamma Y^T s, forward Euler
        np.testing.assert_allclose(sl.law.state.vector, theta - dt * gamma * Y.T @ s,
                                   rtol=1e-12, atol=1e-15)


def test_a_baseline_refuses_a_structure_it_cannot_use():
    with pytest.raises(ConfigurationError, match='gravity'):
        PID(OneLinkStructure(), {'gravity_feedforward': True})
    with pytest.raises(ConfigurationError, match='reference_regressor'):
        SlotineLi(OneLinkStructure(), {})
    with pytest.raises(ConfigurationError, match='gains.kp'):
        PID(two_link(), {'kp': [1.0, 2.0, 3.0]})
    with pytest.raises(ConfigurationError) as err:
        load_experiment(f'{CONFIG}/ur5_1khz_pid.yaml',
                        overrides={'adaptive_controller': {'gains.kq': [1.0]}})
    assert 'adaptive_controller.gains.kq' in str(err.value)


@pytest.mark.parametrize('name', ['pid_gravity', 'slotine_li'])
def test_a_batch_of_baseline_trials_is_the_one_run_loop(name):
    # no batched form: each trial's own supervisor steps it, as one run does
    exp = load_experiment(f'{CONFIG}/ur5_1khz_{name}.yaml')
    masses = (0.15, 0.2)
    trials = build_trials(exp, [{'plant_simulator': {'parameters.mass.wrist_3_link': m}}
                                for m in masses])
    batch = run_batch(trials, exp.sample_period_ns, 300, record=True)
    for i, m in enumerate(masses):
        one = load_experiment(f'{CONFIG}/ur5_1khz_{name}.yaml', overrides={
            'plant_simulator': {'parameters.mass.wrist_3_link': m}})
        plant, reference, controller = one.build()
        run = run_closed_loop(plant, reference, controller, one.sample_period_ns, 300,
                              one.supervisor(controller))
        np.testing.assert_array_equal(batch.record['u'][i], run.u)
        np.testing.assert_array_equal(batch.record['adaptive'][i], run.adaptive)
    assert np.abs(batch.record['u'][0] - batch.record['u'][1]).max() > 0.0


def ur5_rows(tmp_path, names, changes, last=None):
    """Write compare_ur5_1khz's rows ``names`` with ``changes``, ``last`` on the last only."""
    rows = []
    for name in names:
        tree = yaml.safe_load(open(f'{CONFIG}/campaigns/compare_ur5_1khz/{name}.yaml',
                                   encoding='utf-8'))
        tree['experiment'] = f"{CONFIG}/{tree['experiment'].split('/')[-1]}"
        tree.update(changes)
        if name == names[-1] and last:
            tree.update(last)
        (tmp_path / f'{name}.yaml').write_text(yaml.safe_dump(tree))
        rows.append(str(tmp_path / f'{name}.yaml'))
    return rows


def test_the_comparison_command_gives_a_row_per_campaign(tmp_path, capsys):
    rows = ur5_rows(tmp_path, ('adaptive', 'pid_gravity'),
                    {'trials': 3, 'chunk': 3, 'duration': 0.6, 'worst': 0})
    out = tmp_path / 'out'
    assert compare.main(rows + ['--output', str(out), '--workers', '1']) == 0
    table = json.loads((out / 'comparison.json').read_text())
    assert [r['row'] for r in table] == ['adaptive', 'pid_gravity']
    for r in table:
        summary = json.loads((out / r['row'] / 'summary.json').read_text())
        assert r['plants'] == 3 and r['failed_share'] == 0.0
        assert r['worst_max_error'] == pytest.approx(summary['max_error']['max'], rel=1e-12)
        assert r['p95_max_error'] <= r['worst_max_error']
        assert r['p95_max_effort'] == pytest.approx(summary['max_effort']['p95'], rel=1e-12)
        assert len(r['nominal']['max_error']) == 6 and r['nominal']['us_per_period'] > 0
    # the nominal figure is the experiment's own run (3 s here, the file's duration)
    exp = load_experiment(f'{CONFIG}/ur5_1khz.yaml')
    plant, reference, controller = exp.build()
    run = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 3000,
                          exp.supervisor(controller))
    assert max(table[0]['nominal']['max_error'].values()) == np.abs(run.x[:, :6]).max()
    # the second row against the first on the same three plants, from the rows' own trials
    import pyarrow.parquet as pq
    a, b = (np.array(pq.read_table(out / name / 'trials.parquet')['max_error'])
            for name in ('adaptive', 'pid_gravity'))
    assert table[0]['against_first'] is None
    against = table[1]['against_first']
    assert against['first_lower_share'] == np.mean(a < b)
    assert against['p95_ratio'] == pytest.approx(
        table[1]['p95_max_error'] / table[0]['p95_max_error'], rel=1e-12)
    low, high = against['p95_ratio_interval']
    assert low <= against['p95_ratio'] <= high
    # again with --resume: every row's chunk is taken from the first run, the table the same
    assert compare.main(rows + ['--output', str(out), '--workers', '1', '--resume']) == 0
    for r in table:
        assert json.loads((out / r['row'] / 'summary.json').read_text())['chunks_resumed'] == 1
    again = json.loads((out / 'comparison.json').read_text())
    assert [{k: v for k, v in r.items() if k != 'nominal'} for r in again] == \
        [{k: v for k, v in r.items() if k != 'nominal'} for r in table]
    text = (out / 'comparison.md').read_text()
    assert text in capsys.readouterr().out and text.count('\n') == 4


def _trials(errors, failed=()):
    return [{'trial': i, 'max_error': e, 'failed': i in failed} for i, e in enumerate(errors)]


def test_a_rows_figures_count_its_saturated_and_lost_plants(tmp_path):
    # ten plants: five tracked, three saturated, one lost past the error bound, one diverged
    # (no error to count): the shares by outcome, the tail over all ten (the diverged one as
    # +inf), the effort's p95 over the eight not lost
    from adaptive_ros.batch.campaign import load_campaign
    from adaptive_ros.batch.outcomes import tail
    from adaptive_ros.tools.campaign import summarise
    path = tmp_path / 'c.yaml'
    path.write_text(yaml.safe_dump({
        'experiment': f'{CONFIG}/one_link_1khz.yaml', 'trials': 10, 'seed': 0,
        'draw': {'plant_simulator.parameters.m': {'scale': {'uniform': [0.9, 1.1]}}}}))
    campaign = load_campaign(str(path))
    outcome = ['tracked'] * 5 + ['saturated'] * 3 + ['lost'] * 2
    error = [1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 1e-3, 2e-3, 3e-3, 0.4, float('nan')]
    effort = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 90.0, 100.0]
    rows = [{'trial': i, 'plant_simulator.parameters.m': 1.0 + 0.01 * i, 'outcome': o,
             'max_error': e, 'max_effort': u, 'failed': i == 9,
             'diverged_at_s': 0.5 if i == 9 else float('nan'), 'fault_at_s': float('nan')}
            for i, (o, e, u) in enumerate(zip(outcome, error, effort))]
    summary = {**summarise(campaign, rows, 1.0, False), 'rows': rows}
    r = compare.row('x', campaign, summary)
    assert (r['tracked_share'], r['saturated_share'], r['lost_share']) == (0.5, 0.3, 0.2)
    assert r['failed_share'] == 0.1 and r['plants'] == 10
    every = np.array(error[:9] + [np.inf])
    assert r['worst_max_error'] == np.inf
    assert r['p95_max_error'] == tail(every)['p95'] and r['p95_max_error'] > 0.4
    assert r['cvar95_max_error'] == np.inf
    assert r['p95_max_effort'] == np.percentile(effort[:8], 95)


def test_a_row_against_the_first_is_paired_plant_by_plant():
    rng = np.random.default_rng(3)
    a = rng.uniform(1e-4, 1e-3, 500)
    # twice the first row's error on every plant: the ratio is 2 in every resample
    twice = compare.against_first(_trials(a), _trials(2.0 * a))
    assert twice == {'p95_ratio': 2.0, 'p95_ratio_interval': [2.0, 2.0],
                     'first_lower_share': 1.0}
    # the same errors shuffled between the plants: the same p95 from other plants, a
    # ratio of one whose interval is the resampling's spread, either row lower on half
    shuffled = compare.against_first(_trials(a), _trials(rng.permutation(a)))
    assert shuffled['p95_ratio'] == 1.0
    low, high = shuffled['p95_ratio_interval']
    assert 0.9 < low < 1.0 < high < 1.1
    assert 0.4 < shuffled['first_lower_share'] < 0.6
    # a failed plant is an infinite error: the first row lower there whatever it reached
    failed = compare.against_first(_trials(a), _trials(0.5 * a, failed={7}))
    assert failed['first_lower_share'] == 1 / 500
    with pytest.raises(ConfigurationError, match="the first row's trials"):
        compare.against_first(_trials(a), _trials(a)[1:] + _trials(a)[:1])


def test_the_paired_interval_and_the_lower_share_recomputed_plant_by_plant():
    # the interval from the resamples one at a time, and the share counted plant by plant:
    # a tie is lower under neither row, and so is a plant both rows lost
    rng = np.random.default_rng(11)
    a = rng.uniform(1e-4, 1e-3, 200)
    b = a * rng.uniform(0.5, 2.0, 200)
    b[:10] = a[:10]
    lost = {20, 21}
    got = compare.against_first(_trials(a, lost), _trials(b, lost), resamples=300, seed=5)
    A, B = a.copy(), b.copy()
    A[list(lost)] = B[list(lost)] = np.inf
    draws = np.random.default_rng(5).integers(0, 200, size=(300, 200))
    ratios = [np.percentile(B[d], 95) / np.percentile(A[d], 95) for d in draws]
    assert got['p95_ratio_interval'] == list(np.percentile(ratios, [2.5, 97.5]))
    assert got['p95_ratio'] == np.percentile(B, 95) / np.percentile(A, 95)
    lower = sum(1 for x, y in zip(A, B) if x < y)
    assert got['first_lower_share'] == lower / 200
    assert lower == int(np.sum(a[10:] < b[10:])) - sum(a[i] < b[i] for i in lost)


@pytest.mark.parametrize('change, received', [
    ({'seed': 8}, '3 trials from seed 8'),
    ({'trials': 4}, '4 trials from seed 7'),
    ({'draw': {'plant_simulator.parameters.mass.tool0': {'uniform': [0.8, 1.2]}}},
     '3 trials from seed 7, other draws'),
])
def test_a_comparison_refuses_rows_on_other_plants(tmp_path, capsys, change, received):
    rows = ur5_rows(tmp_path, ('adaptive', 'pid'), {'trials': 3, 'seed': 7}, last=change)
    assert compare.main(rows + ['--output', str(tmp_path / 'out')]) == 2
    err = capsys.readouterr().err
    assert "parameter 'pid': expected the plants of the first row, adaptive (its trials, " \
        'seed and draws: 3 from seed 7)' in err and received in err
    assert not (tmp_path / 'out' / 'adaptive').exists()          # refused before a trial


def test_a_baseline_refuses_the_paper_laws_live_gains_and_takes_an_effort_limit():
    from adaptive_ros.config import build_controller
    from adaptive_ros.config import check_live_gain
    exp = load_experiment(f'{CONFIG}/ur5_1khz_pid_gravity.yaml')
    controller = build_controller(exp.nodes['adaptive_controller'])
    with pytest.raises(ConfigurationError, match='a baseline'):
        check_live_gain('P1', [1.0], controller)
    limit = check_live_gain('effort_limit', [10.0] * 6, controller)
    controller.set_effort_limit(limit)
    plant, reference, _ = exp.build()
    run = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 50)
    assert np.abs(run.u).max() <= 10.0 and run.saturated.any()


COMPARISONS = sorted(d for d in os.listdir(f'{CONFIG}/campaigns') if d.startswith('compare_'))


@pytest.mark.parametrize('table', COMPARISONS)
def test_every_row_of_a_comparison_runs_on_the_same_plants(table):
    # the same draws, seed and trials; experiments that differ in the controller alone
    from adaptive_ros.batch.campaign import draw
    from adaptive_ros.batch.campaign import load_campaign
    directory = f'{CONFIG}/campaigns/{table}'
    rows = sorted(os.listdir(directory))
    assert rows == ['adaptive.yaml', 'computed_torque.yaml', 'pid.yaml', 'pid_gravity.yaml',
                    'slotine_li.yaml']
    campaigns = [load_campaign(os.path.join(directory, row)) for row in rows]
    first = draw(campaigns[0])
    for c in campaigns[1:]:
        assert (c.trials, c.seed, c.duration) == (campaigns[0].trials, campaigns[0].seed,
                                                  campaigns[0].duration)
        values = draw(c)
        assert values.keys() == first.keys()
        for name in first:
            np.testing.assert_array_equal(values[name], first[name])
    experiments = [load_experiment(c.experiment_path).nodes for c in campaigns]
    for nodes in experiments[1:]:
        for node in ('plant_simulator', 'reference_generator'):
            assert nodes[node] == experiments[0][node], node
        assert nodes['adaptive_controller'] != experiments[0]['adaptive_controller']


@pytest.mark.parametrize('table', COMPARISONS)
def test_every_row_of_a_comparison_is_tuned_with_the_laws_budget(table):
    # the same plants, delays, cost, sampler, seed and number of candidates as the law's own
    # tune file; each row searches only its own gains. A row's tune file is its
    # experiment's: config/tuning/<experiment>.yaml
    def experiment(row):
        with open(f'{CONFIG}/campaigns/{table}/{row}.yaml', encoding='utf-8') as fh:
            path = yaml.safe_load(fh)['experiment']
        assert path.startswith('../../') and path.endswith('.yaml'), path
        return path[len('../../'):-len('.yaml')]

    rate = experiment('adaptive')
    assert table in (f'compare_{rate}', f'compare_{rate}_noise')
    with open(f'{CONFIG}/tuning/{rate}.yaml', encoding='utf-8') as fh:
        law = yaml.safe_load(fh)
    for row in ('computed_torque', 'pid', 'pid_gravity', 'slotine_li'):
        assert experiment(row) == f'{rate}_{row}'
        with open(f'{CONFIG}/tuning/{rate}_{row}.yaml', encoding='utf-8') as fh:
            tune = yaml.safe_load(fh)
        assert tune['experiment'] == f'../{rate}_{row}.yaml'
        assert tune['campaign'] == law['campaign'], row
        for key in ('cost', 'sampler', 'candidates', 'seed'):
            assert tune[key] == law[key], (row, key)
