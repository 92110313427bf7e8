"""Faults injected into running processes: nothing hangs, the loop resumes, the watchdog acts."""

import json
import re
import signal
import time

import numpy as np
from rclpy.node import Node
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_parameters
from ros_helpers import node_process
from ros_helpers import Output

# three processes and no recorder; the controller on sim time is a second /clock subscriber
PARAMS = ['--params-file', f'{CONFIG}/one_link.yaml']
RING = node_parameters({'plant_simulator': {'min_clock_subscribers': 2}})


def start_ring(domain, duration='1.0', command_timeout='4.0'):
    sim_time = ['-p', 'use_sim_time:=true', '-p', f'duration:={duration}']
    controller = node_process('adaptive_controller', *PARAMS, *sim_time, domain_id=domain)
    reference = node_process('reference_generator', *PARAMS, *sim_time, domain_id=domain)
    simulator = node_process('plant_simulator', *PARAMS, *RING, '-p', f'duration:={duration}',
                             '-p', f'command_timeout:={command_timeout}', domain_id=domain)
    return controller, reference, simulator


class Watcher(Node):
    """
    Stamps of joint_states, (arrival time, effort) of effort_command.

    Raw and keep-all, read by rclpy only when asked: a watcher slower than the loop
    would otherwise lag behind it, or lose samples from its history.
    """

    def __init__(self, context):
        super().__init__('watcher', context=context)
        self._raw = {'states': [], 'commands': []}
        self._read = {'states': [], 'commands': []}
        keep_all = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                              reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(JointState, 'joint_states', self._raw['states'].append,
                                 keep_all, raw=True)
        self.create_subscription(
            JointState, 'effort_command',
            lambda data: self._raw['commands'].append((time.monotonic(), data)), keep_all,
            raw=True)

    def _catch_up(self, kind: str) -> list:
        raw, read = self._raw[kind], self._read[kind]
        for item in raw[len(read):len(raw)]:
            if kind == 'states':
                read.append(to_ns(deserialize_message(item, JointState).header.stamp))
            else:
                read.append((item[0], list(deserialize_message(item[1], JointState).effort)))
        return read

    @property
    def states(self) -> list:
        return self._catch_up('states')

    @property
    def commands(self) -> list:
        return self._catch_up('commands')


def wait_for(condition, limit, what):
    deadline = time.monotonic() + limit
    while not condition():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        time.sleep(0.02)


def stop(*procs):
    outs = []
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    for p in procs:
        outs.append(p.communicate(timeout=30)[0].decode())
    return outs


def test_controller_killed_then_restarted_the_loop_resumes():
    domain = new_domain_id()
    ros = InProcess(domain)
    watcher = ros.add(Watcher(ros.context))
    ros.start()
    # killed after 500 of its 2 000 samples, restarted: the loop goes on to the end
    controller, reference, simulator = start_ring(domain, duration='0.2', command_timeout='20.0')
    try:
        wait_for(lambda: len(watcher.states) > 500, 60, 'the loop to run')
        controller.send_signal(signal.SIGKILL)
        controller.wait(10)
        # the watcher lags behind the loop: wait until it holds the simulator's retries of the
        # state no one answered (its last five the same stamp, the newest: 0.25 s of retries);
        # a quiet spell of the watcher alone proved nothing under load (a state answered
        # before the kill came after one)

        def stalled():
            seen = watcher.states
            return len(seen) >= 5 and len(set(seen[-5:])) == 1 and seen[-1] == max(seen)
        wait_for(stalled, 30, "the simulator's retries of the stalled state")
        stalled_at = len(set(watcher.states))
        time.sleep(1.0)                      # the simulator waits (retrying), it does not crash
        assert simulator.poll() is None
        assert len(set(watcher.states)) == stalled_at    # retries repeat the stalled stamp
        controller = node_process('adaptive_controller', *PARAMS, '-p', 'use_sim_time:=true',
                                  domain_id=domain)
        sim_out = simulator.communicate(timeout=120)[0].decode()
        if simulator.returncode != 0:
            controller.send_signal(signal.SIGINT)
            sim_out += '\n--- restarted controller ---\n' + \
                controller.communicate(timeout=20)[0].decode()
        assert simulator.returncode == 0, sim_out
        assert 'finished at t = 0.2000 s, 2000 steps' in sim_out
        assert max(watcher.states) == 200_000_000       # the last sample, t = 0.2 s
    finally:
        outs = stop(controller, reference, simulator)
        ros.close()
    assert controller.returncode == 0 and reference.returncode == 0, outs


class States(Node):
    """Every joint_states message, raw and keep-all (read after the run)."""

    def __init__(self, context):
        super().__init__('states', context=context)
        self.raw = []
        keep_all = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                              reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(JointState, 'joint_states', self.raw.append, keep_all,
                                 raw=True)

    def by_stamp(self) -> dict:
        msgs = (deserialize_message(data, JointState) for data in list(self.raw))
        return {to_ns(m.header.stamp): m for m in msgs}


def test_a_standby_takes_over_from_a_killed_controller_and_the_run_is_the_offline_one():
    # The restart without a gap: a second controller of the same name stands by
    # (takeover_from), the first is killed mid-run, the second takes over when the
    # simulator repeats the state no one answered, with the first one's parameters, and
    # repeats its last steps. The run is the offline runner's, sample for sample.
    domain = new_domain_id()
    ros = InProcess(domain)
    states = ros.add(States(ros.context))
    ros.start()
    sim_time = ['-p', 'use_sim_time:=true', '-p', 'duration:=0.4']     # 4 000 samples
    standby = node_process('adaptive_controller', *PARAMS, *sim_time, '-p',
                           'takeover_from:=/adaptive_controller', domain_id=domain)
    watch = Output(standby)
    controller = node_process('adaptive_controller', *PARAMS, *sim_time, domain_id=domain)
    reference = node_process('reference_generator', *PARAMS, *sim_time, domain_id=domain)
    # joint_states: both controllers and this test; /clock: both and the reference
    ring = node_parameters({'plant_simulator': {'min_subscribers': 3,
                                                'min_clock_subscribers': 3}})
    simulator = node_process('plant_simulator', *PARAMS, *ring, '-p', 'duration:=0.4', '-p',
                             'command_timeout:=20.0', domain_id=domain)
    try:
        wait_for(lambda: watch.has('standing by: /adaptive_controller answers'), 60,
                 'the standby to hear the controller')
        wait_for(lambda: len(states.raw) > 2000, 60, 'the loop to run')
        controller.send_signal(signal.SIGKILL)
        controller.wait(10)
        killed_after = len(states.raw)
        sim_out = simulator.communicate(timeout=120)[0].decode()
        assert simulator.returncode == 0, sim_out
    finally:
        outs = stop(standby, reference, simulator)
        ros.close()
    out = watch.text()
    assert standby.returncode == 0 and reference.returncode == 0, (out, outs)
    assert killed_after < 3600, killed_after           # killed mid-run, not at its end
    taking = [line for line in out.splitlines() if 'taking over from /adaptive_controller'
              in line]
    assert len(taking) == 1 and 'of its steps repeated' in taking[0], out
    print(taking[0])
    exp = load_experiment(f'{CONFIG}/one_link.yaml')
    plant, ref, ctrl = exp.build()
    offline = run_closed_loop(plant, ref, ctrl, exp.sample_period_ns,
                              steps_of(0.4, exp.sample_period_ns))
    js = states.by_stamp()
    assert sorted(js) == offline.t_ns.tolist()
    assert [js[t].position[0] for t in sorted(js)] == offline.positions[:, 0].tolist()
    assert [js[t].velocity[0] for t in sorted(js)] == offline.velocities[:, 0].tolist()


def test_controller_killed_for_good_the_simulator_gives_up_instead_of_hanging():
    domain = new_domain_id()
    controller, reference, simulator = start_ring(domain, duration='5.0', command_timeout='2.0')
    try:
        # Let the loop start (its log says so; read by a thread, so a silent simulator
        # cannot block the test), then kill the controller.
        output = Output(simulator)
        wait_for(lambda: output.has('starting'), 60, 'the loop to start')
        time.sleep(0.5)
        controller.send_signal(signal.SIGKILL)
        killed = time.monotonic()
        simulator.wait(30)
        out = output.text()
        assert time.monotonic() - killed < 2.0 + 5.0
        assert simulator.returncode == 1
        assert re.search(r'no effort_command for t = [\d.]+ s in 2.0 s: giving up', out)
    finally:
        stop(reference, simulator)


def test_simulator_killed_watchdog_commands_zero_effort():
    domain = new_domain_id()
    ros = InProcess(domain)
    watcher = ros.add(Watcher(ros.context))
    ros.start()
    sim_time = ['-p', 'use_sim_time:=true', '-p', 'duration:=30.0']
    controller = node_process('adaptive_controller', *PARAMS, *sim_time,
                              '-p', 'watchdog_timeout:=0.3', domain_id=domain)
    reference = node_process('reference_generator', *PARAMS, *sim_time, domain_id=domain)
    simulator = node_process('plant_simulator', *PARAMS, *RING, '-p', 'duration:=30.0',
                             domain_id=domain)
    try:
        # the watcher's effort_command subscription may match the controller after the loop
        # has begun (discovery, up to some seconds here): wait for commands too
        wait_for(lambda: len(watcher.states) > 2000 and len(watcher.commands) > 200, 60,
                 'the loop to run')
        simulator.send_signal(signal.SIGKILL)
        simulator.wait(10)
        killed = time.monotonic()
        wait_for(lambda: watcher.commands and watcher.commands[-1][1] == [0.0]
                 and watcher.commands[-1][0] > killed, 15, 'a zero command')
        # The age at which it trips is tested in test_controller_inputs.py on a clock of the
        # test's own: arrival times here include this process's own lag behind the loop, so
        # the commands of the loop are told from the watchdog's by value, not by arrival.
        before = [u for t, u in watcher.commands if u != [0.0]]
        assert np.abs(before[-1][0]) > 1.0       # it was holding the link against gravity
    finally:
        outs = stop(controller, reference)
        ros.close()
    # killed mid-run (30 s of simulated time not reached): an error, not the clean end
    assert re.search(r'\[ERROR\].*no joint_states for 0.3 s: commanding zero effort', outs[0])
    assert "ended after the run's duration" not in outs[0]
    assert controller.returncode == 0, outs[0]


def test_experiment_runner_stops_everything_when_a_process_fails(tmp_path):
    import pytest

    from adaptive_ros.tools.experiment import ExperimentFailed
    from adaptive_ros.tools.experiment import run_experiment
    from adaptive_ros.tools.stress import alive
    with pytest.raises(ExperimentFailed) as err:
        run_experiment(f'{CONFIG}/one_link.yaml', str(tmp_path), duration=0.1,
                       domain_id=new_domain_id(), plot=False,
                       extra_args={'adaptive_controller': {'bogus_gain': 1.0}})
    text = str(err.value)
    # the managed bring-up: configure is refused, the reason in the controller's log
    assert '/adaptive_controller: configure refused' in text
    assert "bad configuration: parameter 'adaptive_controller.bogus_gain'" in text
    # no orphan: every child it started, by PID, has exited
    assert set(err.value.pids) == {'mcap_recorder', 'adaptive_controller',
                                   'reference_generator', 'plant_simulator'}
    assert [name for name, pid in err.value.pids.items() if alive(pid)] == []


def test_every_node_stops_cleanly_on_sigint_and_sigterm(tmp_path):
    for sig in (signal.SIGINT, signal.SIGTERM):
        domain = new_domain_id()
        procs = {
            'plant_simulator': node_process('plant_simulator', *PARAMS, domain_id=domain),
            'reference_generator': node_process('reference_generator', *PARAMS,
                                                domain_id=domain),
            'adaptive_controller': node_process('adaptive_controller', *PARAMS,
                                                domain_id=domain),
            'mcap_recorder': node_process('mcap_recorder', '-p',
                                          f'output:={tmp_path}/{sig.name}.mcap',
                                          domain_id=domain),
        }
        # every node is made, as its first log line says: run() installs its handlers before
        # it makes the node. (Read from the logs, not from a probe node of this process: a
        # probe whose participant is destroyed while the four nodes' endpoints are being
        # discovered hung this test for good once, inside Fast DDS's participant teardown.)
        outs = {name: Output(p) for name, p in procs.items()}
        wait_for(lambda: all(any('[INFO]' in line and f'[{name}]' in line for line in o.lines)
                             for name, o in outs.items()), 60, 'the four nodes')
        for p in procs.values():
            p.send_signal(sig)
        for name, p in procs.items():
            p.wait(30)
            assert p.returncode == 0, f'{name} on {sig.name}: {outs[name].text()}'
        from mcap.reader import make_reader
        with open(tmp_path / f'{sig.name}.mcap', 'rb') as fh:
            assert make_reader(fh).get_summary() is not None


STUCK_TEARDOWN = """
import sys, time
from adaptive_ros.nodes import common
from adaptive_ros.nodes.reference_generator import ReferenceGenerator
common.TEARDOWN_DEADLINE = 0.5
class Stuck(ReferenceGenerator):
    def destroy_node(self):          # rclpy's destroy_node, as it hung under load
        print('tearing down', flush=True)
        time.sleep(60)
sys.exit(common.run(Stuck, ['stuck', '--ros-args', '--params-file', sys.argv[1]]))
"""


def test_a_teardown_that_hangs_ends_the_process_with_every_stack():
    # A node whose destroy_node never returns: past TEARDOWN_DEADLINE the process writes
    # every thread's stack and exits with code 1, instead of spinning for good.
    import subprocess
    import sys
    from ros_helpers import isolated_env
    proc = subprocess.Popen([sys.executable, '-c', STUCK_TEARDOWN, PARAMS[1]],
                            env=isolated_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    out = Output(proc)
    wait_for(lambda: out.has('reference_generator') or proc.poll() is not None, 30,
             'the node to start')
    time.sleep(0.2)
    started = time.monotonic()
    proc.send_signal(signal.SIGINT)
    proc.wait(20)
    text = out.text()
    assert proc.returncode == 1, text
    assert 'tearing down' in text and 'Timeout (0:00:00.500000)!' in text, text
    assert 'in destroy_node' in text and 'in teardown' in text, text
    assert time.monotonic() - started < 10.0


def test_real_time_simulator_closes_the_loop_before_its_clock_starts():
    domain = new_domain_id()
    args = ['--params-file', f'{CONFIG}/van_der_pol.yaml', '-p', 'mode:=real_time',
            '-p', 'duration:=0.5']
    controller = node_process('adaptive_controller', *args, domain_id=domain)
    simulator = node_process('plant_simulator', *args, *node_parameters(
        {'plant_simulator': {'min_subscribers': 1}}), domain_id=domain)
    try:
        out = simulator.communicate(timeout=60)[0].decode()
    finally:
        stop(controller, simulator)
    assert simulator.returncode == 0, out
    # sample 0 is answered before the wall clock runs; then every period is a sample
    assert out.index('sample 0 until it is answered') < out.index('loop closed') < \
        out.index('real-time stats')
    stats = json.loads(re.search(r'^real-time stats: (\{.*\})$', out, re.M).group(1))
    assert stats['samples'] == 500
    # most periods got a command; in real time the simulator takes the newest only, so on a
    # loaded machine some are passed over (taken: 72-85 % on 2026-12-17, a bare 1 kHz loop
    # then waking late in 4-7 % of its periods; with a queue every one, late)
    assert stats['commands'] >= 0.6 * stats['samples']


class _Group:
    """What _judge reads of a ProcessGroup: the signals it needed, logs, PIDs."""

    def __init__(self, forced):
        self.forced, self.pids = forced, {'mcap_recorder': 1}

    def tail(self, name, lines=15):
        return 'recorded counts: {...}\nThread 0x7f (most recent call first):\n  File ...'


def test_a_recorder_killed_after_a_complete_file_is_a_warning_not_a_lost_run(tmp_path):
    import pytest

    from adaptive_ros.tools import sim
    from adaptive_ros.tools.experiment import _judge
    from adaptive_ros.tools.experiment import ExperimentFailed
    assert sim.main([f'{CONFIG}/one_link.yaml', '--output', str(tmp_path), '--duration',
                     '0.01']) == 0
    complete = tmp_path / 'run.mcap'
    codes = {'plant_simulator': 0, 'adaptive_controller': 0, 'reference_generator': 0,
             'mcap_recorder': -9}
    warnings = _judge(codes, _Group({'mcap_recorder': 'SIGKILL'}), str(complete))
    assert [(w['process'], w['stopped_by'], w['exit_code']) for w in warnings] == \
        [('mcap_recorder', 'SIGKILL', -9)]
    assert 'most recent call first' in warnings[0]['log_tail']    # the stacks it wrote
    # the same with a file that was not finished: the run is lost
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(complete.read_bytes()[:-100])
    with pytest.raises(ExperimentFailed, match='not complete'):
        _judge(codes, _Group({'mcap_recorder': 'SIGKILL'}), str(cut))
    # a process that failed by itself (a positive code) fails the run whatever the file
    with pytest.raises(ExperimentFailed, match='processes failed'):
        _judge({**codes, 'adaptive_controller': 1}, _Group({}), str(complete))
    # and a clean stop is no warning at all
    assert _judge({**codes, 'mcap_recorder': 0}, _Group({}), str(complete)) == []


def test_a_fault_offline_and_on_the_nodes_alike(tmp_path):
    # The same faulty input (|x| past fault_error_bound during the start-up transient of one_link)
    # through the offline runner and through the nodes in lock-step: the same sample latches the
    # fault, both command zero from it on, and the runs are equal.
    from adaptive_ros.config import load_experiment
    from adaptive_ros.loop import run_closed_loop
    from adaptive_ros.recording.run_file import read_trajectory
    from adaptive_ros.tools.experiment import run_experiment

    bound = {'adaptive_controller': {'fault_error_bound': 0.05}}
    exp = load_experiment(f'{CONFIG}/one_link.yaml', overrides=bound)
    plant, reference, controller = exp.build()
    offline = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 3000,
                              exp.supervisor(controller))
    k = int(np.argmax(offline.fault))
    assert 0 < k < 3000 and offline.fault[k:].all() and np.all(offline.u[k:] == 0.0)
    summary = run_experiment(f'{CONFIG}/one_link.yaml', str(tmp_path), duration=0.3,
                             domain_id=new_domain_id(), plot=False, extra_args=bound)
    nodes = read_trajectory(summary['mcap'])
    assert summary['fault_at_s'] == offline.summary()['fault_at_s']
    for name in ('t_ns', 'positions', 'velocities', 'u', 'x', 'adaptive', 'fault'):
        np.testing.assert_array_equal(getattr(nodes, name), getattr(offline, name), err_msg=name)


def test_a_shared_memory_file_whose_owner_died_is_told_from_a_live_ones(tmp_path):
    # What a node that stops reads before it closes its DDS participant: the Fast DDS files
    # it has mapped (/proc/self/maps) whose owner no longer holds their _el lock. Closing it
    # then crashed Fast DDS now and then (nodes.common.teardown).
    import fcntl
    import os
    from adaptive_ros.nodes.common import dead_peers_mapped
    from adaptive_ros.nodes.common import remove_own_segments
    base = f'/dev/shm/fastrtps_adaptive_ros_test_{os.getpid()}'
    live, dead, gone = base + '_live', base + '_dead', base + '_gone'
    created = [live, live + '_el', dead, dead + '_el', gone]
    for path in created:
        open(path, 'wb').close()
    held = os.open(live + '_el', os.O_RDONLY)
    try:
        fcntl.flock(held, fcntl.LOCK_EX)              # its owner, alive
        maps = tmp_path / 'maps'
        maps.write_text(''.join(
            f'7f00-7f01 rw-s 00000000 00:1a 42                         {p}\n'
            for p in (live, dead, gone + ' (deleted)')) +
            '7f02-7f03 r-xp 00000000 08:01 7                          /usr/lib/libc.so.6\n')
        # a file removed while mapped was closed by its owner
        assert dead_peers_mapped(str(maps)) == [dead]
        assert dead_peers_mapped(str(tmp_path / 'none')) == []
        # the files a process holds open are its own: its data segments go, ports stay
        fds = tmp_path / 'fd'
        fds.mkdir()
        (fds / '3').symlink_to(live + '_el')
        (fds / '4').symlink_to('/dev/shm/fastrtps_port7000_el')
        (fds / '5').symlink_to(str(tmp_path / 'maps'))
        assert remove_own_segments(str(fds)) == [live, live + '_el']
        assert not os.path.exists(live) and os.path.exists(dead)
    finally:
        os.close(held)
        for path in created:
            if os.path.exists(path):
                os.unlink(path)
