"""reference_generator: publishes the reference signals the controller needs.

Publishes ``reference``: sensor_msgs/JointState whose ``name`` lists the
signals (``q_r, q_r_dot, r`` for the reference model (27); ``r_d, r_d_1 ..
r_d_4`` for r_d and its derivatives) and whose ``position`` holds their values.

lock_step: one message per ``/clock`` tick, stamped with that tick (its own
reliable /clock subscription, so no tick is lost to rclpy's best-effort one).
real_time: one message per sample period on a wall-clock timer, stamped now.
"""

from __future__ import annotations

import sys

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from adaptive_ros.config import build_reference
from adaptive_ros.nodes.common import (QOS, CountingPublisher, doubles, ros_parameters, run,
                                       set_stamp, to_ns)


class ReferenceGenerator(Node):
    NODE_NAME = 'reference_generator'

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        p = ros_parameters(self, self.NODE_NAME)
        self.reference = build_reference(p)
        self.thread_priority = p['thread_priority']
        self.msg = JointState(name=list(self.reference.signals))
        self.pub = CountingPublisher(self, JointState, 'reference')
        if p['mode'] == 'lock_step':
            self.sub_clock = self.create_subscription(ClockMsg, '/clock', self.on_clock, QOS)
        else:
            self.t0_ns = self.get_clock().now().nanoseconds
            self.timer = self.create_timer(p['sample_period_ns'] * 1e-9, self.on_timer,
                                           clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'{type(self.reference).__name__} publishing '
                               f'{list(self.reference.signals)}, {p["mode"]}')

    def publish(self, stamp_ns: int, t: float) -> None:
        set_stamp(self.msg.header.stamp, stamp_ns)
        self.msg.position = doubles(self.reference.sample(t))
        self.pub.publish(self.msg)

    def on_clock(self, msg: ClockMsg) -> None:
        t_ns = to_ns(msg.clock)
        self.publish(t_ns, t_ns * 1e-9)

    def on_timer(self) -> None:
        now = self.get_clock().now().nanoseconds
        self.publish(now, (now - self.t0_ns) * 1e-9)


def main(args=None) -> int:
    return run(ReferenceGenerator, args)


if __name__ == '__main__':
    sys.exit(main())
