"""
The simulator swapped for a robot driver: the unchanged controller drives a stand-in.

The stand-in is written here, independent of the package's plant code: it
publishes joint_states the way ros2_control's joint_state_broadcaster does (its
own joint order, an extra joint) and takes effort_controller/commands
(std_msgs/Float64MultiArray, as forward_command_controller does). The
controller runs in real-time mode, configured only by parameters and remaps.
"""

import math
import threading
import time

import numpy as np
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.nodes.common import to_stamp
from conftest import CONFIG
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_parameters
from ros_helpers import node_process

DT_NS = 100_000
STEPS = 10_000          # 1 s at 10 kHz, across the mass change at 0.5 s


class OneLinkRobot(Node):
    """q'' = -(d/ml^2) q' + u/(ml^2) - (g/l) cos(q + phi); m: 1 -> 0.8 at 0.5 s."""

    def __init__(self, context):
        super().__init__('stand_in_robot', context=context)
        self.q = self.qd = 0.0
        self.u = 0.0
        self.k = 0
        self.finished = threading.Event()
        self.states = {}
        self.references = {}
        self.pub_clock = self.create_publisher(Clock, '/clock', QOS)
        self.pub_js = self.create_publisher(JointState, '/robot/joint_states', QOS)
        self.sub_command = self.create_subscription(
            Float64MultiArray, '/robot/effort_controller/commands', self.on_command, QOS)
        self.sub_reference = self.create_subscription(JointState, '/reference',
                                                      self.on_reference, QOS)
        self.controller_states = {}
        self.sub_state = self.create_subscription(
            JointState, '/adaptive_controller/state',
            lambda msg: self.controller_states.setdefault(to_ns(msg.header.stamp), msg), QOS)
        self.running = False

    def on_reference(self, msg):
        t_ns = to_ns(msg.header.stamp)
        self.references[t_ns] = msg.position[0]
        if self.running and t_ns == self.k * DT_NS and t_ns not in self.states:
            self.publish_joints()

    def ready(self):
        return (self.pub_js.get_subscription_count() >= 1
                and self.pub_clock.get_subscription_count() >= 2
                and self.sub_command.get_publisher_count() >= 1
                and self.sub_reference.get_publisher_count() >= 1)

    def accel(self, q, qd, u, m):
        return -qd / m + u / m - 9.8 * math.cos(q + math.pi / 6)

    def integrate(self, u, dt):
        m = 1.0 if self.k * DT_NS < 500_000_000 else 0.8
        h = dt / 4
        for _ in range(4):
            a1 = self.accel(self.q, self.qd, u, m)
            q2, v2 = self.q + h / 2 * self.qd, self.qd + h / 2 * a1
            a2 = self.accel(q2, v2, u, m)
            q3, v3 = self.q + h / 2 * v2, self.qd + h / 2 * a2
            a3 = self.accel(q3, v3, u, m)
            q4, v4 = self.q + h * v3, self.qd + h * a3
            a4 = self.accel(q4, v4, u, m)
            self.q += h / 6 * (self.qd + 2 * v2 + 2 * v3 + v4)
            self.qd += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)

    def tick(self):
        """
        Publish /clock for t_k; the joint state follows once the reference of t_k is out.

        The reference generator follows this clock, as it would a simulator's; the
        controller is not told about any of this and answers each state with the latest
        reference it holds.
        """
        self.pub_clock.publish(Clock(clock=to_stamp(self.k * DT_NS)))

    def publish_joints(self):
        t_ns = self.k * DT_NS
        msg = JointState(name=['wrist', 'link'], position=[0.3, self.q], velocity=[0.0, self.qd],
                         effort=[0.0, self.u])
        msg.header.stamp = to_stamp(t_ns)
        self.states[t_ns] = self.q
        self.pub_js.publish(msg)

    def on_command(self, msg):
        if self.finished.is_set() or not self.running:
            return
        self.u = msg.data[0]
        self.integrate(self.u, DT_NS * 1e-9)
        self.k += 1
        if self.k > STEPS:
            self.finished.set()
            return
        self.tick()


def test_controller_drives_a_stand_in_robot_in_real_time_mode():
    domain = new_domain_id()
    params = ['--params-file', f'{CONFIG}/one_link.yaml', '-p', 'use_sim_time:=true']
    controller = node_process(
        'adaptive_controller', *params, '-p', 'mode:=real_time',
        '-r', 'joint_states:=/robot/joint_states',
        '-r', 'effort_controller/commands:=/robot/effort_controller/commands',
        domain_id=domain)
    # preview off: the controller answers with its latest reference, which is then the
    # tick's own (with the preview it would be the next tick's)
    reference = node_process('reference_generator', *params, '-p', 'preview:=false',
                             *node_parameters({'reference_generator': {'min_subscribers': 1}}),
                             domain_id=domain)
    ros = InProcess(domain)
    robot = ros.add(OneLinkRobot(ros.context))
    ros.start()
    try:
        deadline = time.monotonic() + 30
        while not robot.ready():
            assert time.monotonic() < deadline, 'controller and reference not discovered'
            time.sleep(0.02)
        # Hand-shake: sample 0 is repeated (time stands still, e = 0 so nothing adapts) until
        # the controller answers it with a reference, i.e. every connection is up.
        while 0 not in robot.controller_states:
            assert time.monotonic() < deadline, 'controller never answered with a reference'
            robot.tick()
            robot.publish_joints()
            time.sleep(0.01)
        robot.states.clear()
        robot.running = True
        robot.publish_joints()
        assert robot.finished.wait(240), f'stalled at k = {robot.k}'
        deadline = time.monotonic() + 10    # let the last references arrive
        while len(robot.references) < len(robot.states) and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        ros.close()
        for proc in (controller, reference):
            proc.send_signal(2)
        outputs = [proc.communicate(timeout=20)[0].decode() for proc in (controller, reference)]
    assert controller.returncode == 0, outputs[0]
    assert reference.returncode == 0, outputs[1]
    stamps = sorted(t for t in robot.states if t in robot.references)
    assert len(stamps) > 0.99 * STEPS
    e = np.array([robot.states[t] - robot.references[t] for t in stamps])
    assert np.abs(e).max() <= 5e-4
    # and the robot was really moved against gravity: it holds near the reference.
    assert abs(robot.q) < 0.01
