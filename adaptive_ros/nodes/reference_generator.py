"""
reference_generator: publishes the reference signals the controller needs.

Publishes ``reference``: sensor_msgs/JointState whose ``name`` lists the
signals (``q_r, q_r_dot, r`` for the reference model (27); ``r_d, r_d_1 ..
r_d_4`` for r_d and its derivatives) and whose ``position`` holds their values.

lock_step: driven by ``/clock`` on a reliable subscription of its own (no tick
lost to rclpy's best-effort one); the node's clock follows the ticks (simulated
time without use_sim_time). /clock is subscribed to only once ``min_subscribers``
reference subscribers are matched on this side; the simulator's first tick waits
for that subscription (its min_clock_subscribers), so the first samples reach them
all. A subscriber that has matched this writer does not prove this writer has
matched it (a recorder's gate lost samples 0 and 1 of a run so).
With ``preview`` (default) the tick t_k brings the sample of t_k+1, stamped
t_k + sample_period_ns: the reference is a known function of time, so the
controller holds it before the state of t_k+1 reaches it and the loop waits on
one chain of messages per step (the simulator's), not two. A tick the previous
one did not announce (the first, one after a lost tick, a retry, a clock that
jumped) brings its own sample first. Without the preview, each tick brings its
own sample only.
real_time: one message per sample period on a wall-clock timer, stamped now (the
robot's ROS time). The reference's time t counts from the node's start, or, with
``wait_for_start``, from the call of ``~/start`` (std_srvs/Trigger; until then the
sample of t = 0 is published, and a second call starts the trajectory again).
"""

from __future__ import annotations

import sys

from rclpy.clock import Clock
from rclpy.clock import ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from adaptive_ros.config import build_reference
from adaptive_ros.nodes.cdr import JointStateWriter
from adaptive_ros.nodes.cdr import MalformedMessage
from adaptive_ros.nodes.cdr import read_clock
from adaptive_ros.nodes.common import CountingPublisher
from adaptive_ros.nodes.common import output_qos
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import ros_parameters
from adaptive_ros.nodes.common import run
from adaptive_ros.nodes.common import StampClock


class ReferenceGenerator(Node):
    NODE_NAME = 'reference_generator'

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        p = ros_parameters(self, self.NODE_NAME)
        self.reference = build_reference(p)
        self.thread_priority = p['thread_priority']
        self.preview_ns = p['sample_period_ns'] if p['preview'] else 0
        self.ahead_ns = None              # the stamp sent one tick ahead, last tick
        signals = self.reference.signals
        self.msg = JointStateWriter(signals, (len(signals), 0, 0))   # serialised once
        lock_step = p['mode'] == 'lock_step'
        self.pub = CountingPublisher(self, JointState, 'reference', output_qos(lock_step))
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        if lock_step:
            self.sim_clock = StampClock(self)
            self.min_subscribers = p['min_subscribers']
            self.sub_clock = None
            self.wait_timer = self.create_timer(0.01, self.subscribe_clock, clock=steady)
            self.subscribe_clock()
        else:
            self.t0_ns = None if p['wait_for_start'] else self.get_clock().now().nanoseconds
            self.srv_start = self.create_service(Trigger, '~/start', self.on_start)
            self.timer = self.create_timer(p['sample_period_ns'] * 1e-9, self.on_timer,
                                           clock=steady)
        self.get_logger().info(f'{type(self.reference).__name__} publishing '
                               f'{list(self.reference.signals)}, {p["mode"]}')

    def subscribe_clock(self) -> None:
        """Lock-step: subscribe to /clock once the reference's subscribers are matched."""
        matched = self.pub.get_subscription_count()
        if matched < self.min_subscribers:
            self.get_logger().info(f'waiting for reference subscribers: {matched}/'
                                   f'{self.min_subscribers}', throttle_duration_sec=2.0)
            return
        # cancelled, not destroyed: this is the timer's own callback, and a timer destroyed
        # from inside it is one the EventsExecutor may still hold (a generator that stopped
        # answering and then spun in destroy_node was seen once under load)
        self.wait_timer.cancel()
        self.sub_clock = self.create_subscription(ClockMsg, '/clock', self.on_clock, QOS,
                                                  raw=True)
        self.get_logger().info(f'reference subscribers matched ({matched}): following /clock')

    def publish(self, stamp_ns: int, t: float) -> None:
        self.pub.publish(self.msg.pack(stamp_ns, position=self.reference.sample(t)))

    def on_clock(self, data: bytes) -> None:
        """Take a /clock tick, serialised (a raw subscription: see nodes.cdr)."""
        try:
            t_ns = read_clock(data)
        except MalformedMessage as exc:
            self.get_logger().error(f'/clock unreadable: {exc}; ignored',
                                    throttle_duration_sec=1.0)
            return
        self.sim_clock.set_time(t_ns)
        if t_ns != self.ahead_ns:
            self.publish(t_ns, t_ns * 1e-9)
        if self.preview_ns:
            self.ahead_ns = t_ns + self.preview_ns
            self.publish(self.ahead_ns, self.ahead_ns * 1e-9)

    def on_timer(self) -> None:
        now = self.get_clock().now().nanoseconds
        self.publish(now, 0.0 if self.t0_ns is None else (now - self.t0_ns) * 1e-9)

    def on_start(self, request, response):
        """~/start: the reference's t = 0 is now (real time)."""
        self.t0_ns = self.get_clock().now().nanoseconds
        self.get_logger().info(f'reference started at {self.t0_ns * 1e-9:.6f} s')
        response.success, response.message = True, f'started at {self.t0_ns} ns'
        return response


def main(args=None) -> int:
    return run(ReferenceGenerator, args)


if __name__ == '__main__':
    sys.exit(main())
