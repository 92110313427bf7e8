"""
The batched closed loop (adaptive_ros.batch) against the single-run offline runner.

Every example runs as a batch of trials with parameters of their own (a plant parameter
off by +-10 %, another gain, noise, a disturbance), and each trial's trajectory is held to
the single run of the same parameters. A trial that diverges or faults is a result for that
trial only. The structures' batched forms are held to their one-run forms.
"""

import numpy as np
import pytest

from adaptive_ros.batch import build_trials
from adaptive_ros.batch import run_batch
from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.structures import STRUCTURES
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG

FIELDS = ('positions', 'velocities', 'u', 'x', 'adaptive')
#: Largest relative difference allowed (max |batch - one run| / max |one run|, per field):
#: 1e-9, except where the example's own loop amplifies rounding past it. The tuned flexible
#: joint (Y = 1e5 I) is one: one run moves by 7.7e-6 (x) and 5.7e-6 (u) when the stiffness K
#: moves by one ulp (test_the_tuned_flexible_joint_amplifies_one_ulp), and the batch sums
#: (6)-(9) in another order. There each trial is held to ten times what one ulp of K does to
#: its own single run (measured: the batch is within 0.1-0.4 of that one-ulp change).
REL = 1e-9
ILL_CONDITIONED = {'flexible_joint'}

# (example, seconds, the parameter varied per trial, by how much): the tuned flexible joint's
# motor inertia J (K, I or mgl 1 % off make it diverge: test_the_tuned_flexible_joint_...)
CASES = [('van_der_pol', 5.0, ('plant_simulator', 'parameters.mu'), 0.1),
         ('one_link', 1.0, ('plant_simulator', 'parameters.m'), 0.1),
         ('flexible_joint', 1.5, ('plant_simulator', 'parameters.J'), 0.1),
         ('flexible_joint_paper', 0.5, ('plant_simulator', 'parameters.K'), 0.1),
         ('two_link', 2.0, ('plant_simulator', 'parameters.m2'), 0.1),
         ('two_link_mujoco', 1.5, ('adaptive_controller', 'Y'), 0.1)]


def one_run(exp, over, steps):
    plant, reference, controller, supervisor = build_trials(exp, [over])[0]
    return run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps,
                           supervisor)


def differences(batch, i, single):
    n = len(single.t_ns)
    record = batch['record'] if isinstance(batch, dict) else batch.record
    out = {}
    for field in FIELDS:
        a, b = record[field][i, :n], getattr(single, field)
        out[field] = float(np.nanmax(np.abs(a - b)) / max(np.nanmax(np.abs(b)), 1e-300))
    return out


def scaled(value, factor):
    return [v * factor for v in value] if isinstance(value, list) else value * factor


@pytest.mark.parametrize('name, seconds, key, by', CASES, ids=[c[0] for c in CASES])
def test_each_trial_is_the_single_run(name, seconds, key, by):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    node, param = key
    base = exp.nodes[node][param]
    overrides = [{}, {node: {param: scaled(base, 1.0 - by)}},
                 {node: {param: scaled(base, 1.0 + by)}},
                 {'plant_simulator': {'noise.position_std': 1e-5, 'noise.velocity_std': 1e-4,
                                      'noise.seed': 7},
                  'adaptive_controller': {'anti_windup': True}},
                 {'plant_simulator': {'disturbance.constant': 0.01,
                                      'disturbance.amplitude': 0.02,
                                      'disturbance.frequency': 3.0}}]
    steps = steps_of(seconds, exp.sample_period_ns)
    batch = run_batch(build_trials(exp, overrides), exp.sample_period_ns, steps, record=True)
    for i, over in enumerate(overrides):
        single = one_run(exp, over, steps)
        bound = dict.fromkeys(FIELDS, REL)
        if name in ILL_CONDITIONED:
            K = exp.nodes['plant_simulator']['parameters.K']
            nudged = {**over, 'plant_simulator': {**over.get('plant_simulator', {}),
                                                  'parameters.K': float(np.nextafter(K, 10.0))}}
            off = one_run(exp, nudged, steps)
            ulp = differences({'record': {f: getattr(off, f)[None] for f in FIELDS}}, 0, single)
            bound = {f: max(REL, 10 * ulp[f]) for f in FIELDS}
        assert batch.samples[i] == len(single.t_ns)
        np.testing.assert_array_equal(batch.record['fault'][i], single.fault)
        got = differences(batch, i, single)
        assert all(got[f] <= bound[f] for f in FIELDS), (i, got)
        x = np.abs(single.x[~single.fault])
        np.testing.assert_allclose(batch.max_abs_x[i], x.max(axis=0), rtol=bound['x'])
        np.testing.assert_allclose(batch.max_abs_u[i], np.abs(single.u).max(axis=0),
                                   rtol=bound['u'])
        assert batch.saturated_samples[i] == int(single.saturated.sum())


def test_the_tuned_flexible_joint_amplifies_one_ulp():
    exp = load_experiment(f'{CONFIG}/flexible_joint.yaml')
    K = exp.nodes['plant_simulator']['parameters.K']
    a = one_run(exp, {}, 15000)
    b = one_run(exp, {'plant_simulator': {'parameters.K': float(np.nextafter(K, 10.0))}},
                15000)
    # measured 7.7e-6 and 5.7e-6 on one machine, 3.85e-6 and 2.86e-6 on another (the
    # rounding a BLAS kernel does is the machine's): the bounds sit below both
    for field, at_least in (('x', 3e-6), ('u', 2e-6)):
        moved = np.abs(getattr(a, field) - getattr(b, field)).max()
        assert moved / np.abs(getattr(a, field)).max() > at_least


def test_a_trial_that_diverges_or_faults_is_its_own_result():
    # van der Pol with mu = 3e4 is too stiff for RK4 at 1 kHz: it diverges; a fault bound
    # below |x(0)| latches another trial at once; the trial between them runs as if alone.
    exp = load_experiment(f'{CONFIG}/van_der_pol.yaml')
    overrides = [{'plant_simulator': {'parameters.mu': 3e4, 'initial_state': [2.0, 0.0]}},
                 {},
                 {'adaptive_controller': {'fault_error_bound': 0.5}}]
    steps = 3000
    batch = run_batch(build_trials(exp, overrides), exp.sample_period_ns, steps, record=True)
    singles = [one_run(exp, over, steps) for over in overrides]
    assert singles[0].diverged_at_ns is not None
    assert batch.diverged_at_s[0] == singles[0].diverged_at_ns * 1e-9
    assert batch.samples[0] == len(singles[0].t_ns) < steps + 1
    assert np.isnan(batch.diverged_at_s[1:]).all()
    assert np.isfinite(batch.max_abs_x[1:]).all() and np.isfinite(batch.max_abs_u).all()
    assert differences(batch, 1, singles[1]) == dict.fromkeys(FIELDS, pytest.approx(0, abs=1e-9))
    fault_at = singles[2].t[np.argmax(singles[2].fault)]
    assert singles[2].fault.any() and batch.fault_at_s[2] == fault_at == 0.0
    for i in (0, 2):          # the stiff one latched a fault (a non-finite effort) first
        np.testing.assert_array_equal(batch.record['fault'][i, :batch.samples[i]],
                                      singles[i].fault)
    assert np.isnan(batch.fault_at_s[1])


@pytest.mark.parametrize('name', sorted(STRUCTURES))
def test_batched_structures_are_the_one_run_forms(name):
    files = {'van_der_pol': 'van_der_pol', 'one_link': 'one_link',
             'flexible_joint': 'flexible_joint', 'two_link': 'two_link', 'arm': 'ur5_1khz',
             'one_link_arm': 'one_link_1khz_slotine_li'}
    exp = load_experiment(f'{CONFIG}/{files[name]}.yaml')
    structure = exp.build()[2].structure
    rng = np.random.default_rng(4)
    nj = len(structure.joint_names)
    q, w = rng.uniform(-2, 2, (50, nj)), rng.uniform(-3, 3, (50, nj))
    ref = rng.uniform(-1, 1, len(structure.reference_signals))
    batched = structure.evaluate_batch(0.37, q, w, ref)
    for i in range(50):
        for got, want in zip(batched, structure.evaluate(0.37, q[i], w[i], ref)):
            np.testing.assert_allclose(got[i], want, rtol=1e-15, atol=1e-15)
    # the gain of the positions just evaluated (the two-link arm keeps M_hat from there),
    # then of others: formed from those
    other = rng.uniform(-2, 2, (50, nj))
    for positions in (q, other):
        gain = structure.input_gain_batch(positions)
        if gain is None:
            assert structure.input_gain(positions[0]) is None
        else:
            for i in range(50):
                np.testing.assert_array_equal(gain[i], structure.input_gain(positions[i]))


def test_an_arms_trials_with_their_own_models_and_theta2_are_their_single_runs():
    # the several-input law with theta2_hat on, (9), and trials whose structures differ (each
    # its own nominal m2: evaluated and its input gain M_hat(q) formed trial by trial)
    exp = load_experiment(f'{CONFIG}/two_link.yaml', overrides={'adaptive_controller': {
        'P2': [1.0]}})
    overrides = [{}, {'adaptive_controller': {'parameters.m2': 1.1}},
                 {'adaptive_controller': {'parameters.m2': 0.9},
                  'plant_simulator': {'parameters.m2': 0.9}}]
    steps = steps_of(2.0, exp.sample_period_ns)
    trials = build_trials(exp, overrides)
    assert trials[0][2].law.use_theta2
    batch = run_batch(trials, exp.sample_period_ns, steps, record=True)
    for i, over in enumerate(overrides):
        single = one_run(exp, over, steps)
        assert max(differences(batch, i, single).values()) <= REL
        # theta2_hat (the last d = 2 parameters) moves, and alike: against its own scale,
        # which the K entries' (~1e4) would hide in the whole vector's
        theta2 = single.adaptive[:, -2:]
        assert np.abs(theta2).max() > 1e-5
        np.testing.assert_allclose(batch.record['adaptive'][i, :, -2:], theta2, rtol=0,
                                   atol=REL * np.abs(theta2).max())
    assert np.abs(batch.record['u'][1] - batch.record['u'][0]).max() > 1e-3   # m2 reached it


def test_trials_done_leave_the_arrays_without_changing_any_figure():
    # Without a record, trials that diverged or faulted are dropped once a quarter of them
    # are: the figures of every trial are those of the run that keeps them all (a faulted
    # trial is not followed further, so whether its plant overflows later is not reported).
    exp = load_experiment(f'{CONFIG}/flexible_joint.yaml')
    K = exp.nodes['plant_simulator']['parameters.K']
    overrides = [{'plant_simulator': {'parameters.K': K * f}}
                 for f in (1.0, 0.8, 1.2, 0.9, 1.1, 1.0, 0.95, 1.05)]
    overrides[5] = {'plant_simulator': {'parameters.J': 0.007}}
    # each trial its own adaptation gain and R (so P): the law's per-trial matrices are
    # dropped too
    Y, R = (exp.nodes['adaptive_controller'][k] for k in ('Y', 'R'))
    for i, over in enumerate(overrides):
        over['adaptive_controller'] = {'Y': [v * (1.0 + 0.01 * i) for v in Y],
                                       'R': [v * (1.0 + 0.001 * i) for v in R]}
    trials = build_trials(exp, overrides)
    assert trials[0][2].law.Y.tolist() != trials[1][2].law.Y.tolist()
    assert trials[0][2].law.P.tolist() != trials[1][2].law.P.tolist()
    # 0.6 s: the six fault by 0.34 s, the two others run on after the arrays shrink
    kept = run_batch(trials, exp.sample_period_ns, 6000, record=True)
    dropped = run_batch(build_trials(exp, overrides), exp.sample_period_ns, 6000)
    running = np.isnan(kept.fault_at_s)
    assert (~running).sum() == 6                                     # six of eight fault
    np.testing.assert_array_equal(np.isnan(dropped.fault_at_s), running)
    # the running trials' figures to the batch's own rounding (BLAS may round a row by
    # where it sits in the arrays, which dropping trials changes; measured equal here), the
    # faulted ones' fault within a sample (their error had grown without bound by then)
    for name in ('max_abs_x', 'final_abs_x', 'max_abs_u'):
        np.testing.assert_allclose(getattr(dropped, name)[running],
                                   getattr(kept, name)[running], rtol=1e-9, err_msg=name)
    np.testing.assert_allclose(dropped.fault_at_s[~running], kept.fault_at_s[~running],
                               atol=1.01e-4)
    np.testing.assert_array_equal(dropped.saturated_samples, kept.saturated_samples)
    np.testing.assert_array_equal(dropped.samples[running], kept.samples[running])


def test_trials_of_other_delays_or_their_own_R_or_a_full_Y_are_their_single_runs():
    # a batch of trials whose commands land after other delays (each plant stepped on its
    # own) or with an R of their own (so a P each); then trials sharing a full matrix Y
    # (one product with the fused gain, no diagonal shortcut)
    exp = load_experiment(f'{CONFIG}/one_link_1khz.yaml')
    R, Y = (exp.nodes['adaptive_controller'][k] for k in ('R', 'Y'))
    full = {'Y': [Y[0], 0.3 * Y[0], 0.3 * Y[0], 0.5 * Y[0]]}
    for overrides in ([{'plant_simulator': {'input_delay': 0}},
                       {'plant_simulator': {'input_delay': 2}},
                       {'adaptive_controller': {'R': [2.0 * v for v in R]}}],
                      [{'adaptive_controller': full},
                       {'adaptive_controller': full, 'plant_simulator': {'parameters.m': 0.9}}]):
        batch = run_batch(build_trials(exp, overrides), exp.sample_period_ns, 300, record=True)
        for i, over in enumerate(overrides):
            assert max(differences(batch, i, one_run(exp, over, 300)).values()) <= REL
        assert np.abs(batch.record['u'][1] - batch.record['u'][0]).max() > 1e-3


@pytest.mark.parametrize('delay', [0, 1, 3])
def test_an_input_delay_applies_each_command_that_many_periods_late(delay):
    # applied_effort[k] acted over [t_k-1, t_k): the command of t_k-1-delay, zero before it;
    # the batch holds the same trajectory
    exp = load_experiment(f'{CONFIG}/one_link_1khz.yaml')
    over = {'plant_simulator': {'input_delay': delay}}
    rec = one_run(exp, over, 300)
    np.testing.assert_array_equal(rec.applied_effort[1 + delay:, 0], rec.u[:-1 - delay, 0])
    assert not rec.applied_effort[:1 + delay].any()
    batch = run_batch(build_trials(exp, [over, over]), exp.sample_period_ns, 300, record=True)
    assert max(differences(batch, 1, rec).values()) <= REL


@pytest.mark.parametrize('name, period_ns, mu',
                         [('one_link', 1_000_000, 10.0), ('two_link', 2_000_000, 0.01)])
def test_normalised_trials_are_their_single_runs(name, period_ns, mu):
    # the slow rates where forward Euler breaks and the normalised laws hold (doc/robot_rates.md)
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    overs = [{node: {'sample_period_ns': period_ns} for node in
              ('plant_simulator', 'reference_generator', 'adaptive_controller')}
             for _ in range(3)]
    for i, over in enumerate(overs):
        over['adaptive_controller']['normalisation'] = mu
        over['plant_simulator']['parameters.m' if name == 'one_link' else 'parameters.m2'] = \
            1.0 + 0.1 * (i - 1)
    steps = 1000
    batch = run_batch(build_trials(exp, overs), period_ns, steps, record=True)
    for i, over in enumerate(overs):
        plant, reference, controller, supervisor = build_trials(exp, [over])[0]
        single = run_closed_loop(plant, reference, controller, period_ns, steps, supervisor)
        assert not single.fault.any()
        assert max(differences(batch, i, single).values()) <= REL


@pytest.mark.parametrize('name', ['van_der_pol', 'one_link', 'flexible_joint', 'two_link'])
def test_the_batched_rk4_is_one_runs_column_by_column(name):
    # rk4_zoh_rows on (n, N) arrays against rk4_zoh_floats on each column: bit for bit
    import math
    from adaptive_ros.core.integrate import rk4_zoh_floats
    from adaptive_ros.core.integrate import rk4_zoh_rows
    plant = load_experiment(f'{CONFIG}/{name}.yaml').build()[0]
    cls, N = type(plant), 40
    rng = np.random.default_rng(5)
    X = rng.uniform(-1.0, 1.0, (plant.state_size, N))
    U = rng.uniform(-2.0, 2.0, (plant.input_size, N))
    params = {k: np.full(N, v) for k, v in plant.params.items()}
    derived = cls.derived(params)
    rows = rk4_zoh_rows(lambda t, x, u: cls.equations(t, x, u, derived, np), 0.3, X, U,
                        1e-3, 3)
    for j in range(N):
        one = rk4_zoh_floats(lambda t, x, u: cls.equations(t, x, u, plant._p, math), 0.3,
                             X[:, j].tolist(), U[:, j].tolist(), 1e-3, 3)
        assert np.array(one).tolist() == rows[:, j].tolist()


def test_a_trial_is_saturated_where_any_of_its_efforts_is_clipped():
    # the two-link arm with one joint's limit low: the samples where that joint clips are
    # the trial's saturated samples (and held laws, with anti-windup), as in its single run
    exp = load_experiment(f'{CONFIG}/two_link.yaml')
    overrides = [{'adaptive_controller': {'effort_limit': limit, 'anti_windup': True}}
                 for limit in ([18.0, 1000.0], [1000.0, 6.0], [1000.0, 1000.0])]
    steps = steps_of(0.3, exp.sample_period_ns)
    batch = run_batch(build_trials(exp, overrides), exp.sample_period_ns, steps, record=True)
    for i, over in enumerate(overrides):
        single = one_run(exp, over, steps)
        np.testing.assert_array_equal(batch.record['saturated'][i], single.saturated)
        assert batch.saturated_samples[i] == int(single.saturated.sum())
        assert max(differences(batch, i, single).values()) <= REL
    # measured: 191 and 114 of the 301 samples (the shoulder, the elbow), none unclipped
    assert 0 < batch.saturated_samples[0] < steps and 0 < batch.saturated_samples[1] < steps
    assert batch.saturated_samples[2] == 0


def test_the_batched_rk4_takes_numbers_among_the_rows():
    # a right-hand side may give a number, or an integer array, for a row (a constant rate):
    # rk4_zoh_rows broadcasts it, each column what rk4_zoh_floats gives for that system
    from adaptive_ros.core.integrate import rk4_zoh_floats
    from adaptive_ros.core.integrate import rk4_zoh_rows
    N = 3
    X = np.array([[0.1, 0.2, 0.3], [1.0, -1.0, 0.5], [0.0, 0.0, 0.0]])
    U = np.array([[0.5, 1.5, -2.0]])
    offsets = np.arange(N)

    rows = rk4_zoh_rows(lambda t, x, u: (x[1], u[0] - 0.3 * x[1] - x[0], 2), 0.0, X, U,
                        1e-2, 2)
    ints = rk4_zoh_rows(lambda t, x, u: (x[1], u[0] - 0.3 * x[1] - x[0], offsets), 0.0, X, U,
                        1e-2, 2)
    for j in range(N):
        for got, constant in ((rows, 2), (ints, int(offsets[j]))):
            one = rk4_zoh_floats(lambda t, x, u, c=constant: (x[1], u[0] - 0.3 * x[1] - x[0], c),
                                 0.0, X[:, j].tolist(), U[:, j].tolist(), 1e-2, 2)
            assert got[:, j].tolist() == list(one)
    assert ints[2].tolist() != rows[2].tolist()
    # every row a number, or every row an integer array: no (n, N) float array to take as is
    X2 = X[:2]
    for rates, per_column in (((1, -2.5), lambda j: (1, -2.5)),
                              ((offsets, 2 * offsets), lambda j: (j, 2 * j))):
        got = rk4_zoh_rows(lambda t, x, u, r=rates: r, 0.0, X2, U, 1e-2, 2)
        for j in range(N):
            one = rk4_zoh_floats(lambda t, x, u, r=per_column(j): r, 0.0, X2[:, j].tolist(),
                                 U[:, j].tolist(), 1e-2, 2)
            assert got[:, j].tolist() == list(one)


def test_integral_trials_are_their_single_runs():
    # integral action (flexible_joint_1khz: sigma = the integral of the link's error) in the
    # batch as in one run: on a plant off, and with the effort clipped, sigma held while
    # clipped (anti-windup) or not
    exp = load_experiment(f'{CONFIG}/flexible_joint_1khz.yaml')
    limited = {'effort_limit': [0.45]}                    # the nominal move needs 0.51 N m
    overs = [{}, {'plant_simulator': {'parameters.mgl': 0.6, 'parameters.K': 2.4}},
             {'adaptive_controller': {**limited, 'anti_windup': True}},
             {'adaptive_controller': {**limited, 'anti_windup': False}}]
    steps = steps_of(exp.duration, exp.sample_period_ns)
    batch = run_batch(build_trials(exp, overs), exp.sample_period_ns, steps, record=True)
    sigma = []
    for i, over in enumerate(overs):
        single = one_run(exp, over, steps)
        assert not single.fault.any()
        assert max(differences(batch, i, single).values()) <= REL
        assert batch.saturated_samples[i] == int(single.saturated.sum())
        sigma.append(single.x[:, 0])
    assert batch.saturated_samples[2] > 0 and batch.saturated_samples[3] > 0
    assert not np.array_equal(sigma[2], sigma[3])         # anti-windup held sigma


#: each drift protection at a level that acts within the run: the noisy van der Pol of
#: test_drift (its first 5 s) and the two-link arm (the general, several-input path: 1.5 s,
#: its K starting at a Frobenius norm of 14 145, which the projection's bound sits below)
PROTECTIONS = {'van_der_pol': [('sigma', 0.05), ('e_modification', 0.01),
                               ('projection_bound', 3.0), ('dead_zone', 0.5)],
               'two_link': [('sigma', 0.05), ('e_modification', 0.01),
                            ('projection_bound', 14100.0), ('dead_zone', 1e-3)]}


@pytest.mark.parametrize('name', list(PROTECTIONS))
def test_trials_with_drift_protections_are_their_single_runs(name):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    noise = {'noise.position_std': 0.2, 'noise.velocity_std': 0.2} if name == 'van_der_pol' \
        else {'noise.position_std': 1e-4, 'noise.velocity_std': 1e-3}
    overs = [{'plant_simulator': {**noise, 'noise.seed': 1 + i},
              'adaptive_controller': {key: value}}
             for i, (key, value) in enumerate(PROTECTIONS[name])]
    steps = 5000 if name == 'van_der_pol' else 1500
    batch = run_batch(build_trials(exp, overs), exp.sample_period_ns, steps, record=True)
    for i, over in enumerate(overs):
        single = one_run(exp, over, steps)
        assert not single.fault.any()
        assert max(differences(batch, i, single).values()) <= REL, PROTECTIONS[name][i]
        plain = one_run(exp, {'plant_simulator': over['plant_simulator']}, steps)
        moved = np.abs(single.adaptive - plain.adaptive).max() / np.abs(plain.adaptive).max()
        assert moved > 1e-6, PROTECTIONS[name][i]          # it acted in this run


def test_trials_done_leave_the_arrays_with_an_input_delay_too():
    # dropping finished trials keeps each remaining trial's queue of late commands
    exp = load_experiment(f'{CONFIG}/one_link_1khz.yaml')
    overs = [{'plant_simulator': {'input_delay': 2, 'parameters.m': m}} for m in
             (1.0, 0.9, 1.1, 0.95)]
    overs[1]['adaptive_controller'] = {'fault_error_bound': 1e-6}     # latches at once
    overs[2]['adaptive_controller'] = {'fault_error_bound': 5e-5}     # latches later
    kept = run_batch(build_trials(exp, overs), exp.sample_period_ns, 1500, record=True)
    dropped = run_batch(build_trials(exp, overs), exp.sample_period_ns, 1500)
    running = np.isnan(kept.fault_at_s)
    assert list(running) == [True, False, False, True]
    for name in ('max_abs_x', 'final_abs_x', 'max_abs_u'):
        np.testing.assert_allclose(getattr(dropped, name)[running],
                                   getattr(kept, name)[running], rtol=1e-12, err_msg=name)
    for i in np.flatnonzero(running):
        single = one_run(exp, overs[i], 1500)
        np.testing.assert_allclose(dropped.max_abs_x[i], np.abs(single.x).max(axis=0),
                                   rtol=1e-12)
