"""
The controller node with two joints (example D): joints and signals by name, limits per joint.

The node runs in this process on config/two_link.yaml; its publishers are captured. A state
lists the joints in an order of its own with a joint the controller does not read, the
reference lists its signals shuffled; the node answers in ``command_joints`` order, each
effort clipped to its own joint's limit, the Float64MultiArray carrying both, and the
numbers are what the core computes from the same sample.
"""

import numpy as np
import pytest
import rclpy
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from adaptive_ros.config import load_experiment
from adaptive_ros.nodes.adaptive_controller import AdaptiveControllerNode
from adaptive_ros.nodes.common import to_stamp
from conftest import CONFIG
from ros_helpers import init_in_process
from ros_helpers import node_parameters

FILE = f'{CONFIG}/two_link.yaml'
LIMITS = [5.0, 10.0]      # the shoulder's gravity torque at the start is above 5, the elbow's not


class Captured:
    def __init__(self, msg_type):
        self.msg_type, self.messages = msg_type, []

    def publish(self, data):
        self.messages.append(deserialize_message(data, self.msg_type))


@pytest.fixture(scope='module')
def node():
    context = rclpy.Context()
    # a second file: the experiment file's own section would win over a -p
    init_in_process(context, [
        '--ros-args', '--params-file', FILE, *node_parameters(
            {'adaptive_controller': {'effort_limit': LIMITS, 'watchdog_timeout': 0.0}})])
    node = AdaptiveControllerNode(context=context)
    node.captured = {'command': Captured(JointState), 'forward': Captured(Float64MultiArray)}
    node.pub_command.publish = node.captured['command'].publish
    node.pub_forward.publish = node.captured['forward'].publish
    node.pub_state.publish = lambda msg: None
    yield node
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def sample(t_ns, q, w, ref):
    """Return the reference and the state as the node receives them (bytes)."""
    names = ['q2_r_ddot', 'q1_r', 'q2_r', 'q1_r_dot', 'q1_r_ddot', 'q2_r_dot']
    order = ['q1_r', 'q1_r_dot', 'q1_r_ddot', 'q2_r', 'q2_r_dot', 'q2_r_ddot']
    r = JointState(name=names, position=[float(ref[order.index(n)]) for n in names])
    js = JointState(name=['elbow', 'gripper', 'shoulder'], position=[q[1], 0.7, q[0]],
                    velocity=[w[1], -3.0, w[0]])
    r.header.stamp = js.header.stamp = to_stamp(t_ns)
    return serialize_message(r), serialize_message(js)


def test_two_joints_by_name_with_a_limit_each(node):
    core = load_experiment(FILE).build()[2]          # a twin: the same file, unlimited
    ref = core_ref = np.array([-1.0, 0.0, 0.0, 1.0, 0.0, 0.0])     # the move's start
    answers = []
    for k, (q, w) in enumerate([([-1.0, 1.0], [0.0, 0.0]), ([-0.999, 1.002], [0.1, -0.2]),
                                ([-0.98, 0.95], [0.5, 0.4])]):
        t_ns = 1_000_000 * k
        data_ref, data_js = sample(t_ns, q, w, ref)
        node.on_reference(data_ref)
        node.on_state(data_js)
        x, F, w_bar = core.structure.evaluate(t_ns * 1e-9, np.array(q), np.array(w), core_ref)
        answers.append(core._gained(np.array(q), core.law.effort(F, w_bar)))
        core.law.advance(x, F, w_bar, 1e-3)
    commands = node.captured['command'].messages
    forwards = node.captured['forward'].messages
    assert len(commands) == len(forwards) == 3
    for cmd, fwd, u in zip(commands, forwards, answers):
        assert list(cmd.name) == ['shoulder', 'elbow']
        expected = np.clip(u, -np.array(LIMITS), LIMITS)
        assert list(cmd.effort) == list(expected) == list(fwd.data)
    # at the start the shoulder holds the arm against gravity beyond its limit; the elbow not
    assert abs(answers[0][0]) > LIMITS[0] and abs(answers[0][1]) < LIMITS[1]
    assert commands[0].effort[0] == np.sign(answers[0][0]) * LIMITS[0]


def test_command_joints_in_another_order_reorder_the_forward_command_only():
    # forward_command_controller takes its array in its own joints' order: the structure's
    # own names in another order reorder that array; effort_command keeps them by name, and
    # joints in another order read the same joints (by name)
    context = rclpy.Context()
    init_in_process(context, [
        '--ros-args', '--params-file', FILE, *node_parameters(
            {'adaptive_controller': {'effort_limit': LIMITS, 'watchdog_timeout': 0.0,
                                     'command_joints': ['elbow', 'shoulder'],
                                     'joints': ['elbow', 'shoulder']}})])
    node = AdaptiveControllerNode(context=context)
    try:
        captured = {'command': Captured(JointState), 'forward': Captured(Float64MultiArray)}
        node.pub_command.publish = captured['command'].publish
        node.pub_forward.publish = captured['forward'].publish
        node.pub_state.publish = lambda msg: None
        core = load_experiment(FILE).build()[2]
        ref = np.array([-1.0, 0.0, 0.0, 1.0, 0.0, 0.0])
        q, w = [-0.98, 0.95], [0.5, 0.4]
        data_ref, data_js = sample(0, q, w, ref)
        node.on_reference(data_ref)
        node.on_state(data_js)
        x, F, w_bar = core.structure.evaluate(0.0, np.array(q), np.array(w), ref)
        u = np.clip(core._gained(np.array(q), core.law.effort(F, w_bar)), -np.array(LIMITS),
                    LIMITS)
        cmd, = captured['command'].messages
        fwd, = captured['forward'].messages
        assert list(cmd.name) == ['shoulder', 'elbow'] and list(cmd.effort) == list(u)
        assert list(fwd.data) == [u[1], u[0]] and u[0] != u[1]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
