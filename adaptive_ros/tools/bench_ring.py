"""A bare rclpy lock-step ring of three processes: the benchmark's baseline.

The same message types, QoS, executor and hand-shake as plant_simulator,
reference_generator and adaptive_controller, and no control math, no model.
Run one process per role: ``python -m adaptive_ros.tools.bench_ring sim|ref|ctl [STEPS]
[PRIORITY]`` (PRIORITY: SCHED_FIFO, as the nodes' thread_priority).
"""

from __future__ import annotations

import json
import os
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from adaptive_ros.nodes.common import QOS, make_executor, set_thread_priority, to_ns, to_stamp

DT_NS = 100_000


class Sim(Node):
    def __init__(self, steps):
        super().__init__('ring_sim')
        self.steps, self.k, self.t0 = steps, 0, None
        self.done = False
        self.clock = self.create_publisher(Clock, '/clock', QOS)
        self.js = self.create_publisher(JointState, 'joint_states', QOS)
        self.sub = self.create_subscription(JointState, 'effort_command', self.on_command, QOS)
        self.msg = JointState(name=['link', 'motor'])
        self.timer = self.create_timer(0.01, self.maybe_start)

    def maybe_start(self):
        if self.t0 is None and self.js.get_subscription_count() >= 1 and \
                self.clock.get_subscription_count() >= 1 and self.sub.get_publisher_count() >= 1:
            self.t0 = time.monotonic()
            self.timer.cancel()
            self.publish()

    def publish(self):
        stamp = to_stamp(self.k * DT_NS)
        self.clock.publish(Clock(clock=stamp))
        self.msg.header.stamp = stamp
        self.msg.position = [0.0, 0.0]
        self.msg.velocity = [0.0, 0.0]
        self.msg.effort = [0.0, 0.0]
        self.js.publish(self.msg)

    def on_command(self, msg):
        if to_ns(msg.header.stamp) != self.k * DT_NS or self.done:
            return
        if self.k >= self.steps:
            seconds = time.monotonic() - self.t0
            print(f'loop: {json.dumps({"steps": self.k, "seconds": seconds})}', flush=True)
            self.done = True
            return
        self.k += 1
        self.publish()


class Ref(Node):
    """As reference_generator: the next tick's sample on each tick (its own if unannounced)."""

    def __init__(self):
        super().__init__('ring_ref')
        self.pub = self.create_publisher(JointState, 'reference', QOS)
        self.create_subscription(Clock, '/clock', self.on_clock, QOS)
        self.msg = JointState(name=['r_d', 'r_d_1', 'r_d_2', 'r_d_3', 'r_d_4'])
        self.ahead = None

    def on_clock(self, msg):
        t = to_ns(msg.clock)
        if t != self.ahead:
            self.publish(t)
        self.ahead = t + DT_NS
        self.publish(self.ahead)

    def publish(self, t_ns):
        self.msg.header.stamp = to_stamp(t_ns)
        self.msg.position = [0.0] * 5
        self.pub.publish(self.msg)


class Ctl(Node):
    def __init__(self):
        super().__init__('ring_ctl')
        self.cmd = self.create_publisher(JointState, 'effort_command', QOS)
        self.fwd = self.create_publisher(Float64MultiArray, 'effort_controller/commands', QOS)
        self.state = self.create_publisher(JointState, '~/state', QOS)
        self.create_subscription(JointState, 'joint_states', self.on_state, QOS)
        self.create_subscription(JointState, 'reference', self.on_reference, QOS)
        self.refs, self.pending = set(), {}

    def on_reference(self, msg):
        t = to_ns(msg.header.stamp)
        self.refs.add(t)
        if t in self.pending:
            self.answer(self.pending.pop(t))

    def on_state(self, msg):
        t = to_ns(msg.header.stamp)
        if t in self.refs:
            self.answer(msg)
        else:
            self.pending[t] = msg

    def answer(self, msg):
        out = JointState(name=['motor'], effort=[0.0])
        out.header.stamp = msg.header.stamp
        self.cmd.publish(out)
        self.fwd.publish(Float64MultiArray(data=[0.0]))
        state = JointState(name=[f's{i}' for i in range(50)], position=[0.0] * 50)
        state.header.stamp = msg.header.stamp
        self.state.publish(state)


def timer_floor(seconds: float, priority: int, period: float = 0.001) -> dict:
    """The machine's own floor for item 4: a bare Python loop sleeping to 1 kHz deadlines."""
    if priority > 0:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    missed, worst = 0, 0.0
    last = time.monotonic()
    deadline = last + period
    for _ in range(int(round(seconds / period))):
        wait = deadline - time.monotonic()
        if wait > 0.0:
            time.sleep(wait)
        now = time.monotonic()
        gap, last = now - last, now
        worst = max(worst, gap)
        missed += gap > 1.5 * period
        deadline += period
    return {'periods': int(round(seconds / period)), 'missed_periods': missed,
            'max_period_ms': worst * 1e3}


def main(argv=None) -> int:
    argv = sys.argv if argv is None else argv
    role = argv[1]
    if role == 'timer':
        print(f'timer: {json.dumps(timer_floor(float(argv[2]), int(argv[3])))}', flush=True)
        return 0
    rclpy.init(args=argv)
    node = Sim(int(argv[2])) if role == 'sim' else Ref() if role == 'ref' else Ctl()
    executor = make_executor()
    executor.add_node(node)
    set_thread_priority(node, int(argv[3]) if len(argv) > 3 else 0)
    try:
        while rclpy.ok() and not getattr(node, 'done', False):
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
