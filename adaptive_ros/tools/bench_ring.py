"""
A bare rclpy lock-step ring of three processes: the benchmark's baseline.

The same message types, QoS, executor and hand-shake as plant_simulator,
reference_generator and adaptive_controller, and no control math, no model.
Run one process per role: ``python -m adaptive_ros.tools.bench_ring sim|ref|ctl [STEPS]
[PRIORITY] [WIRE]`` (PRIORITY: SCHED_FIFO, as the nodes' thread_priority; WIRE: ``rclpy``,
plain rclpy messages, the default, or ``cdr``, the nodes' own serialisation of nodes.cdr).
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

from adaptive_ros.nodes.cdr import ClockWriter
from adaptive_ros.nodes.cdr import Float64ArrayWriter
from adaptive_ros.nodes.cdr import JointStateReader
from adaptive_ros.nodes.cdr import JointStateWriter
from adaptive_ros.nodes.cdr import read_clock
from adaptive_ros.nodes.common import make_executor
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import set_thread_priority
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.nodes.common import to_stamp

DT_NS = 100_000


class Sim(Node):
    def __init__(self, steps, cdr=False):
        super().__init__('ring_sim')
        self.steps, self.k, self.t0 = steps, 0, None
        self.done, self.cdr = False, cdr
        self.clock = self.create_publisher(Clock, '/clock', QOS)
        self.js = self.create_publisher(JointState, 'joint_states', QOS)
        self.sub = self.create_subscription(JointState, 'effort_command', self.on_command, QOS,
                                            raw=cdr)
        self.msg = JointState(name=['link', 'motor'])
        self.writers = (ClockWriter(), JointStateWriter(['link', 'motor'], (2, 2, 2)))
        self.read = JointStateReader()
        self.timer = self.create_timer(0.01, self.maybe_start)

    def maybe_start(self):
        """
        Sample 0 once matched, again every 0.1 s until answered.

        A match seen here does not prove the other side has matched: a first sample
        sent too early is lost (no retry would leave the ring waiting for ever).
        """
        if self.k > 0:
            self.timer.cancel()
        elif self.t0 is not None and time.monotonic() - self.t0 > 0.1 or \
                self.t0 is None and self.js.get_subscription_count() >= 1 and \
                self.clock.get_subscription_count() >= 1 and self.sub.get_publisher_count() >= 1:
            self.t0 = time.monotonic()
            self.publish()

    def publish(self):
        if self.cdr:
            clock, js = self.writers
            self.clock.publish(clock.pack(self.k * DT_NS))
            self.js.publish(js.pack(self.k * DT_NS, [0.0] * 2, [0.0] * 2, [0.0] * 2))
            return
        stamp = to_stamp(self.k * DT_NS)
        self.clock.publish(Clock(clock=stamp))
        self.msg.header.stamp = stamp
        self.msg.position = [0.0, 0.0]
        self.msg.velocity = [0.0, 0.0]
        self.msg.effort = [0.0, 0.0]
        self.js.publish(self.msg)

    def on_command(self, msg):
        t = self.read(msg).stamp_ns if self.cdr else to_ns(msg.header.stamp)
        if t != self.k * DT_NS or self.done:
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

    def __init__(self, cdr=False):
        super().__init__('ring_ref')
        self.cdr = cdr
        self.pub = self.create_publisher(JointState, 'reference', QOS)
        self.create_subscription(Clock, '/clock', self.on_clock, QOS, raw=cdr)
        names = ['r_d', 'r_d_1', 'r_d_2', 'r_d_3', 'r_d_4']
        self.msg = JointState(name=names)
        self.writer = JointStateWriter(names, (5, 0, 0))
        self.ahead = None

    def on_clock(self, msg):
        t = read_clock(msg) if self.cdr else to_ns(msg.clock)
        if t != self.ahead:
            self.publish(t)
        self.ahead = t + DT_NS
        self.publish(self.ahead)

    def publish(self, t_ns):
        if self.cdr:
            self.pub.publish(self.writer.pack(t_ns, [0.0] * 5))
            return
        self.msg.header.stamp = to_stamp(t_ns)
        self.msg.position = [0.0] * 5
        self.pub.publish(self.msg)


class Ctl(Node):
    def __init__(self, cdr=False):
        super().__init__('ring_ctl')
        self.cdr = cdr
        self.cmd = self.create_publisher(JointState, 'effort_command', QOS)
        self.fwd = self.create_publisher(Float64MultiArray, 'effort_controller/commands', QOS)
        self.state = self.create_publisher(JointState, '~/state', QOS)
        self.create_subscription(JointState, 'joint_states', self.on_state, QOS, raw=cdr)
        self.create_subscription(JointState, 'reference', self.on_reference, QOS, raw=cdr)
        self.refs, self.pending = set(), {}
        self.writers = (JointStateWriter(['motor'], (0, 0, 1)), Float64ArrayWriter(1),
                        JointStateWriter([f's{i}' for i in range(50)], (50, 0, 0)))
        self.read_state, self.read_reference = JointStateReader(), JointStateReader()

    def stamp(self, msg, read):
        return read(msg).stamp_ns if self.cdr else to_ns(msg.header.stamp)

    def on_reference(self, msg):
        t = self.stamp(msg, self.read_reference)
        self.refs.add(t)
        if t in self.pending:
            self.answer(self.pending.pop(t), t)

    def on_state(self, msg):
        t = self.stamp(msg, self.read_state)
        if t in self.refs:
            self.answer(msg, t)
        else:
            self.pending[t] = msg

    def answer(self, msg, t):
        if self.cdr:
            cmd, fwd, state = self.writers
            self.cmd.publish(cmd.pack(t, effort=[0.0]))
            self.fwd.publish(fwd.pack([0.0]))
            self.state.publish(state.pack(t, [0.0] * 50))
            return
        out = JointState(name=['motor'], effort=[0.0])
        out.header.stamp = msg.header.stamp
        self.cmd.publish(out)
        self.fwd.publish(Float64MultiArray(data=[0.0]))
        state = JointState(name=[f's{i}' for i in range(50)], position=[0.0] * 50)
        state.header.stamp = msg.header.stamp
        self.state.publish(state)


def timer_floor(seconds: float, priority: int, period: float = 0.001) -> dict:
    """Measure the machine's own floor (item 4): a Python loop sleeping to 1 kHz deadlines."""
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


def cpu_gaps(seconds: float, threshold: float = 0.0005) -> dict:
    """
    Return a loop that never sleeps, reading the clock: how often the CPU is taken from it.

    Normal scheduling only: under SCHED_FIFO the kernel's RT throttling
    (sched_rt_runtime_us) stops a spinning task for 50 ms each second.
    """
    gaps, worst = 0, 0.0
    last = time.monotonic()
    end = last + seconds
    while last < end:
        now = time.monotonic()
        gap, last = now - last, now
        if gap > threshold:
            gaps += 1
            worst = max(worst, gap)
    return {'seconds': seconds, 'gaps_over_ms': threshold * 1e3, 'gaps': gaps,
            'longest_gap_ms': worst * 1e3}


def main(argv=None) -> int:
    argv = sys.argv if argv is None else argv
    role = argv[1]
    if role == 'timer':
        print(f'timer: {json.dumps(timer_floor(float(argv[2]), int(argv[3])))}', flush=True)
        return 0
    if role == 'spin':
        print(f'spin: {json.dumps(cpu_gaps(float(argv[2])))}', flush=True)
        return 0
    rclpy.init(args=argv)
    cdr = len(argv) > 4 and argv[4] == 'cdr'
    node = Sim(int(argv[2]), cdr) if role == 'sim' else Ref(cdr) if role == 'ref' else Ctl(cdr)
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
