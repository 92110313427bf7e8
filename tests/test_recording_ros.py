"""Recording with mcap_recorder, replaying with mcap_replayer, re-running on a log."""

import json
from pathlib import Path
import re
import signal
import struct
import time

from mcap.reader import make_reader
import numpy as np
import pytest
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rosbags.highlevel import AnyReader
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from adaptive_ros import topics as T
from adaptive_ros.nodes.common import LOSSLESS
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.recording.mcap_io import read_metadata
from adaptive_ros.recording.recover import recover
from adaptive_ros.recording.schemas import ros2msg_schema
from adaptive_ros.tools import plot
from adaptive_ros.tools import rerun
from adaptive_ros.tools import sim
from adaptive_ros.tools.experiment import run_experiment
from conftest import CONFIG
from foxglove_check import assert_foxglove_decodes_everything
from ros_helpers import call_service
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_process

DURATION = 0.3


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp('recorded')
    domain = new_domain_id()
    summary = run_experiment(f'{CONFIG}/one_link.yaml', str(out), duration=DURATION,
                             domain_id=domain, plot=False)
    return out, summary


def counts_in_log(path, label):
    text = Path(path).read_text()
    found = re.findall(rf'^{label} counts: (\{{.*\}})$', text, re.M)
    assert found, f'no "{label} counts" line in {path}'
    return json.loads(found[-1])


def test_recording_holds_every_published_message(recorded):
    out, _ = recorded
    logs = out / 'logs'
    published = {}
    for node in ('plant_simulator', 'reference_generator', 'adaptive_controller'):
        published.update(counts_in_log(logs / f'{node}.log', 'published'))
    recorded_counts = counts_in_log(logs / 'mcap_recorder.log', 'recorded')
    assert set(recorded_counts) == set(T.RUN_TOPICS)
    for topic, count in recorded_counts.items():
        assert count == published[topic], topic
    assert published[T.JOINT_STATES] >= int(DURATION * 1e4) + 1
    # and the file says the same
    with open(out / 'run.mcap', 'rb') as fh:
        stats = make_reader(fh).get_summary()
    by_topic = {c.topic: stats.statistics.channel_message_counts[c.id]
                for c in stats.channels.values()}
    assert by_topic == recorded_counts


def test_recording_decodes_in_foxglove(recorded):
    out, _ = recorded
    assert_foxglove_decodes_everything(out / 'run.mcap', T.RUN_TOPICS)


def test_recording_is_read_by_rosbags_in_rosbag2_form(recorded):
    out, _ = recorded
    store = get_typestore(Stores.ROS2_JAZZY)
    n = 0
    with AnyReader([out / 'run.mcap'], default_typestore=store) as reader:
        for conn, _, raw in reader.messages():
            assert reader.deserialize(raw, conn.msgtype) is not None
            n += 1
        assert {c.topic for c in reader.connections} == set(T.RUN_TOPICS)
    with open(out / 'run.mcap', 'rb') as fh:
        reader = make_reader(fh)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        # every message the file counts, each topic's at least one per sample
        assert n == summary.statistics.message_count
        assert min(summary.statistics.channel_message_counts.values()) >= DURATION * 1e4 + 1
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            assert (channel.message_encoding, schema.encoding) == ('cdr', 'ros2msg')
            assert schema.data.decode() == ros2msg_schema(schema.name)
            assert 'reliability: reliable' in channel.metadata['offered_qos_profiles']


def test_rerun_reproduces_the_logged_efforts(recorded, tmp_path):
    out, _ = recorded
    same = rerun.rerun(str(out / 'run.mcap'))
    assert same['samples'] == int(DURATION * 1e4) + 1
    assert same['max_abs_difference'] <= 1e-9
    changed = tmp_path / 'changed.yaml'
    changed.write_text(Path(f'{CONFIG}/one_link.yaml').read_text().replace(
        'Y: [6000.0]', 'Y: [3000.0]'))
    other = rerun.rerun(str(out / 'run.mcap'), str(changed))
    assert other['max_abs_difference'] > 1e-3
    assert rerun.main([str(out / 'run.mcap')]) == 0


def test_same_figures_from_a_recording_as_from_an_offline_run(recorded, tmp_path):
    out, _ = recorded
    offline = tmp_path / 'offline'
    sim.simulate(f'{CONFIG}/one_link.yaml', duration=DURATION, output=str(offline))
    ros_figs = plot.plot_run(str(out / 'run.mcap'), str(tmp_path / 'ros_figs'))
    off_figs = plot.plot_run(str(offline / 'run.mcap'), str(tmp_path / 'off_figs'))
    for a, b in zip(ros_figs, off_figs):
        assert Path(a).name == Path(b).name
        assert Path(a).read_bytes() == Path(b).read_bytes(), Path(a).name


# ----------------------------------------------------------------------------- signals
class Counter(Node):
    def __init__(self, context, qos=QOS):
        super().__init__('counter_pub', context=context)
        self.pub = self.create_publisher(Float64MultiArray, '/counter', qos)
        self.sent = 0

    def send(self):
        self.pub.publish(Float64MultiArray(data=[float(self.sent)]))
        self.sent += 1


def record_then_signal(tmp_path, sig, rate_hz=500.0, seconds=2.0, flush_period=0.2):
    domain = new_domain_id()
    path = tmp_path / f'{sig.name}.mcap'
    ros = InProcess(domain)
    counter = ros.add(Counter(ros.context))
    ros.start()
    recorder = node_process('mcap_recorder', '-p', f'output:={path}',
                            '-p', "topics:=['/counter']", '-p', f'flush_period:={flush_period}',
                            domain_id=domain)
    try:
        deadline = time.monotonic() + 30
        while counter.pub.get_subscription_count() < 1:
            assert time.monotonic() < deadline, 'recorder not discovered'
            time.sleep(0.02)
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            counter.send()
            time.sleep(1.0 / rate_hz)
        # every message reached the recorder's reader (reliable: acknowledged) ...
        assert counter.pub.wait_for_all_acked(Duration(seconds=10))
        if sig != signal.SIGKILL:
            # ... and, for a signal that finishes the file, was taken and flushed to it: what
            # the finished file must then still hold
            deadline = time.monotonic() + 10
            while flushed_messages(path) < counter.sent:
                assert time.monotonic() < deadline, 'the recorder did not write every message'
                time.sleep(0.02)
        recorder.send_signal(sig)
        out = recorder.communicate(timeout=20)[0].decode()
    finally:
        ros.close()
    return path, counter.sent, recorder.returncode, out


def flushed_messages(path) -> int:
    """Messages readable now from a file the recorder is still writing (flushed chunks)."""
    from mcap.exceptions import McapError
    from mcap.records import Message
    from mcap.stream_reader import StreamReader
    count = 0
    try:
        with open(path, 'rb') as fh:
            for record in StreamReader(fh, skip_magic=False).records:
                count += isinstance(record, Message)
    except (McapError, OSError, EOFError, ValueError, struct.error):
        pass                                     # the unfinished end
    return count


def read_counter(path):
    with open(path, 'rb') as fh:
        reader = make_reader(fh)
        return [struct_value(m.data) for _, _, m in reader.iter_messages()]


def struct_value(data):
    # CDR of Float64MultiArray with an empty layout: the last 8 bytes are the one double.
    return np.frombuffer(bytes(data)[-8:], dtype='<f8')[0]


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_sigint_and_sigterm_finish_the_file(tmp_path, sig):
    path, sent, code, out = record_then_signal(tmp_path, sig)
    assert code == 0, out
    with open(path, 'rb') as fh:
        summary = make_reader(fh).get_summary()          # footer and summary present
    assert summary is not None and summary.statistics.message_count == sent
    assert read_counter(path) == [float(i) for i in range(sent)]


def test_sigkill_leaves_a_file_recoverable_up_to_the_flush_bound(tmp_path):
    rate, flush = 500.0, 0.2
    path, sent, code, _ = record_then_signal(tmp_path, signal.SIGKILL, rate, 2.0, flush)
    assert code == -signal.SIGKILL
    fixed = tmp_path / 'recovered.mcap'
    result = recover(str(path), str(fixed))
    values = read_counter(fixed)
    # Documented bound: at most the messages of the last flush period (every message had
    # reached the recorder, acknowledged, when it was killed).
    assert values == [float(i) for i in range(len(values))]
    assert len(values) >= sent - rate * flush - 1
    assert result['messages']['/counter'] == len(values)


@pytest.mark.parametrize('qos', [LOSSLESS, QOS], ids=['lock-step output', 'real-time output'])
def test_a_recorder_held_off_the_cpu_loses_nothing_of_a_lock_step_output(tmp_path, qos):
    # The recorder's process stopped (SIGSTOP) for 1.5 s while 3 000 messages are sent,
    # as a loaded machine can hold it off the CPU. A lock-step output's writer (keep-all)
    # holds every sample until the recorder has acknowledged it, and waits while its history
    # is full: the file has every message, in order. A real-time output (keep-last 1000)
    # never waits: what the recorder did not acknowledge in time is gone (doc/recording.md),
    # which also shows that the pause took hold.
    domain = new_domain_id()
    path = tmp_path / 'paused.mcap'
    ros = InProcess(domain)
    counter = ros.add(Counter(ros.context, qos))
    ros.start()
    recorder = node_process('mcap_recorder', '-p', f'output:={path}',
                            '-p', "topics:=['/counter']", domain_id=domain)
    try:
        deadline = time.monotonic() + 30
        while counter.pub.get_subscription_count() < 1:
            assert time.monotonic() < deadline, 'recorder not discovered'
            time.sleep(0.02)
        time.sleep(0.5)                         # the recorder has matched this writer too
        for i in range(3000):
            if i == 500:
                recorder.send_signal(signal.SIGSTOP)
                resume = time.monotonic() + 1.5
            if i >= 500 and recorder.returncode is None and time.monotonic() > resume:
                recorder.send_signal(signal.SIGCONT)
                resume = float('inf')
            counter.send()
            time.sleep(0.0005)
        recorder.send_signal(signal.SIGCONT)
        assert counter.pub.wait_for_all_acked(Duration(seconds=30))
        recorder.send_signal(signal.SIGINT)
        out = recorder.communicate(timeout=30)[0].decode()
    finally:
        recorder.send_signal(signal.SIGCONT)
        ros.close()
    assert recorder.returncode == 0, out
    values = read_counter(path)
    if qos is LOSSLESS:
        assert values == [float(i) for i in range(3000)]
    else:
        assert len(values) < 3000 and values == sorted(set(values)), len(values)


def test_the_recorder_takes_what_the_executor_has_not_handed_over(tmp_path):
    # stopped, the recorder writes every message its readers hold, dispatched or not
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter as P
    from adaptive_ros.nodes.mcap_recorder import McapRecorder
    path = tmp_path / 'left.mcap'
    ros = InProcess(None)
    counter = Counter(ros.context)
    recorder = McapRecorder(context=ros.context, parameter_overrides=[
        P('output', value=str(path)), P('topics', value=['/counter'])])
    executor = SingleThreadedExecutor(context=ros.context)
    for node in (counter, recorder):
        executor.add_node(node)
    try:
        deadline = time.monotonic() + 30
        while recorder.counts.get('/counter', 0) < 1:
            assert time.monotonic() < deadline, 'nothing recorded'
            if '/counter' in recorder.counts:
                counter.send()
            executor.spin_once(timeout_sec=0.05)
        first = counter.sent
        for _ in range(10):
            counter.send()
        assert counter.pub.wait_for_all_acked(Duration(seconds=10))   # in the reader's history
        held = counter.sent - recorder.counts['/counter']          # 10 and any in flight
        assert held >= 10 and recorder.take_left() == held
        assert recorder.counts['/counter'] == counter.sent
        assert recorder.take_left() == 0
    finally:
        for node in (counter, recorder):
            executor.remove_node(node)
        recorder.destroy_node()
        counter.destroy_node()
        executor.shutdown()
        ros.close()
    values = read_counter(path)
    assert values[-10:] == [float(i) for i in range(first, first + 10)]
    assert len(values) == counter.sent


# ----------------------------------------------------------------------------- replay
class Listener(Node):
    def __init__(self, context):
        super().__init__('listener', context=context,
                         parameter_overrides=[Parameter('use_sim_time', value=True)])
        self.raw = []
        self.clock = []
        keep_all = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                              reliability=ReliabilityPolicy.RELIABLE)
        self.sub = self.create_subscription(JointState, T.JOINT_STATES, self.on_state, keep_all,
                                            raw=True)
        self.clock_sub = self.create_subscription(
            Clock, '/clock', lambda m: self.clock.append(to_ns(m.clock)), keep_all)
        self.resume = self.create_client(Trigger, '/mcap_replayer/resume')

    def matched(self) -> bool:
        return self.sub.get_publisher_count() >= 1 and self.clock_sub.get_publisher_count() >= 1

    def on_state(self, data):
        self.raw.append(bytes(data))


def test_replay_delivers_the_same_bytes_in_order_and_the_recorded_clock(recorded):
    out, _ = recorded
    domain = new_domain_id()
    ros = InProcess(domain)
    listener = ros.add(Listener(ros.context))
    ros.start()
    try:
        replayer = node_process('mcap_replayer', '-p', f"input:={out / 'run.mcap'}",
                                '-p', f"topics:=['{T.JOINT_STATES}']", '-p', 'rate:=0.0',
                                '-p', 'publish_clock:=true', '-p', 'wait_for_subscribers:=1',
                                '-p', 'start_paused:=true', domain_id=domain)
        # both sides matched before the first message: the replayer's writers have matched
        # this reader (wait_for_subscribers), and this reader the writers (resumed only now)
        deadline = time.monotonic() + 30
        while not (listener.matched() and listener.resume.service_is_ready()):
            assert time.monotonic() < deadline and replayer.poll() is None, 'replayer not matched'
            time.sleep(0.01)
        time.sleep(0.2)     # a replay at rate 0 that ignored start_paused would be here by now
        assert listener.raw == [] and listener.clock == []
        assert call_service(listener.resume, Trigger.Request()).success
        text = replayer.communicate(timeout=120)[0].decode()
        assert replayer.returncode == 0, text
        deadline = time.monotonic() + 10
        with open(out / 'run.mcap', 'rb') as fh:
            expected = [(m.log_time, bytes(m.data)) for _, _, m in
                        make_reader(fh).iter_messages(topics=[T.JOINT_STATES],
                                                      log_time_order=True)]
        log_times = sorted({t for t, _ in expected})
        while (len(listener.raw) < len(expected) or len(listener.clock) < len(log_times) + 1
               or listener.get_clock().now().nanoseconds != log_times[-1]) \
                and time.monotonic() < deadline:
            time.sleep(0.05)
        listener.final_now = listener.get_clock().now().nanoseconds
    finally:
        ros.close()
    assert listener.raw == [data for _, data in expected]
    # /clock carried the recorded log times, in order (the last once more at the end, for
    # best-effort time sources), for a node on simulated time.
    assert listener.clock == log_times + [log_times[-1]]
    # the listener runs on simulated time: its clock stands at the last recorded time.
    assert listener.final_now == log_times[-1]


def test_recover_cli_on_a_truncated_file(recorded, tmp_path):
    from adaptive_ros.tools import recover as recover_cli
    data = (recorded[0] / 'run.mcap').read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[: len(data) // 2])
    assert recover_cli.main([str(cut), str(tmp_path / 'fixed.mcap')]) == 0
    with open(tmp_path / 'fixed.mcap', 'rb') as fh:
        summary = make_reader(fh).get_summary()

    # every message of the readable half, byte for byte: on each topic the first ones recorded
    def raw(path):
        with open(path, 'rb') as fh:
            return [(c.topic, m.sequence, m.log_time, m.data)
                    for _, c, m in make_reader(fh).iter_messages(log_time_order=False)]
    recovered, original = raw(tmp_path / 'fixed.mcap'), raw(recorded[0] / 'run.mcap')
    assert summary.statistics.message_count == len(recovered) == flushed_messages(cut) > 0
    assert len(recovered) < len(original)
    for topic in {t for t, *_ in recovered}:
        got = sorted(r for r in recovered if r[0] == topic)
        assert got == sorted(r for r in original if r[0] == topic)[:len(got)]
        assert [r[1] for r in got] == list(range(len(got)))
    with open(recorded[0] / 'run.mcap', 'rb') as fh:
        recorded_channels = make_reader(fh).get_summary().channels.values()
        channels = {c.topic: dict(c.metadata) for c in recorded_channels}
    assert {c.topic: dict(c.metadata) for c in summary.channels.values()} == channels
    assert read_metadata(str(tmp_path / 'fixed.mcap'))['adaptive_ros'] == \
        read_metadata(str(recorded[0] / 'run.mcap'))['adaptive_ros']


def test_gate_topics_wait_for_the_ready_topics(tmp_path):
    # The simulator's start rests on this: no joint_states subscriber before the rest.
    domain = new_domain_id()
    ros = InProcess(domain)
    node = ros.add(Node('gated_publisher', context=ros.context))
    gate = node.create_publisher(JointState, '/gate', QOS)
    other = node.create_publisher(JointState, '/other', QOS)
    ros.start()
    recorder = node_process('mcap_recorder', '-p', f'output:={tmp_path / "gate.mcap"}',
                            '-p', "topics:=['/gate', '/ready', '/other']",
                            '-p', "ready_topics:=['/ready']", '-p', "gate_topics:=['/gate']",
                            domain_id=domain)
    try:
        deadline = time.monotonic() + 30
        while other.get_subscription_count() < 1:      # the recorder is up and discovering
            assert time.monotonic() < deadline, 'recorder not discovered'
            time.sleep(0.02)
        time.sleep(1.0)                                # ten of its discovery periods
        assert gate.get_subscription_count() == 0
        ready = node.create_publisher(JointState, '/ready', QOS)
        deadline = time.monotonic() + 30
        while gate.get_subscription_count() < 1:
            assert time.monotonic() < deadline, 'gate topic never subscribed'
            time.sleep(0.02)
        assert ready.get_subscription_count() == 1
    finally:
        recorder.send_signal(signal.SIGINT)
        out = recorder.communicate(timeout=20)[0].decode()
        ros.close()
    assert recorder.returncode == 0, out
    assert out.index('every ready topic matched') < out.index('recording /gate')
