"""
plant_simulator: integrates a plant model and publishes it as a robot driver would.

Publishes ``joint_states`` (sensor_msgs/JointState, like ros2_control's
joint_state_broadcaster) and, in lock-step, ``/clock``; subscribes
``effort_command`` (stamped sensor_msgs/JointState with ``name`` and ``effort``).

lock_step: at t_k it publishes /clock then joint_states stamped t_k, waits for
the effort_command stamped t_k, holds that effort over [t_k, t_k+1) and
integrates. A sample that is not answered within ``retry_period`` is published
again (a lost message is not a lost step); after ``command_timeout`` without
an answer it gives up with exit code 1. It ends by itself after ``duration``.

real_time: once sample 0 is answered (the loop is closed both ways), steps on a
wall-clock timer, holding the latest command over each period.

A managed (lifecycle) node, as a robot's driver is: ``configure`` builds the
plant, ``activate`` starts (or resumes) the loop, ``deactivate`` pauses it with
the plant held; with ``autostart`` (the default) it brings itself up.
"""

from __future__ import annotations

import json
from math import isfinite
import sys
import time

import numpy as np
from rclpy.clock import Clock
from rclpy.clock import ClockType
from rclpy.task import Future
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from adaptive_ros.config import build_plant
from adaptive_ros.loop import step_plant
from adaptive_ros.nodes.cdr import ClockWriter
from adaptive_ros.nodes.cdr import JointStateReader
from adaptive_ros.nodes.cdr import JointStateView
from adaptive_ros.nodes.cdr import JointStateWriter
from adaptive_ros.nodes.cdr import MalformedMessage
from adaptive_ros.nodes.common import CountingPublisher
from adaptive_ros.nodes.common import input_qos
from adaptive_ros.nodes.common import LOSSLESS
from adaptive_ros.nodes.common import ManagedNode
from adaptive_ros.nodes.common import NameIndex
from adaptive_ros.nodes.common import output_qos
from adaptive_ros.nodes.common import published_counts
from adaptive_ros.nodes.common import ros_parameters
from adaptive_ros.nodes.common import run


class PlantSimulator(ManagedNode):
    """The simulated robot as a managed node: configure builds the plant, activate runs it."""

    NODE_NAME = 'plant_simulator'

    def __init__(self, **kwargs):
        self.done = Future()
        self.timer = None
        super().__init__(**kwargs)

    def configure(self) -> None:
        """Build the plant from the parameters; its publishers and subscription."""
        p = ros_parameters(self, self.NODE_NAME)
        self.plant = build_plant(p)
        self.dt_ns = p['sample_period_ns']
        self.steps = int(round(p['duration'] * 1e9 / self.dt_ns)) if p['duration'] > 0 else None
        self.lock_step = p['mode'] == 'lock_step'
        self.thread_priority = p['thread_priority']
        self.command_timeout = p['command_timeout']
        self.retry_period = p['retry_period']
        self.min_subscribers = p['min_subscribers']
        self.min_clock_subscribers = p['min_clock_subscribers']

        names = self.plant.joint_names
        # serialised once, stamp and values rewritten per sample (nodes.cdr)
        self.msg = JointStateWriter(names, (len(names),) * 3)
        self.clock_msg = ClockWriter()
        self.read_command = JointStateReader()
        self.input_index = [names.index(j) for j in self.plant.input_joints]
        self.input_names = NameIndex(self.plant.input_joints, 'input joints')
        self.u = np.zeros(len(self.plant.input_joints))
        self.applied = np.zeros(len(names))
        self.k = 0
        self.measured = self.plant.measure()
        self.first_command_wall = None
        self.loop_started = None
        self.delays_ns: list[int] = []
        self.sent_wall_ns: dict[int, int] = {}
        self.missed_periods = 0
        self.max_gap = 0.0
        self.last_tick = None

        self.pub_states = CountingPublisher(self, JointState, 'joint_states',
                                            output_qos(self.lock_step))
        # in real time the newest command only (a robot's command buffer holds one)
        self.sub_command = self.create_subscription(JointState, 'effort_command',
                                                    self.on_command, input_qos(self.lock_step),
                                                    raw=True)
        if self.lock_step:
            self.pub_clock = CountingPublisher(self, ClockMsg, '/clock', LOSSLESS)
            self.started = False
            self.sent_at = self.first_sent_at = 0.0
        else:
            # the wall clock starts once the loop is closed (on_real_time_start)
            self.warmup_stamp = None
            self.running = False
            self.sent_at = 0.0
        self.get_logger().info(
            f'{type(self.plant).__name__}, joints {list(names)}, dt {self.dt_ns} ns, '
            f"{p['mode']}, {self.steps if self.steps is not None else 'endless'} steps")

    def activate(self) -> None:
        """Start (or resume) the loop: wait for the subscribers, then step."""
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        if self.lock_step:
            self.started = False       # a resumed loop publishes its sample again
            self.timer = self.create_timer(0.01, self.on_lock_step_timer, clock=steady)
        elif self.running:
            self.timer = self.create_timer(self.dt_ns * 1e-9, self.on_real_time_timer,
                                           clock=steady)
        else:
            self.timer = self.create_timer(0.01, self.on_real_time_start, clock=steady)

    def deactivate(self) -> None:
        """Pause: no more samples, the plant held where it is."""
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None

    # ------------------------------------------------------------------ publishing
    def t_ns(self) -> int:
        return self.k * self.dt_ns

    def publish_sample(self, stamp_ns: int) -> None:
        pos, vel = self.measured          # measured once per sample: a repeat is identical
        if self.lock_step:
            self.pub_clock.publish(self.clock_msg.pack(stamp_ns))
        self.pub_states.publish(self.msg.pack(stamp_ns, pos, vel, self.applied))
        self.sent_at = time.monotonic()
        if not self.lock_step:
            self.sent_wall_ns[stamp_ns] = time.monotonic_ns()
            if len(self.sent_wall_ns) > 1000:
                self.sent_wall_ns.pop(next(iter(self.sent_wall_ns)))

    def advance(self) -> None:
        if not step_plant(self.plant, self.u, self.dt_ns):
            self.get_logger().error(f'the plant diverged at t = {self.t_ns() * 1e-9:.4f} s '
                                    f'(effort {self.u.tolist()}): stopping')
            self.finish(1)
            return
        self.applied[self.input_index] = (self.plant.last_applied if self.plant.input_delay
                                          else self.u)
        self.k += 1
        self.measured = self.plant.measure()

    def report_real_time(self) -> None:
        d = sorted(self.delays_ns)
        stats = {'samples': self.k, 'commands': len(d), 'missed_periods': self.missed_periods,
                 'delay_median_ms': d[len(d) // 2] * 1e-6 if d else None,
                 'delay_p99_ms': d[min(len(d) - 1, int(0.99 * len(d)))] * 1e-6 if d else None,
                 'delay_max_ms': d[-1] * 1e-6 if d else None,
                 'max_period_ms': self.max_gap * 1e3}
        print(f'real-time stats: {json.dumps(stats)}', flush=True)

    def finish(self, code: int) -> None:
        if not self.done.done():
            if self.loop_started is not None:
                seconds = time.monotonic() - self.loop_started
                print(f'loop: {json.dumps({"steps": self.k, "seconds": seconds})}', flush=True)
            self.get_logger().info(f'finished at t = {self.t_ns() * 1e-9:.4f} s, {self.k} '
                                   f'steps, published {published_counts(self)}')
            self.done.set_result(code)

    # ------------------------------------------------------------------ commands
    def command_effort(self, msg: JointStateView):
        """Return the effort for the plant inputs from ``msg``, by joint name; None if unusable."""
        try:
            effort = msg.effort
            u = [effort[i] for i in self.input_names(msg.name)]
        except (KeyError, IndexError):
            self.get_logger().error(f'effort_command without effort for {self.plant.input_joints}'
                                    f': names {list(msg.name)}, {len(msg.effort)} efforts; '
                                    'holding the last effort',
                                    throttle_duration_sec=1.0)
            return None
        if not all(map(isfinite, u)):
            self.get_logger().error(f'non-finite effort {u}; holding the last effort',
                                    throttle_duration_sec=1.0)
            return None
        return np.array(u)

    def on_command(self, data: bytes) -> None:
        """Take an effort_command, serialised (a raw subscription: see nodes.cdr)."""
        if not self.active:
            return
        try:
            msg = self.read_command(data)
        except MalformedMessage as exc:
            self.get_logger().error(f'effort_command unreadable: {exc}; holding the last effort',
                                    throttle_duration_sec=1.0)
            return
        if self.first_command_wall is None:
            self.first_command_wall = time.time()
            print(f'first command: {json.dumps({"wall_time": self.first_command_wall})}',
                  flush=True)
        if not self.lock_step:
            # delay from publishing a state to its command's arrival (not the hand-shake's)
            sent = self.sent_wall_ns.pop(msg.stamp_ns, None)
            if sent is not None and self.running:
                self.delays_ns.append(time.monotonic_ns() - sent)
        u = self.command_effort(msg)
        if self.lock_step:
            if not self.started or self.done.done() or msg.stamp_ns != self.t_ns():
                return                     # an answer to a sample already stepped past
            if u is not None:
                self.u = u
            if self.steps is not None and self.k >= self.steps:
                self.finish(0)
                return
            self.advance()
            if self.done.done():
                return
            self.first_sent_at = time.monotonic()
            self.publish_sample(self.t_ns())
        elif u is not None:
            self.u = u
            if not self.running and msg.stamp_ns == self.warmup_stamp:
                self.start_wall_clock()

    # ------------------------------------------------------------------ timers
    def on_lock_step_timer(self) -> None:
        if self.done.done():
            return
        now = time.monotonic()
        if not self.started:
            if self.pub_states.get_subscription_count() >= self.min_subscribers and \
                    self.pub_clock.get_subscription_count() >= self.min_clock_subscribers and \
                    self.sub_command.get_publisher_count() >= 1:
                self.started = True
                self.loop_started = now
                self.first_sent_at = now
                self.get_logger().info('subscribers matched: starting')
                self.publish_sample(self.t_ns())
            else:
                self.get_logger().info(
                    'waiting for subscribers: joint_states '
                    f'{self.pub_states.get_subscription_count()}/{self.min_subscribers}, /clock '
                    f'{self.pub_clock.get_subscription_count()}/{self.min_clock_subscribers}, '
                    f'effort_command publishers {self.sub_command.get_publisher_count()}/1',
                    throttle_duration_sec=2.0)
            return
        if now - self.first_sent_at > self.command_timeout:
            self.get_logger().error(f'no effort_command for t = {self.t_ns() * 1e-9:.4f} s in '
                                    f'{self.command_timeout} s: giving up')
            self.finish(1)
        elif now - self.sent_at > self.retry_period:
            self.publish_sample(self.t_ns())

    def on_real_time_start(self) -> None:
        """
        Close the loop before the wall clock runs: sample 0, again every retry_period.

        Matched counts on this side do not prove that the controller's side has matched
        too; a sample published before it has would reach it late (by some 150 ms here)
        and every delay after would carry that start. The answer to sample 0 proves both.
        """
        if self.running or self.pub_states.get_subscription_count() < self.min_subscribers or \
                self.sub_command.get_publisher_count() < 1:
            return
        if self.warmup_stamp is None:
            self.warmup_stamp = self.get_clock().now().nanoseconds
            self.get_logger().info('subscribers matched: sample 0 until it is answered')
        elif time.monotonic() - self.sent_at < self.retry_period:
            return
        self.publish_sample(self.warmup_stamp)

    def start_wall_clock(self) -> None:
        self.running = True
        self.destroy_timer(self.timer)
        self.get_logger().info('loop closed: starting the wall clock')
        self.t0_ns = self.get_clock().now().nanoseconds
        self.loop_started = time.monotonic()
        self.timer = self.create_timer(self.dt_ns * 1e-9, self.on_real_time_timer,
                                       clock=Clock(clock_type=ClockType.STEADY_TIME))

    def on_real_time_timer(self) -> None:
        """One period: hold the latest command over it, then publish the new sample."""
        now = time.monotonic()
        if self.last_tick is not None:
            gap = now - self.last_tick
            self.max_gap = max(self.max_gap, gap)
            if gap > 1.5 * self.dt_ns * 1e-9:
                self.missed_periods += 1
        self.last_tick = now
        if self.steps is not None and self.k >= self.steps:
            self.report_real_time()
            self.finish(0)
            return
        self.advance()
        if not self.done.done():
            self.publish_sample(self.t0_ns + self.t_ns())


def main(args=None) -> int:
    return run(PlantSimulator, args)


if __name__ == '__main__':
    sys.exit(main())
