"""
The lock-step hand-shake in one process.

The reference sent one tick ahead, and the controller's and reference generator's clocks on
simulated time without use_sim_time.
"""

import time

from builtin_interfaces.msg import Time
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from adaptive_ros.config import load_experiment
from adaptive_ros.nodes.adaptive_controller import AdaptiveControllerNode
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.nodes.common import to_stamp
from adaptive_ros.nodes.plant_simulator import PlantSimulator
from adaptive_ros.nodes.reference_generator import ReferenceGenerator
from conftest import CONFIG
from ros_helpers import init_in_process
from ros_helpers import one_link_sample

CFG = f'{CONFIG}/flexible_joint.yaml'
RECORD = f'{CONFIG}/record.yaml'
DT = load_experiment(CFG).sample_period_ns


@pytest.fixture
def context(request):
    """Return a context of its own with the example's file, and config/record.yaml if marked."""
    files = ['--params-file', CFG]
    if request.node.get_closest_marker('recorded'):
        files += ['--params-file', RECORD]
    ctx = rclpy.Context()
    init_in_process(ctx, ['--ros-args', *files])
    yield ctx
    rclpy.try_shutdown(context=ctx)


@pytest.fixture
def generator(context):
    node = ReferenceGenerator(context=context)
    node.sent = []
    node.pub.publish = lambda data: node.sent.append(sample(data))
    yield node
    node.destroy_node()


def sample(data: bytes):
    """(stamp, values) of a published reference, read back by rclpy."""
    msg = deserialize_message(data, JointState)
    return to_ns(msg.header.stamp), list(msg.position)


def tick(node, t_ns):
    node.sent.clear()
    node.on_clock(serialize_message(Clock(clock=to_stamp(t_ns))))
    return [t for t, _ in node.sent]


def test_each_tick_sends_the_next_sample(generator):
    assert tick(generator, 0) == [0, DT]                  # the first tick: its own and the next
    for k in range(1, 50):
        assert tick(generator, k * DT) == [(k + 1) * DT]
        t, values = generator.sent[0]
        assert values == generator.reference.sample(t * 1e-9).tolist()


@pytest.mark.parametrize('case, ticks, expected', [
    ('a lost tick', [0, DT, 3 * DT], [3 * DT, 4 * DT]),
    ('a retried tick', [0, DT, DT], [DT, 2 * DT]),
    ('a clock that jumped back', [0, DT, 2 * DT, 0], [0, DT]),
])
def test_an_unannounced_tick_gets_its_own_sample_first(generator, case, ticks, expected):
    for t in ticks:
        sent = tick(generator, t)
    assert sent == expected, case


def test_generator_clock_follows_the_ticks(generator):
    for t in (0, 7 * DT, 3 * DT):
        tick(generator, t)
        assert generator.get_clock().now().nanoseconds == t
    generator.on_clock(serialize_message(Clock(clock=Time(sec=-1))))
    assert generator.get_clock().now().nanoseconds == 3 * DT     # a tick before 0: left
    assert generator.get_clock().ros_time_is_active
    assert not generator.get_parameter('use_sim_time').value


def test_controller_clock_follows_the_state_stamps(context):
    node = AdaptiveControllerNode(context=context)
    try:
        node.pub_command.publish = node.pub_forward.publish = node.pub_state.publish = \
            lambda msg: None
        for k in (0, 5, 2):
            msg = JointState(name=['link', 'motor'], position=[0.0, 0.0], velocity=[0.0, 0.0])
            msg.header.stamp = to_stamp(k * DT)
            node.on_state(serialize_message(msg))
            assert node.get_clock().now().nanoseconds == k * DT
        msg.header.stamp.sec = -3                # a bad stamp: answered, the clock stays
        node.on_state(serialize_message(msg))
        assert node.get_clock().now().nanoseconds == 2 * DT
    finally:
        node.destroy_node()


def test_without_preview_each_tick_sends_its_own_sample():
    ctx = rclpy.Context()
    init_in_process(ctx, ['--ros-args', '--params-file', CFG, '-p', 'preview:=false'])
    node = ReferenceGenerator(context=ctx)
    try:
        node.sent = []
        node.pub.publish = lambda data: node.sent.append(sample(data))
        for k in (0, 1, 2, 2, 5):
            assert tick(node, k * DT) == [k * DT]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_unreadable_bytes_are_logged_and_change_nothing(context, generator):
    # Bytes that are not a message, at each node's raw subscriptions.
    garbage = [b'', b'\x00\x01\x00\x00\x01', b'\x01\x02\x03']     # short; not CDR at all
    assert tick(generator, 0) == [0, DT]
    for data in garbage:
        generator.sent.clear()
        generator.on_clock(data)
        assert generator.sent == [] and generator.ahead_ns == DT
    sim = PlantSimulator(context=context)
    controller = AdaptiveControllerNode(context=context)
    try:
        sent = []
        sim.pub_states.publish = sim.pub_clock.publish = sent.append
        controller.pub_command.publish = controller.pub_forward.publish = \
            controller.pub_state.publish = sent.append
        u, k = sim.u.copy(), sim.k
        for data in garbage:
            sim.on_command(data)
            controller.on_state(data)
            controller.on_reference(data)
        assert sent == [] and sim.k == k and (sim.u == u).all()
        assert controller.counts['rejected'] == 2 * len(garbage)
        assert controller.counts['answered'] == 0
    finally:
        sim.destroy_node()
        controller.destroy_node()


@pytest.mark.recorded
def test_clock_is_followed_only_once_the_reference_subscribers_are_matched(context):
    # The simulator's first tick waits for its /clock subscribers, so a generator that
    # subscribes to /clock only once min_subscribers (2 with config/record.yaml: the controller
    # and the recorder) reference readers are matched on its own side sends its first samples
    # to all.
    node = ReferenceGenerator(context=context)
    probe = rclpy.create_node('probe', context=context)
    executor = SingleThreadedExecutor(context=context)
    for n in (node, probe):
        executor.add_node(n)
    clock = probe.create_publisher(Clock, '/clock', QOS)

    def spin(seconds, until=lambda: False):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and not until():
            executor.spin_once(timeout_sec=0.01)

    try:
        assert node.get_parameter('min_subscribers').value == 2
        readers = []
        for matched in (0, 1):
            spin(0.5)
            assert node.pub.get_subscription_count() == matched
            assert node.sub_clock is None and clock.get_subscription_count() == 0, matched
            readers.append(probe.create_subscription(JointState, 'reference', lambda m: None,
                                                     QOS))
        spin(10.0, until=lambda: clock.get_subscription_count() == 1)
        assert node.sub_clock is not None and clock.get_subscription_count() == 1
        assert node.pub.get_subscription_count() == 2
    finally:
        executor.shutdown()
        probe.destroy_node()
        node.destroy_node()


def test_a_state_is_answered_only_once_each_output_has_its_subscribers():
    # With config/record.yaml the lock-step controller waits for the simulator's and the
    # recorder's readers of effort_command (2) and the recorder's of its other outputs (1
    # each); the simulator repeats its first sample meanwhile, and the answer then reaches
    # them all.
    ctx = rclpy.Context()
    init_in_process(ctx, ['--ros-args', '--params-file', f'{CONFIG}/one_link.yaml',
                          '--params-file', RECORD])
    node = AdaptiveControllerNode(context=ctx)
    probe = rclpy.create_node('probe', context=ctx)
    dt = node.get_parameter('sample_period_ns').value
    sent = []
    node.pub_command.publish = lambda data: sent.append(sample(data)[0])
    node.pub_forward.publish = node.pub_state.publish = lambda data: None
    outputs = [(JointState, 'effort_command'), (Float64MultiArray, 'effort_controller/commands'),
               (JointState, 'adaptive_controller/state'), (JointState, 'effort_command')]

    def answer(k):
        ref, js = one_link_sample(k * dt, 0.1)
        node.on_reference(serialize_message(ref))
        node.on_state(serialize_message(js))

    def matched():
        return [pub.get_subscription_count() for pub in
                (node.pub_command, node.pub_forward, node.pub_state)]

    try:
        readers = []
        for k, (cls, topic) in enumerate(outputs):
            time.sleep(0.2)
            answer(k)
            assert sent == [], (topic, matched())     # left to the simulator's retry
            readers.append(probe.create_subscription(cls, topic, lambda m: None, QOS))
        deadline = time.monotonic() + 10.0
        while matched() != [2, 1, 1] and time.monotonic() < deadline:
            time.sleep(0.01)
        answer(len(outputs))
        assert sent == [len(outputs) * dt] and node.counts['answered'] == 1, matched()
    finally:
        probe.destroy_node()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
