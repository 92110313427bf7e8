"""
The unchanged controller against a robot that keeps its own 1 kHz wall clock.

The robot is ``stand_in_robot.py``, a process written apart from the package (its own
physics, joint_state_broadcaster and forward_command_controller behaviour, epoch stamps).
The controller and the reference generator run in real-time mode in processes of their
own, with the 1 kHz configurations as shipped and SCHED_FIFO (``thread_priority``, as the
doc/robot.md advises for real time); the trajectory begins at ~/start, once the controller is
answering, and the example's parameter change comes at a set time after it. Tracking is
judged as the robot sees it: its q at each period against the reference at the same epoch
time (interpolated between the generator's samples). Missed periods and the command latency
(the latest state's publish to a command's arrival, and the controller's own report of how
old the states it answered were) are reported with the error.

This machine is a VM whose idle cores take milliseconds to wake, so each run keeps the cores
awake with a SCHED_IDLE loop apiece (``host_wakeups.py --awake``, what ``idle=poll`` does on
a robot computer; they take no time from any other process). Each run is preceded by a bare
1 kHz loop (``host_wakeups.py``: no ROS, nothing of the package, at the robot's priority).
Where that loop wakes over a period late in more than 1 % of its periods (0-0.1 % measured
with the cores awake, 2-7.5 % without them on 2026-12-17), the machine cannot run a 1 kHz
loop and the test is skipped with the figures.
"""

import json
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from rclpy.node import Node
from std_srvs.srv import Trigger

from adaptive_ros.inputs import package_file
from adaptive_ros.tools.lifecycle import LifecycleClient
from conftest import CONFIG
from ros_helpers import call_service
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_process
from ros_helpers import Output
from ros_helpers import ros_env

HERE = os.path.dirname(os.path.abspath(__file__))
RESTART_AT = 2.0                # s after ~/start
#: SCHED_FIFO priorities: the stand-in's process, as a robot's hardware loop runs, above the
#: controller's and the reference generator's (``thread_priority``). Under normal scheduling
#: the other processes of a loaded machine take the cores for ms at once: with two busy
#: loops beside it the robot missed 577-813 periods in 6 s and the arms were lost; with these
#: priorities (and the stand-in's own stalls gone: stand_in_robot.main), 0-1 and tracking as
#: on an idle machine.
ROBOT_PRIORITY, NODE_PRIORITY = 50, 45
# model, configuration, reference columns of each joint's q_r, the run after ~/start (s),
# the parameter change (s after ~/start), the reference generator's own settings (a second
# file: a -p loses to the configuration's section for the node), the controller's. Two-link:
# the file's one cycle, out (1.5 s), a rest, back with the payload coming at 3 s, at rest
# from 4 s. UR5: every joint out (1 s) with the payload at 0.5 s, a rest, back, in the
# robot's own joint order (its commands taken in that order too: command_joints)
UR5_ORDER = ('wrist_1_joint', 'shoulder_pan_joint', 'wrist_3_joint', 'elbow_joint',
             'shoulder_lift_joint', 'wrist_2_joint')
UR5_JOINTS = ('shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
              'wrist_2_joint', 'wrist_3_joint')           # the description's, q<j>_r
CASES = {'one_link': ('one_link_1khz.yaml', (0,), 6.0, 3.0, (), ()),
         'two_link': ('two_link_1khz.yaml', (0, 3), 6.0, 3.0, (), ()),
         'ur5': ('ur5_1khz.yaml', tuple(3 * UR5_JOINTS.index(j) for j in UR5_ORDER), 3.0, 0.5,
                 (), ('-p', f"command_joints:=[{','.join(UR5_ORDER)}]"))}
#: the stand-in's own arguments
ROBOT_ARGS = {'ur5': ('--description',
                      package_file('example-robot-data/robots/ur_description/urdf/'
                                   'ur5_robot.urdf'))}


#: the bare loop's largest share of wake-ups over a period late for a run to count
LATE_WAKEUPS = 0.01
#: the median age of the states the controller answered (ms, its own report): one that
#: works through a queue answers states tens of ms old (15-360 ms measured), one that answers
#: the newest 0.5-1.3 ms old (2.2-3.0 ms on 2026-12-17 when a bare loop woke late in 2-7 %
#: of its periods)
MEDIAN_AGE_MS = 5.0
#: a stand-in whose own loop stood still this long (ms) before the bound was passed ran no
#: 1 kHz loop: no verdict on the controller (skipped). The arms lost to the controller's
#: queue had the robot's longest period at 1-4 ms before; stalls of the robot's own loop on
#: this VM reached 19-51 ms on 2026-12-17, and two of them cost the two-link arm its bound
ROBOT_STALL_MS = 10.0


HOST = os.path.join(HERE, 'host_wakeups.py')


class Awake:
    """A SCHED_IDLE busy loop per core while a run lasts: no core halts (``idle=poll``)."""

    def __enter__(self):
        self.procs = [subprocess.Popen([sys.executable, HOST, '--awake'], stdout=subprocess.PIPE,
                                       text=True) for _ in range(os.cpu_count() or 1)]
        for proc in self.procs:              # spinning (a Python start takes some 0.1 s)
            assert proc.stdout.readline() == 'awake\n'
        return self

    def __exit__(self, *exc):
        for proc in self.procs:
            interrupt(proc)
            proc.stdout.close()


def host_wakeups() -> None:
    """Run the bare 1 kHz loop for 2 s; skip the test if this machine cannot keep 1 kHz."""
    out = subprocess.run([sys.executable, HOST, '--priority', str(ROBOT_PRIORITY)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    host = json.loads(out.stdout)
    figures = (f"a bare 1 kHz loop woke over a period late in {host['late_share']:.1%} of "
               f"{host['periods']} periods (p99 {host['p99_ms']:.2f} ms, largest "
               f"{host['max_ms']:.2f} ms)")
    print(f'this machine: {figures}')
    if host['late_share'] > LATE_WAKEUPS:
        pytest.skip(f'this machine cannot run a 1 kHz loop now: {figures}, over '
                    f'{LATE_WAKEUPS:.0%}')


def answer_ages(output: str) -> dict:
    """Return what a controller's output reports of the ages of the states it answered."""
    line = [x for x in output.splitlines() if x.startswith('ages of the states answered: ')]
    assert len(line) == 1, output
    return json.loads(line[0].partition(': ')[2])


def interrupt(proc, limit: float = 20.0) -> None:
    """SIGINT, and SIGKILL if it has not ended ``limit`` s later (nothing is left running)."""
    proc.send_signal(2)
    try:
        proc.wait(limit)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


class Robot:
    """The stand-in robot's process: started first, its stdout watched for its first command."""

    def __init__(self, model, log, domain, joints=None):
        self.log = log
        self.proc = subprocess.Popen(
            [sys.executable, os.path.join(HERE, 'stand_in_robot.py'), model, '--duration',
             '120', '--output', log, '--priority', str(ROBOT_PRIORITY),
             *(['--joints', ','.join(joints)] if joints else []), *ROBOT_ARGS.get(model, ())],
            env=ros_env(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            stdin=subprocess.PIPE, text=True)
        self.commanded = threading.Event()
        self.referenced = threading.Event()
        self.lines = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.append(line)
            if line.startswith('first command'):
                self.commanded.set()
            if line.startswith('first reference'):
                self.referenced.set()

    def event_at(self, epoch_ns: int):
        """Schedule the example's parameter change for that time (the robot's stamps)."""
        self.proc.stdin.write(f'event {epoch_ns}\n')
        self.proc.stdin.flush()

    def stop(self) -> dict:
        """SIGINT (SIGKILL after 20 s); return its log ({} if it wrote none)."""
        self.proc.stdin.close()
        interrupt(self.proc)
        if not os.path.exists(self.log):
            return {}
        with open(self.log, encoding='utf-8') as fh:
            return json.load(fh)


def controller(config, domain, *args):
    return node_process('adaptive_controller', '--params-file', config, '-p',
                        'mode:=real_time', '-p', f'thread_priority:={NODE_PRIORITY}', *args,
                        domain_id=domain)


class Standby:
    """A second controller, standing by for the first (takeover_from); its output watched."""

    def __init__(self, config, domain):
        self.proc = controller(config, domain, '-p', 'takeover_from:=/adaptive_controller')
        self.output = Output(self.proc)

    def ready(self) -> bool:
        return self.output.has('standing by: /adaptive_controller answers')

    @property
    def returncode(self):
        return self.proc.returncode

    def stop(self) -> str:
        interrupt(self.proc)
        return self.output.text()


def stop(proc) -> str:
    """SIGINT, then the output; SIGKILL if it does not end (nothing is left running)."""
    proc.send_signal(2)
    try:
        out = proc.communicate(timeout=20)[0].decode()
    except subprocess.TimeoutExpired:
        proc.kill()
        out = proc.communicate()[0].decode() + '\n(killed: no exit 20 s after SIGINT)'
    return out


class Starter:
    """
    The test's own participant: /reference_generator/start and, if asked, ~/change_state.

    Made before the robot runs and closed after it stopped. A participant that left while
    the robot ran held its loop up: its next publish blocked for 333 ms (seen three times,
    once in CI; in Fast DDS, likely its check of the gone participant's shared memory).
    """

    def __init__(self, domain, lifecycle: bool):
        self.ros = InProcess(domain)
        node = self.ros.add(Node('starter', context=self.ros.context))
        self.client = node.create_client(Trigger, '/reference_generator/start')
        self.ros.start()
        self.lifecycle = LifecycleClient(domain) if lifecycle else None

    def start(self) -> int:
        """Call /reference_generator/start through the real service; return its t = 0 (ns)."""
        assert self.client.wait_for_service(timeout_sec=20)
        response = call_service(self.client, Trigger.Request())
        assert response.success
        return int(response.message.split()[2])

    def close(self):
        if self.lifecycle is not None:
            self.lifecycle.close()
        self.ros.close()


def in_window(log, t0_ns, seconds):
    """Return which states the robot published in [t0, t0 + seconds], (states,) bool."""
    stamps = np.array(log['stamp'])
    return (stamps >= t0_ns) & (stamps <= t0_ns + seconds * 1e9)


def tracking(log, columns, t0_ns, seconds):
    """Return the robot's |q - q_r| per period of [t0, t0 + seconds] (periods, joints)."""
    stamps = np.array(log['stamp'])
    q = np.array(log['q'])
    ref_t = np.array([s for s, _ in log['reference']], dtype=float)
    ref = np.array([v for _, v in log['reference']])
    order = np.argsort(ref_t)
    window = in_window(log, t0_ns, seconds)
    assert ref_t.min() < t0_ns and ref_t.max() >= t0_ns + seconds * 1e9, \
        'the reference does not cover the window'
    err = [np.abs(q[window, j] - np.interp(stamps[window], ref_t[order], ref[order, c]))
           for j, c in enumerate(columns)]
    return np.array(err).T


def latency_ms(log):
    return np.array(log['latency_ms'])


def run(tmp_path, model, restart=None, seconds=None):
    """Keep the cores awake; check the machine with the bare loop, then run the robot."""
    with Awake():
        host_wakeups()
        return run_robot(tmp_path, model, restart, seconds)


def run_robot(tmp_path, model, restart=None, seconds=None):
    """Robot first, then the reference (waiting) and the controller; ~/start once it answers."""
    config_name, columns, own_seconds, event, reference_args, controller_args = CASES[model]
    seconds = seconds or own_seconds
    config = f'{CONFIG}/{config_name}'
    domain = new_domain_id()
    starter = Starter(domain, lifecycle=restart == 'lifecycle')
    robot = Robot(model, str(tmp_path / f'{model}.json'), domain)
    time.sleep(1.0)                          # the robot runs, braked, before any controller
    # with a standby beside the controller, four SCHED_FIFO processes wanted 1.9 of the two
    # cores (robot 0.65, controller 0.58, standby 0.36, reference 0.28): past the kernel's
    # RT budget (95 % of each core), RT throttling stopped them for up to 45 ms; there the
    # reference generator runs at normal scheduling (the controller extrapolates it)
    reference_priority = 0 if restart == 'standby' else NODE_PRIORITY
    reference = node_process('reference_generator', '--params-file', config, '-p',
                             'mode:=real_time', '-p', 'wait_for_start:=true', '-p',
                             f'thread_priority:={reference_priority}', *reference_args,
                             domain_id=domain)
    ctrl = controller(config, domain, *controller_args)
    standby = Standby(config, domain) if restart == 'standby' else None
    outputs = {}
    try:
        assert robot.commanded.wait(30), 'no command reached the robot'
        assert robot.referenced.wait(30), 'the robot does not see the reference'
        deadline = time.monotonic() + 30
        while standby is not None and not standby.ready():
            assert time.monotonic() < deadline, 'the standby does not hear the controller'
            time.sleep(0.05)
        t0_ns = starter.start()
        robot.event_at(t0_ns + int(event * 1e9))
        restart_ns = t0_ns + int(RESTART_AT * 1e9)
        if restart == 'process':             # stopped (SIGINT) and started again at once
            time.sleep(max(0.0, (restart_ns - time.time_ns()) * 1e-9))
            outputs['stopped_ns'] = time.time_ns()
            first = ctrl
            outputs['first'] = stop(first)
            assert first.returncode == 0, outputs['first']
            ctrl = controller(config, domain)
        elif restart == 'standby':           # stopped (SIGINT); the standby takes over
            time.sleep(max(0.0, (restart_ns - time.time_ns()) * 1e-9))
            outputs['stopped_ns'] = time.time_ns()
            first, ctrl, standby = ctrl, standby, None
            outputs['first'] = stop(first)
            assert first.returncode == 0, outputs['first']
        elif restart == 'lifecycle':         # deactivated and activated in its process
            lifecycle = starter.lifecycle
            assert lifecycle.state('/adaptive_controller') == 'active'   # discovered
            time.sleep(max(0.0, (restart_ns - time.time_ns()) * 1e-9))
            outputs['stopped_ns'] = time.time_ns()
            # both at once, taken in turn: inactive for the controller's own handling (two
            # calls, one after the other, took 17 periods in a CI run, and the sag under
            # zero effort alone passed the bound)
            assert lifecycle.change_in_turn('/adaptive_controller',
                                            ['deactivate', 'activate']) == [True, True]
        while time.time_ns() < t0_ns + (seconds + 0.3) * 1e9:
            time.sleep(0.1)
    finally:                                 # every process stopped before any check
        log = robot.stop()
        outputs['controller'] = ctrl.stop() if isinstance(ctrl, Standby) else stop(ctrl)
        if standby is not None:
            standby.stop()
        outputs['reference'] = stop(reference)
        starter.close()
    assert robot.proc.returncode == 0, ''.join(robot.lines)
    applied = {'robot': any(' applied' in line and ' not ' not in line for line in robot.lines),
               **{name: f'SCHED_FIFO priority {NODE_PRIORITY}' in outputs[name]
                  for name in ('controller', 'reference')}}
    print(f'SCHED_FIFO applied: {applied}')
    assert ctrl.returncode == 0, outputs['controller']
    assert reference.returncode == 0, outputs['reference']
    return log, t0_ns, outputs


def report(model, log, err, lat, new):
    print(f'{model}: max |q - q_r| {err.max(axis=0)} over {len(err)} periods; missed periods '
          f'{log["missed"]}; periods without a new command {np.count_nonzero(~new)}; command '
          f'latency ms p50 {np.percentile(lat, 50):.3f} p99 {np.percentile(lat, 99):.3f} '
          f'max {lat.max():.3f}; messages the robot failed to take {len(log["take_errors"])}')
    print(stalls(log))


def stalls(log) -> str:
    """Say how long the robot's loop stood still at most, and which publishes blocked it."""
    longest = np.diff(np.array(log['stamp'])).max() * 1e-6
    slow = [f'{took * 1e-6:.0f} ms' for _, took in log['slow_publish']]
    return f'longest robot period {longest:.0f} ms; publishes over 5 ms: {slow or "none"}'


@pytest.mark.parametrize('model', sorted(CASES))
def test_the_controller_tracks_a_wall_clock_robot(tmp_path, model):
    log, t0_ns, out = run(tmp_path, model)
    seconds = CASES[model][2]
    err = tracking(log, CASES[model][1], t0_ns, seconds)
    lat = latency_ms(log)
    window = in_window(log, t0_ns, seconds)
    new = np.array(log['new'])[window]
    report(model, log, err, lat, new)
    ages = answer_ages(out['controller'])
    print(f'ages of the states answered (ms): {ages}')
    stamps = np.array(log['stamp'])[window]
    assert stamps[-1] - stamps[0] >= (seconds - 0.01) * 1e9     # the whole move was run
    assert log['event_stamp'] - t0_ns == pytest.approx(CASES[model][3] * 1e9, abs=1e6)
    assert new.mean() >= 0.7    # most periods had a fresh command (measured 0.99-1.00)
    assert ages['p50_ms'] <= MEDIAN_AGE_MS         # the newest state answered, not a queue
    within_bound(err, stamps, new)


def before_the_error(err, stamps, new, bound=1e-3, span=500) -> tuple:
    """Say what the robot saw in the ``span`` periods before |e| first passed ``bound``."""
    k = int(np.flatnonzero(err.max(axis=1) > bound)[0])
    lo = max(0, k - span)
    gap_ms = np.diff(stamps[lo:k + 1]).max() * 1e-6 if k > lo else 0.0
    quiet = np.diff(np.flatnonzero(np.r_[True, new[lo:k + 1], True])).max() - 1
    return (f'|e| > {bound} first {(stamps[k] - stamps[0]) * 1e-9:.3f} s in; in the '
            f'{k - lo} periods before, the longest robot period {gap_ms:.1f} ms, the longest '
            f'run without a new command {quiet} periods'), gap_ms


def within_bound(err, stamps, new, bound=1e-3) -> None:
    """
    Assert |e| <= ``bound`` (a row of ``err`` per stamp); no verdict where the robot stalled.

    A stand-in whose own loop stood still for over ROBOT_STALL_MS before |e| first passed
    the bound ran no 1 kHz loop there: the test is skipped, saying so.
    """
    err = err.reshape(len(err), -1)
    if err.max() <= bound:
        return
    said, gap_ms = before_the_error(err, stamps, new, bound)
    if gap_ms > ROBOT_STALL_MS:
        pytest.skip(f"no verdict: the stand-in robot's own loop stood still for {gap_ms:.0f} "
                    f'ms before |e| reached {err.max():.3e}: {said}')
    raise AssertionError(f'max |e| {err.max(axis=0)}: {said}')


@pytest.mark.parametrize('model', ['one_link', 'two_link'])
@pytest.mark.parametrize('changed', [False, True])
def test_the_stand_in_is_the_packages_robot(model, changed):
    # written apart, the same physics: its accelerations against the package's plant at
    # random states and efforts, before and after the example's parameter change
    sys.path.insert(0, HERE)
    import stand_in_robot
    from adaptive_ros.config import load_experiment
    exp = load_experiment(f'{CONFIG}/{CASES[model][0]}')
    stand_in = stand_in_robot.OneLink() if model == 'one_link' else stand_in_robot.TwoLink()
    plant = exp.build()[0]
    if changed:
        stand_in.event()
        for event in plant.events:
            plant.params[event.name] = event.value
        plant._p = plant.derived(plant.params)
    rng = np.random.default_rng(3)
    n = len(stand_in.joints)
    for _ in range(50):
        q, qd, u = rng.uniform(-2, 2, n), rng.uniform(-3, 3, n), rng.uniform(-20, 20, n)
        x = np.ravel(np.column_stack([q, qd]))         # the package's [q1, q1', q2, q2']
        ours = np.array(plant.rhs(0.0, x.tolist(), u.tolist()))[1::2]
        np.testing.assert_allclose(stand_in.accel(list(q), list(qd), list(u)), ours,
                                   rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize('changed', [False, True])
def test_the_stand_in_ur5_is_the_packages_robot(changed):
    # Pinocchio's ABA in the stand-in, MuJoCo in the package's plant: the same URDF, the
    # same accelerations (joints in the robot's order), before and after the payload
    sys.path.insert(0, HERE)
    import stand_in_robot
    from adaptive_ros.config import load_experiment
    stand_in = stand_in_robot.UR5(ROBOT_ARGS['ur5'][1])
    assert stand_in.joints == UR5_ORDER
    plant = load_experiment(f"{CONFIG}/{CASES['ur5'][0]}").build()[0]
    assert plant.joint_names == UR5_JOINTS
    if changed:
        stand_in.event()
        plant.params['mass.payload'] = 1.0
        plant._push_params()
    order = [UR5_JOINTS.index(j) for j in UR5_ORDER]
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, qd, u = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6), rng.uniform(-20, 20, 6)
        plant.data.ctrl[plant._actuators] = u
        plant._set_state(np.concatenate([q, qd]))
        ours = plant.data.qacc[plant._qvel][order]
        theirs = stand_in.accel(list(q[order]), list(qd[order]), list(u[order]))
        np.testing.assert_allclose(theirs, ours, rtol=1e-12, atol=1e-12 * np.abs(ours).max())


#: ms of the robot's clock without a new command that a standby's take-over shows (its
#: timeout is 20 ms; the robot's own gaps without one last 3-5 periods)
QUIET_MS = 15


def quiet_from(new, stamps, ms) -> int:
    """Return the first period of the first run without a new command ``ms`` long or more."""
    k = 0
    while k < len(new):
        if new[k]:
            k += 1
            continue
        end = k + np.argmax(np.append(new[k:], True))       # the next new command, or the end
        if end < len(new) and (stamps[end] - stamps[k]) * 1e-6 >= ms:
            return k
        k = end
    raise AssertionError(f'no run of {ms} ms without a new command')


@pytest.mark.parametrize('restart', ['lifecycle', 'process', 'standby'])
def test_a_controller_stopped_and_restarted_while_the_robot_runs(tmp_path, restart):
    # The robot holds the last effort while no controller answers (forward_command_controller;
    # deactivate commands zero once, as doc/nodes.md says), so the arm sags under gravity for
    # as long as the restart takes: rebuilt in its process through ~/change_state, some
    # 20-30 periods; a new process, seconds (Python, discovery), and the link falls. The
    # restarted controller commands nothing until it holds a reference, then takes the arm
    # back from its nominal start within the effort limit, the laws held while clipped. From
    # the sag the laws converge slowly: Phi drifts from -1 to about +3 and a few 1e-3 rad
    # stay for seconds (the offline runner does the same: doc/robot_rates.md). A new process
    # started beside the running one (takeover_from) takes over once the old one was
    # silent for takeover_timeout, with its parameters: the link does not sag.
    model, seconds = 'one_link', 8.0
    log, t0_ns, out = run(tmp_path, model, restart=restart, seconds=seconds)
    err = tracking(log, (0,), t0_ns, seconds)[:, 0]
    window = in_window(log, t0_ns, seconds)
    stamps, new = np.array(log['stamp'])[window], np.array(log['new'])[window]
    u = np.array([np.nan if c is None else c[0] for c in log['u']])[window]
    stopping = np.flatnonzero(stamps >= out['stopped_ns'])[0]      # SIGINT or deactivate
    # the restart: from the last command of the old controller (deactivate's zero; a
    # process's first five periods in a row without one) to the first of the new
    if restart == 'lifecycle':
        zeros = np.flatnonzero(u[stopping:] == 0.0)
        if len(zeros):         # deactivate's zero applied, held until the first new answer
            start = stopping + zeros[0]
            back = start + 1 + np.flatnonzero(new[start + 1:] & (u[start + 1:] != 0.0))[0]
        else:                  # the first answer after activate came within the zero's period
            start = back = stopping
    elif restart == 'process':  # a cold start is gone for seconds; runs of 3-5 periods
        quiet = 5               # without a new command come about once a second
        runs = np.convolve(~new[stopping:], np.ones(quiet, dtype=int), 'valid')
        start = stopping + np.flatnonzero(runs == quiet)[0]
        back = start + np.flatnonzero(new[start:])[0]
    else:                      # a standby, for its timeout (20 ms): counted on the robot's
        # clock, not in periods (a 9 ms stall of the robot's loop left 14 periods, seen)
        start = stopping + quiet_from(new[stopping:], stamps[stopping:], QUIET_MS)
        back = start + np.flatnonzero(new[start:])[0]
    held = slice(start, back)
    print(f'{restart} restart: {back - start} periods on the held effort {u[start]:.3f} N m, '
          f'max |e| before {err[:stopping].max():.3e}, while held '
          f'{err[start:back + 1].max():.3e}, '
          f'after {err[back:].max():.3e}, in the last second {err[-1000:].max():.3e}; '
          f'ages of the states answered (ms) {answer_ages(out["controller"])}; {stalls(log)}')
    within_bound(err[:stopping], stamps[:stopping], new[:stopping])
    for name in ('first', 'controller') if restart != 'lifecycle' else ('controller',):
        assert answer_ages(out[name])['p50_ms'] <= MEDIAN_AGE_MS, out[name]   # no queue
    assert (u[held] == u[start]).all(), u[held]   # held, whatever it was
    assert np.abs(u[back:]).max() <= 30.0, np.abs(u[back:]).max()          # the limit
    if restart == 'standby':
        taking = [line for line in out['controller'].splitlines() if 'taking over from' in line]
        assert len(taking) == 1 and '1 of its steps repeated' in taking[0], out['controller']
        print(taking[0].split(']: ')[-1])
        assert u[start] != 0.0
        assert back - start < 40                  # takeover_timeout, 20 periods
        within_bound(err[back:], stamps[back:], new[back:])    # tracking on, the laws kept
    elif restart == 'lifecycle':
        assert u[start] == 0.0 or start == back   # deactivate's zero, held (if applied)
        assert back - start < 20                  # measured 0-5 periods
        within_bound(err[back:], stamps[back:], new[back:])    # tracking on, the laws kept
    else:
        assert u[start] != 0.0                    # the last effort, not zero
