"""
adaptive-ros-bench: every performance figure, each beside its baseline in the same run.

1. controller step (effort + update of K, Phi, theta1_hat, theta2_hat) per example,
   median and p99, beside a plain NumPy implementation written as the paper reads;
1b. one control period's whole work (the structure's evaluation, the laws, the checks) for
   the two-link arm and the UR5 and Panda from their descriptions (full and base
   parameters), median and p99, and its share of the 1 ms period;
2. offline closed loop, steps/s, beside the same loop on that baseline; the batched loop
   (1000 trials) beside it, and the flexible joint's beside a plain NumPy batch;
2c. arm campaigns (``--arms``: this part alone): the UR5 and the Panda on plants of their
   envelopes (config/envelopes), the law and every baseline, trial-steps/s of the batched
   loop beside one offline run per trial, the plant's share, and the time 1 000 plants of
   the shipped 3 s run take on this machine's cores at that rate;
3. lock-step across processes (with and without the recorder), steps/s, beside a bare
   rclpy ring of three processes passing the same messages with no control math, once
   with rclpy's messages and once serialised as the nodes do it (nodes.cdr);
4. real time at 1 kHz: stamp-to-command delay at the simulator and missed periods;
5. start-up: from starting the experiment runner to the first command.

Prints a table and writes JSON (``--output``).
"""

from __future__ import annotations

import json
import logging
import os
import platform
import re
import sys
import tempfile
import time

import numpy as np

from adaptive_ros.config import load_experiment
from adaptive_ros.dds import discovery_env
from adaptive_ros.inputs import output_file
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import integer_in
from adaptive_ros.tools.cli import Parser
from adaptive_ros.tools.experiment import node_command
from adaptive_ros.tools.experiment import ProcessGroup
from adaptive_ros.tools.experiment import ros_env
from adaptive_ros.tools.experiment import run_experiment

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIG = os.path.join(ROOT, 'config')
EXAMPLES = ('van_der_pol', 'one_link', 'flexible_joint', 'two_link')
#: The offline loop's rows: the examples, and the two-link arm on MuJoCo.
OFFLINE = EXAMPLES + ('two_link_mujoco',)
#: The control period's rows: (config, structure overrides), the arms from their descriptions.
PERIOD = (('two_link_1khz', {}), ('ur5_1khz', {}), ('ur5_1khz', {'regressor': 'base'}),
          ('panda_1khz', {}), ('panda_1khz', {'regressor': 'base'}))
#: (label, thread_priority): the schedulings items 3 and 4 are each measured under.
SCHEDULING = (('normal scheduling', 0), ('thread_priority 50', 50))


class PaperLaw:
    """(5)-(9) as directly as the paper reads: column vectors, P1^-1 and P2^-1 each step."""

    def __init__(self, law):
        self.law = law
        st = law.initial_state            # zeros in the paper's examples, K_g etc. in D's
        self.K, self.Phi = st.K.copy(), st.Phi.copy()
        self.theta1 = st.theta1_hat.reshape(-1, 1).copy()
        self.theta2 = st.theta2_hat.reshape(-1, 1).copy()

    def step(self, x, F, w_bar, dt):
        L = self.law
        x, F = x.reshape(-1, 1), F.reshape(-1, 1)
        Vs_T = 2.0 * L.P @ x                                          # V_s'^T
        w = w_bar @ self.theta1 + self.theta2
        u = L.G_hat @ (self.K @ F + self.Phi @ w)                     # (5)
        K_dot = -0.5 * L.B0.T @ Vs_T @ F.T @ L.Y                      # (6)
        Phi_dot = -0.5 * L.B0.T @ Vs_T @ w.T @ L.Z                    # (7)
        th1_dot = 0.5 * np.linalg.inv(L.P1) @ w_bar.T @ L.D0.T @ Vs_T  # (8)
        th2_dot = 0.5 * np.linalg.inv(L.P2) @ L.D0.T @ Vs_T if L.use_theta2 \
            else np.zeros_like(self.theta2)                           # (9)
        self.K = self.K + dt * K_dot
        self.Phi = self.Phi + dt * Phi_dot
        self.theta1 = self.theta1 + dt * th1_dot
        self.theta2 = self.theta2 + dt * th2_dot
        return u.ravel()


class PaperController:
    """The offline loop's controller interface on PaperLaw."""

    def __init__(self, controller):
        self.structure, self.law = controller.structure, controller.law
        self.paper = PaperLaw(controller.law)

    def step(self, t, positions, velocities, reference, dt):
        from adaptive_ros.core.controller import ControlSample
        x, F, w_bar = self.structure.evaluate(t, positions, velocities, reference)
        p = self.paper
        params = np.concatenate([p.K.ravel(), p.Phi.ravel(), p.theta1.ravel(),
                                 p.theta2.ravel()])
        u = p.step(x, F, w_bar, dt)
        gain = self.structure.input_gain(positions)          # M_hat(q) of the two-link arm
        if gain is not None:
            u = gain @ u
        return ControlSample(u, x, float(x @ self.law.P @ x), params)


def _inputs(law, n, seed=0):
    rng = np.random.default_rng(seed)
    return [(0.01 * rng.standard_normal(law.n), rng.standard_normal(law.s),
             rng.standard_normal((law.d, law.p))) for _ in range(n)]


def bench_step(name, n=5000, random_start=False):
    """
    Time one controller step beside the paper-direct law (median and p99).

    Also how far apart their efforts and parameters end. ``random_start``: both start from
    the same random K, Phi, theta1_hat (and theta2_hat if estimated) instead of zero, so
    that every path of the laws moves the effort from the first step (what the tests hold
    equal).
    """
    exp = load_experiment(os.path.join(CONFIG, f'{name}.yaml'))
    _, _, controller = exp.build()
    law = controller.law
    dt = exp.sample_period_ns * 1e-9
    data = _inputs(law, n)
    paper = PaperLaw(law)
    if random_start:
        st = law.state
        rng = np.random.default_rng(1)
        for group in (st.K, st.Phi, st.theta1_hat) + ((st.theta2_hat,) if law.use_theta2 else ()):
            group[...] = rng.standard_normal(group.shape)
        paper.K, paper.Phi = st.K.copy(), st.Phi.copy()
        paper.theta1 = st.theta1_hat.reshape(-1, 1).copy()
        paper.theta2 = st.theta2_hat.reshape(-1, 1).copy()
    ours, base = np.empty(n), np.empty(n)
    u_ours, u_base = [], []
    for k, (x, F, w) in enumerate(data):
        t0 = time.perf_counter_ns()
        u_ours.append(law.step(x, F, w, dt))
        t1 = time.perf_counter_ns()
        u_base.append(paper.step(x, F, w, dt))
        t2 = time.perf_counter_ns()
        ours[k], base[k] = t1 - t0, t2 - t1
    diff = np.abs(np.array(u_ours) - np.array(u_base)).max()
    scale = max(np.abs(np.array(u_base)).max(), 1e-300)
    ours_p = law.state.as_vector()
    base_p = np.concatenate([paper.K.ravel(), paper.Phi.ravel(), paper.theta1.ravel(),
                             paper.theta2.ravel()])
    params = np.abs(ours_p - base_p).max() / max(np.abs(base_p).max(), 1e-300)
    return {'example': name, 'dims': f'n={law.n} s={law.s} d={law.d} p={law.p}',
            'median_us': float(np.median(ours)) / 1e3,
            'p99_us': float(np.percentile(ours, 99)) / 1e3,
            'baseline_median_us': float(np.median(base)) / 1e3,
            'baseline_p99_us': float(np.percentile(base, 99)) / 1e3,
            'speedup': float(np.median(base) / np.median(ours)),
            'max_rel_effort_difference': float(diff / scale),
            'max_rel_parameter_difference': float(params)}


def timed_run(exp, steps: int):
    """
    Run ``exp`` offline for ``steps`` periods, timing each period's work.

    The supervisor's ``sample`` (the structure's evaluation, the law's step, the input gain,
    the checks): what the node does with each paired sample, on the experiment's own states.
    Return the record and the microseconds of each period (steps + 1,).
    """
    plant, reference, controller = exp.build()
    supervisor = exp.supervisor(controller)          # the file's own settings, lock-step
    inner, spent = supervisor.sample, []

    def timed(*args):
        t0 = time.perf_counter_ns()
        out = inner(*args)
        spent.append(time.perf_counter_ns() - t0)
        return out

    supervisor.sample = timed
    run = run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps, supervisor)
    return run, controller, np.array(spent) / 1e3


def bench_period(name, structure=None, steps=3000):
    """
    Time one control period's work (:func:`timed_run`): median and p99 in microseconds.

    ``structure``: overrides of the structure's parameters (``regressor: base``).
    """
    exp = load_experiment(os.path.join(CONFIG, f'{name}.yaml'))
    for key, value in (structure or {}).items():
        exp.nodes['adaptive_controller'][f'parameters.{key}'] = value
    _, controller, us = timed_run(exp, steps)
    us = us[100:]                                    # past the first calls' warm-up
    law = controller.law
    return {'example': name + ''.join(f' {k}={v}' for k, v in (structure or {}).items()),
            'dims': f'N={law.m} p={law.p}', 'median_us': float(np.median(us)),
            'p99_us': float(np.percentile(us, 99)),
            'share_of_period': float(np.median(us) * 1e3 / exp.sample_period_ns)}


def bench_offline(name, steps=2000, rounds=5):
    """
    Steps/s of the offline runner, beside the same runner on the baselines.

    ``baseline``: the paper-direct controller (:class:`PaperController`) and the plant
    on its NumPy path (the generic RK4 over ``f``), both as plainly as they read;
    ``baseline_controller_only``: only the controller swapped.
    """
    exp = load_experiment(os.path.join(CONFIG, f'{name}.yaml'))
    rates, efforts = {}, {}
    for _ in range(rounds):          # interleaved rounds, best of each: load here comes and goes
        for label in ('ours', 'baseline', 'baseline_controller_only'):
            plant, reference, controller = exp.build()
            if label != 'ours':
                controller = PaperController(controller)
            if label == 'baseline':
                plant.float_path = False
            tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps)
            rates[label] = max(rates.get(label, 0.0), steps / tr.wall_time)
            efforts[label] = tr.u
    u_diff = max(float(np.abs(efforts[k] - efforts['ours']).max()) for k in efforts)
    return {'example': name, 'steps_per_s': rates['ours'],
            'baseline_steps_per_s': rates['baseline'],
            'speedup': rates['ours'] / rates['baseline'],
            'baseline_controller_only_steps_per_s': rates['baseline_controller_only'],
            'speedup_controller_only': rates['ours'] / rates['baseline_controller_only'],
            'max_effort_difference': u_diff}


def bench_batch(name, trials=1000, steps=300, rounds=3):
    """
    Trial-steps/s of the batched loop (adaptive_ros.batch) on ``trials`` copies of ``name``.

    The best of ``rounds`` runs, as :func:`bench_offline` keeps the best of its rounds: one
    run beside a best of five is biased against the batch where load comes and goes.
    """
    from adaptive_ros.batch import build_trials
    from adaptive_ros.batch import run_batch
    exp = load_experiment(os.path.join(CONFIG, f'{name}.yaml'))
    best = min(run_batch(build_trials(exp, [{}] * trials), exp.sample_period_ns,
                         steps).wall_time for _ in range(rounds))
    return {'example': name, 'trials': trials, 'trial_steps_per_s': trials * steps / best}


#: The arm campaigns' rows: the arms, and the controllers each is run with (file suffixes).
ARMS = ('ur5', 'panda')
CONTROLLERS = (('law', ''), ('PID', '_pid'), ('PID + gravity', '_pid_gravity'),
               ('computed torque', '_computed_torque'), ('Slotine-Li', '_slotine_li'))


def bench_arm_campaign(arm, suffix='', trials=40, seconds=0.5):
    """
    Trial-steps/s of ``trials`` plants of the arm's envelope: batched, and one run per trial.

    The same drawn plants (config/envelopes/<arm>_1khz.yaml, its first ``trials``) under the
    controller of config/<arm>_1khz<suffix>.yaml, ``seconds`` of its run. ``plant_share``:
    the batch's plant steps alone (MuJoCo), as a share of the batched run.
    """
    from adaptive_ros.batch import build_trials
    from adaptive_ros.batch import run_batch
    from adaptive_ros.batch.campaign import draw
    from adaptive_ros.batch.campaign import load_campaign
    from adaptive_ros.batch.campaign import overrides
    from adaptive_ros.batch.loop import BatchPlant
    campaign = load_campaign(os.path.join(CONFIG, 'envelopes', f'{arm}_1khz.yaml'))
    exp = load_experiment(os.path.join(CONFIG, f'{arm}_1khz{suffix}.yaml'))
    values = draw(campaign)
    over = [overrides(campaign, exp, values, i) for i in range(trials)]
    dt = exp.sample_period_ns
    steps = int(round(seconds * 1e9 / dt))
    start = time.perf_counter()
    built = build_trials(exp, over)
    build = time.perf_counter() - start
    batched = run_batch(built, dt, steps)
    single = 0.0
    for o in over:
        plant, reference, controller, supervisor = build_trials(exp, [o])[0]
        single += run_closed_loop(plant, reference, controller, dt, steps,
                                  supervisor).wall_time
    plants = BatchPlant([t[0] for t in build_trials(exp, over)])
    efforts = np.zeros((trials, len(plants.input_joints)))
    live = np.ones(trials, dtype=bool)
    start = time.perf_counter()
    for _ in range(steps):
        plants.step(efforts, dt, live)
    plant = time.perf_counter() - start
    rate = trials * steps / batched.wall_time
    full = 1000 * (int(round(3.0 * 1e9 / dt)) / rate + build / trials) / (os.cpu_count() or 1)
    return {'arm': arm, 'controller': suffix or 'law', 'trials': trials, 'steps': steps,
            'trial_steps_per_s': rate, 'one_run_trial_steps_per_s': trials * steps / single,
            'speedup': single / batched.wall_time, 'plant_share': plant / batched.wall_time,
            'build_s_per_trial': build / trials, 'thousand_plants_3s_s': full}


def plain_flexible_joint_batch(trials=1000, steps=300, name='flexible_joint'):
    """
    Run a straightforward NumPy batch of the flexible joint's closed loop.

    The baseline the package's batch was made to beat.

    As one would write it outside the package, from the paper: the trials' states as
    (N, 4) arrays and their plant parameters as (N,) arrays (a Monte-Carlo set), the
    structure's map, (5)-(9) with einsum, RK4 substeps with the effort held; no supervisor
    (fault latch, V_s), no record. Returns its trial-steps/s and its final link angles
    (N,) (tests/test_bench.py holds them to the package's batch).
    """
    exp = load_experiment(os.path.join(CONFIG, f'{name}.yaml'))
    plant, reference, controller = exp.build()
    law, prm = controller.law, controller.structure.params
    pp = plant.params
    I, J, Ks, beta, mgl = (np.full(trials, float(pp[key]))
                           for key in ('I', 'J', 'K', 'beta', 'mgl'))
    nI, nK, nmgl = prm['I'], prm['K'], prm['mgl']
    P, B0, D0 = law.P, law.B0, law.D0
    Y, Z = law.Y, law.Z
    P1_inv, P2_inv = np.linalg.inv(law.P1), np.linalg.inv(law.P2)
    G = float(law.G_hat[0, 0])
    st = law.initial_state
    K = np.tile(st.K.ravel(), (trials, 1))                    # (N, s)
    Phi = np.tile(st.Phi.ravel(), (trials, 1))                # (N, d)
    th1 = np.tile(st.theta1_hat.ravel(), (trials, 1))         # (N, p)
    th2 = np.tile(st.theta2_hat.ravel(), (trials, 1))         # (N, d)
    X = np.tile(np.asarray(plant.x, float), (trials, 1))      # (N, 4)
    dt = exp.sample_period_ns * 1e-9
    h = dt / plant.substeps
    Pb = (P @ B0).ravel()                                     # B0^T P, (n,)
    PD = P @ D0                                               # (n, d)

    def f(X, u):
        spring = Ks * (X[:, 2] - X[:, 0])
        return np.stack([X[:, 1], (spring - mgl * np.sin(X[:, 0])) / I, X[:, 3],
                         (u - beta * X[:, 3] - spring) / J], axis=1)

    start = time.perf_counter()
    for k in range(steps):
        r = np.asarray(reference.sample(k * dt), float)
        s1, c1 = np.sin(X[:, 0]), np.cos(X[:, 0])
        x3 = (nK * (X[:, 2] - X[:, 0]) - nmgl * s1) / nI
        x4 = (nK * (X[:, 3] - X[:, 1]) - nmgl * c1 * X[:, 1]) / nI
        e = np.stack([X[:, 0] - r[0], X[:, 1] - r[1], x3 - r[2], x4 - r[3]], axis=1)
        F = np.concatenate([e, np.stack([s1, x3 * c1, X[:, 1] * c1, X[:, 1] ** 2 * s1],
                                        axis=1)], axis=1)
        w_bar = np.zeros((4, 4))
        w_bar[3] = r[1:5]
        w = th1 @ w_bar.T + th2                               # w_hat (N, d)
        u = G * (np.einsum('ns,ns->n', K, F) + np.einsum('nd,nd->n', Phi, w))   # (5)
        g = e @ Pb                                            # B0^T P x, (N,)
        gd = e @ PD                                           # D0^T P x, (N, d)
        K -= dt * g[:, None] * (F @ Y)                        # (6)
        Phi -= dt * g[:, None] * (w @ Z)                      # (7)
        th1 += dt * (gd @ w_bar) @ P1_inv                     # (8)
        th2 += dt * gd @ P2_inv                               # (9)
        for _ in range(plant.substeps):
            k1 = f(X, u)
            k2 = f(X + 0.5 * h * k1, u)
            k3 = f(X + 0.5 * h * k2, u)
            k4 = f(X + h * k3, u)
            X = X + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    wall = time.perf_counter() - start
    return {'trial_steps_per_s': trials * steps / wall, 'final_link': X[:, 0].copy()}


def bench_batch_beside_plain(trials=1000, steps=300, repeats=3):
    """
    Time the package's batch of the flexible joint beside the plain one, in one run.

    Each ``repeats`` times, one after the other, and the best of each kept (as timeit
    does): a shared machine's pauses fall on one side or the other of a single pair and
    moved its ratio from 0.7 to 1.4 here.
    """
    plain, ours = [], []
    for _ in range(repeats):
        plain.append(plain_flexible_joint_batch(trials, steps)['trial_steps_per_s'])
        ours.append(bench_batch('flexible_joint', trials, steps, 1)['trial_steps_per_s'])
    return {'trials': trials, 'trial_steps_per_s': max(ours),
            'plain_trial_steps_per_s': max(plain), 'ratio': max(ours) / max(plain)}


def _loop_line(text):
    found = re.findall(r'^loop: (\{.*\})$', text, re.M)
    return json.loads(found[-1]) if found else None


def bench_ring(steps, domain, priority=0, wire='rclpy'):
    """Steps/s of the bare ring; ``wire``: 'rclpy' messages or the nodes' own 'cdr'."""
    with tempfile.TemporaryDirectory() as tmp:
        group = ProcessGroup(ros_env(domain), tmp)
        module = [sys.executable, '-m', 'adaptive_ros.tools.bench_ring']
        group.start('ctl', module + ['ctl', '0', str(priority), wire])
        group.start('ref', module + ['ref', '0', str(priority), wire])
        group.start('sim', module + ['sim', str(steps), str(priority), wire])
        try:
            group.procs['sim'].wait(120)
        finally:
            group.stop()
        loop = _loop_line(group.tail('sim', 50))
    return steps / loop['seconds']


def bench_lock_step(name, domain, record, priority=0):
    with tempfile.TemporaryDirectory() as tmp:
        summary = run_experiment(os.path.join(CONFIG, f'{name}.yaml'), tmp, domain_id=domain,
                                 plot=False, record=record, thread_priority=priority)
        with open(os.path.join(tmp, 'logs', 'plant_simulator.log'), encoding='utf-8') as fh:
            loop = _loop_line(fh.read())
    return {'steps': loop['steps'], 'loop_seconds': loop['seconds'],
            'steps_per_s': loop['steps'] / loop['seconds'],
            'runner_wall_s': summary['wall_time_s'],
            'startup_to_first_command_s': summary['startup_to_first_command_s']}


def bench_timer_floor(seconds=10.0, priority=0, role='timer'):
    """
    Return what this machine allows, in a process of its own.

    ``role`` 'timer', a bare Python loop sleeping to 1 kHz deadlines; 'spin', a loop that never
    sleeps (CPU taken away).
    """
    import subprocess
    args = [str(seconds)] + ([str(priority)] if role == 'timer' else [])
    out = subprocess.run([sys.executable, '-m', 'adaptive_ros.tools.bench_ring', role, *args],
                         capture_output=True, text=True, timeout=seconds + 60).stdout
    found = re.findall(rf'^{role}: (\{{.*\}})$', out, re.M)
    return json.loads(found[-1]) if found else {'error': out[-500:]}


def bench_real_time(domain, seconds=10.0, priority=0):
    """Run simulator and controller at 1 kHz on the wall clock (``priority``: thread_priority)."""
    cfg = os.path.join(CONFIG, 'van_der_pol.yaml')
    with tempfile.TemporaryDirectory() as tmp:
        group = ProcessGroup(ros_env(domain), tmp)
        args = ['--params-file', cfg, '-p', 'mode:=real_time', '-p', f'duration:={seconds}',
                '-p', f'thread_priority:={priority}']
        group.start('adaptive_controller', node_command('adaptive_controller', *args))
        # the simulator starts its wall clock once sample 0 is answered
        group.start('plant_simulator', node_command('plant_simulator', *args))
        try:
            group.procs['plant_simulator'].wait(seconds + 60)
        finally:
            group.stop()
        text = group.tail('plant_simulator', 100)
    found = re.findall(r'^real-time stats: (\{.*\})$', text, re.M)
    return json.loads(found[-1]) if found else {'error': text[-500:]}


def _ms(value) -> str:
    return 'n/a' if value is None else f'{value:.3f} ms'


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-bench', description=__doc__.splitlines()[0])
    ap.add_argument('--output', type=as_type('--output', output_file),
                    help='write the figures as JSON to this file')
    ap.add_argument('--domain-id', type=integer_in('--domain-id', 0, 232),
                    default=int(os.environ.get('ROS_DOMAIN_ID', 0)) or (os.getpid() % 100 + 1))
    ap.add_argument('--quick', action='store_true', help='offline parts only')
    ap.add_argument('--arms', action='store_true', help='the arm campaigns (2c) only')
    args = ap.parse_args(argv)
    discovery_env(os.environ)
    result = {'machine': {'python': platform.python_version(), 'cpu': platform.processor() or
                          platform.machine(), 'cores': os.cpu_count(),
                          'date': time.strftime('%Y-%m-%d')}}
    if args.arms:
        return _report(result, args, arms=True)
    print('1. controller step (effort + laws), microseconds')
    print(f"   {'example':<16}{'dims':<22}{'median':>8}{'p99':>8}{'paper':>8}{'p99':>8}"
          f"{'speedup':>9}{'rel diff':>10}")
    result['step'] = []
    for name in EXAMPLES:
        r = bench_step(name)
        result['step'].append(r)
        print(f"   {name:<16}{r['dims']:<22}{r['median_us']:>8.1f}{r['p99_us']:>8.1f}"
              f"{r['baseline_median_us']:>8.1f}{r['baseline_p99_us']:>8.1f}{r['speedup']:>8.2f}x"
              f"{r['max_rel_effort_difference']:>10.1e}")
    print('1b. one control period (structure + laws + checks), microseconds')
    result['period'] = []
    for name, structure in PERIOD:
        r = bench_period(name, structure)
        result['period'].append(r)
        print(f"   {r['example']:<28}{r['dims']:<10}{r['median_us']:>8.1f}{r['p99_us']:>8.1f}"
              f"   {r['share_of_period']:.1%} of the period")
    print('2. offline closed loop, steps/s')
    result['offline'] = []
    for name in OFFLINE:
        r = bench_offline(name)
        result['offline'].append(r)
        print(f"   {name:<16}{r['steps_per_s']:>10.0f}  baseline {r['baseline_steps_per_s']:>8.0f}"
              f"  {r['speedup']:.2f}x  (controller only {r['speedup_controller_only']:.2f}x)"
              f"  max |du| {r['max_effort_difference']:.1e}")
    print('2b. batched closed loop, 1000 trials at once, trial-steps/s (beside 2.)')
    result['batch'] = []
    for name, single in zip(EXAMPLES, result['offline']):
        r = bench_batch(name)
        r['speedup_over_offline'] = r['trial_steps_per_s'] / single['steps_per_s']
        result['batch'].append(r)
        print(f"   {name:<16}{r['trial_steps_per_s']:>10.0f}  "
              f"{r['speedup_over_offline']:.1f}x the one-run loop")
    plain = bench_batch_beside_plain()
    result['batch_beside_plain'] = plain
    print(f"   flexible joint again {plain['trial_steps_per_s']:>10.0f}  beside a plain NumPy "
          f"batch {plain['plain_trial_steps_per_s']:.0f}: {plain['ratio']:.2f}x")
    if not args.quick:
        d = args.domain_id
        print('3. lock-step across processes (flexible joint, 15 000 steps), steps/s')
        result['lock_step'] = {}
        for label, priority in SCHEDULING:
            ring = bench_ring(15000, d, priority)
            ring_cdr = bench_ring(15000, d, priority, wire='cdr')
            bare = bench_lock_step('flexible_joint', d, record=False, priority=priority)
            rec = bench_lock_step('flexible_joint', d, record=True, priority=priority)
            result['lock_step'][label] = {
                'bare_ring_steps_per_s': ring, 'bare_ring_cdr_steps_per_s': ring_cdr,
                'three_processes': bare, 'with_recorder': rec,
                'ratio_to_bare_ring': bare['steps_per_s'] / ring,
                'ratio_to_bare_ring_cdr': bare['steps_per_s'] / ring_cdr,
                'ratio_with_recorder': rec['steps_per_s'] / ring}
            rate = bare['steps_per_s']
            print(f"   {label:<19} bare ring {ring:>6.0f} (its CDR as the nodes' {ring_cdr:>6.0f})"
                  f'   three processes {rate:>6.0f} ({rate / ring:.0%}'
                  f" / {rate / ring_cdr:.0%}, loop {bare['loop_seconds']:.1f} s)"
                  f"   with the recorder {rec['steps_per_s']:>6.0f} "
                  f"({rec['steps_per_s'] / ring:.0%}, loop {rec['loop_seconds']:.1f} s)")
        print('4. real time at 1 kHz, 10 s (van der Pol)')
        result['real_time'] = {}
        for label, priority in SCHEDULING:
            rt = bench_real_time(d, priority=priority)
            floor = bench_timer_floor(priority=priority)
            result['real_time'][label] = {**rt, 'bare_timer_loop': floor}
            print(f'   {label:<19} stamp-to-command delay median '
                  f"{_ms(rt.get('delay_median_ms'))}, p99 {_ms(rt.get('delay_p99_ms'))}, "
                  f"max {_ms(rt.get('delay_max_ms'))}; missed periods "
                  f"{rt.get('missed_periods')} of {rt.get('samples')} (a bare Python timer "
                  f"loop here: {floor.get('missed_periods')}, longest period "
                  f"{_ms(floor.get('max_period_ms'))})")
        spin = bench_timer_floor(role='spin')
        result['real_time']['cpu_gaps_busy_loop'] = spin
        print(f'   a loop that never sleeps (normal scheduling) lost the CPU for over '
              f"{spin.get('gaps_over_ms')} ms {spin.get('gaps')} times in "
              f"{spin.get('seconds')} s, "
              f"longest {_ms(spin.get('longest_gap_ms'))}")
        startup = result['lock_step'][SCHEDULING[0][0]]['with_recorder'][
            'startup_to_first_command_s']
        result['startup_to_first_command_s'] = startup
        print(f'5. start-up, runner start to the first command (four processes): {startup:.2f} s')
    return _report(result, args, arms=False)


def _report(result: dict, args, arms: bool) -> int:
    if arms:
        # the supervisors' saturation warnings: a plant of the envelope at its limits is
        # what is timed here, not news
        logging.getLogger('adaptive_ros.supervisor').setLevel(logging.ERROR)
        print('2c. arm campaigns on their envelopes (40 plants, 0.5 s), trial-steps/s')
        result['arms'] = []
        for arm in ARMS:
            for label, suffix in CONTROLLERS:
                r = bench_arm_campaign(arm, suffix)
                result['arms'].append(r)
                print(f"   {arm:<6}{label:<17}{r['trial_steps_per_s']:>8.0f}  one run a trial "
                      f"{r['one_run_trial_steps_per_s']:>7.0f}  {r['speedup']:.2f}x   plant "
                      f"{r['plant_share']:.0%}   1 000 plants x 3 s: "
                      f"{r['thousand_plants_3s_s']:.0f} s on {os.cpu_count()} cores")
    text = json.dumps(result, indent=2)
    if args.output:
        with open(args.output, 'w', encoding='utf-8') as fh:
            fh.write(text)
    print(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
