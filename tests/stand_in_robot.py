"""
A stand-in robot in a process of its own: its physics on its own wall clock.

Written apart from the package (no import of it): the textbook equations of the one-link
arm under gravity and of the two-link arm in a vertical plane, or a UR5 from its URDF by
Pinocchio's articulated-body algorithm (the package's plant is MuJoCo's), stepped by RK4 once per
period of a 1 kHz loop that keeps time whatever its controller does, as a ros2_control
hardware loop does. Each period it applies the latest std_msgs/Float64MultiArray from
``effort_controller/commands`` (as forward_command_controller does: the last one held when
none came; the joints braked until the first), integrates one period and publishes
``joint_states`` stamped with its ROS time (epoch), in its own joint order with an extra
joint, as joint_state_broadcaster does. A period woken late is integrated all the same
(the physics does not wait) and counted as missed.

    python tests/stand_in_robot.py {one_link,two_link,ur5} --duration S --output LOG.json
        [--priority N]     every thread of the process at SCHED_FIFO priority N
        [--joints A,B]     the joints' names (a robot's own: the model's by default)
        [--description F]  the UR5's URDF

The UR5 lists its joints (in joint_states and in the commands it takes) in an order of its
own, not the description's, as a joint_state_broadcaster and a controller's joints list may.

A line ``event EPOCH_NS`` on its standard input schedules the example's parameter change
(one-link: m 1 -> 0.8; two-link: a 0.5 kg payload at the tip; UR5: 1 kg at the tool
flange) for the first period stamped at or after that time, so that it falls at the same
point of the trajectory in every run.

It prints ``first command`` and ``first reference`` when each first arrived and whether the
priority was applied, and at the end writes LOG.json: per state published its stamp, q, q',
the effort applied over the period before it and whether that was a new command; the
reference samples; per command, the time since the latest state was published (the
command's latency if it answers that state, less if it answers an older one: the controller
reports how old the states it answered were); the stamp of the event's period; the
publishes that took over 5 ms (stamp, ns).
"""

import argparse
import gc
import json
import math
import os
import sys
import threading
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

PERIOD_NS = 1_000_000
QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


class OneLink:
    """m l^2 q'' + d q' + m g l cos(q + phi) = u (phi = pi/6); m: 1 -> 0.8 at the event."""

    joints = ('link',)
    q0 = [0.0]

    def __init__(self):
        self.m = 1.0

    def event(self):
        self.m = 0.8

    def accel(self, q, qd, u):
        m, l, d, g = self.m, 1.0, 1.0, 9.8
        return [(u[0] - d * qd[0] - m * g * l * math.cos(q[0] + math.pi / 6)) / (m * l * l)]


class TwoLink:
    """Links of 1 m and 1 kg, centres at mid-length, friction 0.5; a tip payload at the event."""

    joints = ('shoulder', 'elbow')
    q0 = [-1.0, 1.0]

    def __init__(self):
        self.payload = 0.0

    def event(self):
        self.payload = 0.5

    def accel(self, q, qd, u):
        m1 = m2 = l1 = l2 = 1.0
        lc1 = lc2 = 0.5
        i1 = i2 = 1.0 / 12.0
        g, fv = 9.81, 0.5
        mp = self.payload
        # link 2 with the payload: its mass, centre and inertia about that centre
        m2p = m2 + mp
        lc2p = (m2 * lc2 + mp * l2) / m2p
        i2p = i2 + m2 * (lc2 - lc2p) ** 2 + mp * (l2 - lc2p) ** 2
        c2, s2 = math.cos(q[1]), math.sin(q[1])
        m11 = m1 * lc1 ** 2 + m2p * (l1 ** 2 + lc2p ** 2 + 2 * l1 * lc2p * c2) + i1 + i2p
        m12 = m2p * (lc2p ** 2 + l1 * lc2p * c2) + i2p
        m22 = m2p * lc2p ** 2 + i2p
        h = m2p * l1 * lc2p * s2
        g2 = m2p * lc2p * g * math.cos(q[0] + q[1])
        g1 = (m1 * lc1 + m2p * l1) * g * math.cos(q[0]) + g2
        b1 = u[0] + h * (2 * qd[0] * qd[1] + qd[1] ** 2) - g1 - fv * qd[0]
        b2 = u[1] - h * qd[0] ** 2 - g2 - fv * qd[1]
        det = m11 * m22 - m12 * m12
        return [(m22 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det]


class UR5:
    """A UR5 from its URDF, q'' by Pinocchio's ABA; a 1 kg point mass at tool0 at the event."""

    #: the robot's own order of the description's joints
    joints = ('wrist_1_joint', 'shoulder_pan_joint', 'wrist_3_joint', 'elbow_joint',
              'shoulder_lift_joint', 'wrist_2_joint')
    start = {'shoulder_pan_joint': 0.0, 'shoulder_lift_joint': -1.2, 'elbow_joint': 1.2,
             'wrist_1_joint': -1.5, 'wrist_2_joint': -1.5, 'wrist_3_joint': 0.0}

    def __init__(self, description):
        import numpy as np
        import pinocchio as pin
        self.np, self.pin = np, pin
        self.model = pin.buildModelFromUrdf(description)
        self.data = self.model.createData()
        names = list(self.model.names)[1:]
        self.index = [names.index(j) for j in self.joints]     # robot order -> model order
        self.q0 = [self.start[j] for j in self.joints]

    def event(self):
        tool = self.model.frames[self.model.getFrameId('tool0')]
        self.model.inertias[tool.parentJoint] += tool.placement.act(
            self.pin.Inertia(1.0, self.np.zeros(3), self.np.zeros((3, 3))))

    def accel(self, q, qd, u):
        np, idx = self.np, self.index
        Q, V, U = (np.zeros(len(idx)) for _ in range(3))
        Q[idx], V[idx], U[idx] = q, qd, u
        a = self.pin.aba(self.model, self.data, Q, V, U)
        return a[idx].tolist()


def rk4(model, q, qd, u, dt):
    """One RK4 step of q'' = accel(q, q', u) over dt, u held."""
    def f(x):
        n = len(q)
        return x[n:] + model.accel(x[:n], x[n:], u)
    x = q + qd
    k1 = f(x)
    k2 = f([a + dt / 2 * b for a, b in zip(x, k1)])
    k3 = f([a + dt / 2 * b for a, b in zip(x, k2)])
    k4 = f([a + dt * b for a, b in zip(x, k3)])
    x = [a + dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]
    return x[:len(q)], x[len(q):]


class StandInRobot(Node):
    """The hardware loop, its joint_state_broadcaster and its forward_command_controller."""

    def __init__(self, model, duration: float):
        super().__init__('stand_in_robot')
        self.model = model
        self.q, self.qd = list(model.q0), [0.0] * len(model.q0)
        self.command = None                  # the latest command, held
        self.new_command = False
        self.lock = threading.Lock()         # the command's pair, read and cleared as one
        self.first_command_k = None
        self.periods = int(round(duration * 1e9 / PERIOD_NS))
        self.event_ns = None                 # from standard input
        self.log = {'stamp': [], 'q': [], 'qd': [], 'u': [], 'new': [], 'missed': 0,
                    'reference': [], 'latency_ms': [], 'joints': list(model.joints),
                    'take_errors': [], 'event_stamp': None, 'slow_publish': []}
        self.pub = self.create_publisher(JointState, 'joint_states', QOS)
        self.create_subscription(Float64MultiArray, 'effort_controller/commands',
                                 self.on_command, QOS)
        self.create_subscription(JointState, 'reference', self.on_reference, QOS)
        self.last_sent = (None, None)           # stamp and wall time of the latest state
        self.done = threading.Event()

    def on_command(self, msg):
        if len(msg.data) == len(self.model.joints):
            with self.lock:
                self.command, self.new_command = list(msg.data), True
            stamp, sent = self.last_sent
            if stamp is not None:    # the latency if it answers the latest state
                self.log['latency_ms'].append((time.monotonic_ns() - sent) * 1e-6)

    def read_events(self, stream):
        """Take ``event EPOCH_NS`` lines: the parameter change at that time."""
        for line in stream:
            word, _, value = line.partition(' ')
            if word == 'event':
                self.event_ns = int(value)

    def on_reference(self, msg):
        stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        if not self.log['reference']:
            print('first reference', flush=True)
        self.log['reference'].append([stamp, list(msg.position)])

    def loop(self, priority: int = 0):
        """Step the physics once per wall-clock period; publish each period's state."""
        if priority:
            # every thread, as a hardware loop's process runs: with the executor's thread
            # (or the DDS layer's) left behind, this one waits on the interpreter lock that
            # a preempted thread holds, and a loaded machine stalls the loop all the same
            try:
                for tid in os.listdir('/proc/self/task'):
                    os.sched_setscheduler(int(tid), os.SCHED_FIFO, os.sched_param(priority))
                print(f'priority {priority} applied', flush=True)
            except OSError as exc:
                print(f'priority {priority} not applied: {exc}', flush=True)
        t0 = time.monotonic_ns()
        epoch0 = time.time_ns()
        k = 0
        while k < self.periods and rclpy.ok():
            target = (time.monotonic_ns() - t0) // PERIOD_NS
            if target <= k:
                time.sleep(max(0, t0 + (k + 1) * PERIOD_NS - time.monotonic_ns()) * 1e-9)
                continue
            self.log['missed'] += int(target - k - 1)
            fresh, applied = False, None
            while k < target:                # late periods: the physics runs on regardless
                # read once: a command arriving now (the executor's thread) is the next period's
                with self.lock:
                    u, new = self.command, self.new_command
                    self.new_command = False
                fresh |= new
                if u is not None:
                    if self.first_command_k is None:
                        self.first_command_k = k
                        print('first command', flush=True)
                    if self.event_ns is not None and self.log['event_stamp'] is None and \
                            epoch0 + (k + 1) * PERIOD_NS >= self.event_ns:
                        self.model.event()
                        self.log['event_stamp'] = epoch0 + (k + 1) * PERIOD_NS
                    self.q, self.qd = rk4(self.model, self.q, self.qd, u, PERIOD_NS * 1e-9)
                applied = u
                k += 1
            stamp = epoch0 + k * PERIOD_NS
            msg = JointState(name=['gripper', *self.model.joints],
                             position=[0.0, *self.q], velocity=[0.0, *self.qd],
                             effort=[0.0, *(applied or [0.0] * len(self.q))])
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
            self.last_sent = (stamp, time.monotonic_ns())
            before = time.monotonic_ns()
            self.pub.publish(msg)
            took = time.monotonic_ns() - before
            if took > 5 * PERIOD_NS:      # the DDS layer held the loop up (seen: 333 ms)
                self.log['slow_publish'].append([stamp, took])
            self.log['stamp'].append(stamp)
            self.log['q'].append(list(self.q))
            self.log['qd'].append(list(self.qd))
            self.log['u'].append(applied)          # what moved the arm to this state
            self.log['new'].append(fresh)
        self.done.set()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('model', choices=('one_link', 'two_link', 'ur5'))
    parser.add_argument('--duration', type=float, required=True)
    parser.add_argument('--output', required=True)
    parser.add_argument('--priority', type=int, default=0,
                        help='SCHED_FIFO priority of every thread of the process')
    parser.add_argument('--joints', help="the joints' names, comma-separated (the model's "
                        'own if not given)')
    parser.add_argument('--description', help="the UR5's URDF")
    args, ros_args = parser.parse_known_args(argv)
    # the loop thread gets the interpreter within 0.2 ms of asking (5 ms by default: periods
    # missed while the executor's thread runs callbacks)
    sys.setswitchinterval(2e-4)
    # the log grows by some ten containers a period: the collector's full passes over it
    # stood the loop still for 14-26 ms (a hardware loop allocates nothing); this process
    # makes no cycles that outlive it
    gc.disable()
    rclpy.init(args=ros_args)
    model = {'one_link': OneLink, 'two_link': TwoLink,
             'ur5': lambda: UR5(args.description)}[args.model]()
    if args.joints:
        names = tuple(args.joints.split(','))
        assert len(names) == len(model.joints), f'{len(model.joints)} joint names'
        model.joints = names
    node = StandInRobot(model, args.duration)
    threading.Thread(target=node.read_events, args=(sys.stdin,), daemon=True).start()
    # rclpy's events executor: the single-threaded one took a whole core for the 2 kHz of
    # commands and reference samples, and at SCHED_FIFO the kernel's RT throttling then
    # stopped the process for up to 47 ms at a time
    executor = EventsExecutor()
    executor.add_node(node)
    thread = threading.Thread(target=node.loop, args=(args.priority,), daemon=True)
    thread.start()
    try:
        while not node.done.is_set():
            try:
                executor.spin_once(timeout_sec=0.05)
            except RuntimeError as exc:   # a failed take under load (rclpy#848): that message
                node.log['take_errors'].append(str(exc))              # is lost, nothing more
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        thread.join(2)
        with open(args.output, 'w', encoding='utf-8') as fh:
            json.dump(node.log, fh)
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
