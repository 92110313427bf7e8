"""reference_generator: publishes the reference signals the controller needs.

Publishes ``reference``: sensor_msgs/JointState whose ``name`` lists the
signals (``q_r, q_r_dot, r`` for the reference model (27); ``r_d, r_d_1 ..
r_d_4`` for r_d and its derivatives) and whose ``position`` holds their values.

lock_step: on the ``/clock`` tick t_k (its own reliable /clock subscription, so
no tick is lost to rclpy's best-effort one) it publishes every sample up to
t_k + ``lookahead`` dt not yet published, each stamped with its own time: the
controller then holds r(t_k) before the state of t_k arrives, and the loop's
critical path is simulator -> controller -> simulator. A tick seen again (the
simulator's retry) publishes its own sample again.
real_time: one message per sample period on a wall-clock timer, stamped now.
"""

from __future__ import annotations

import sys

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from adaptive_ros.config import ConfigurationError, build_reference
from adaptive_ros.nodes.common import QOS, CountingPublisher, ros_parameters, run, to_ns, to_stamp


class ReferenceGenerator(Node):
    NODE_NAME = 'reference_generator'

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        p = ros_parameters(self, self.NODE_NAME)
        self.reference = build_reference(p)
        self.thread_priority = p['thread_priority']
        self.msg = JointState(name=list(self.reference.signals))
        self.pub = CountingPublisher(self, JointState, 'reference')
        self.dt_ns = p['sample_period_ns']
        self.lookahead = p['lookahead']
        if self.lookahead < 0:
            raise ConfigurationError('lookahead', 'an integer >= 0', self.lookahead)
        self.published_until = None           # stamp of the latest sample published
        self.last_tick = None
        if p['mode'] == 'lock_step':
            self.sub_clock = self.create_subscription(ClockMsg, '/clock', self.on_clock, QOS)
        else:
            self.t0_ns = self.get_clock().now().nanoseconds
            self.timer = self.create_timer(p['sample_period_ns'] * 1e-9, self.on_timer,
                                           clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'{type(self.reference).__name__} publishing '
                               f'{list(self.reference.signals)}, {p["mode"]}')

    def publish(self, stamp_ns: int, t: float) -> None:
        self.msg.header.stamp = to_stamp(stamp_ns)
        self.msg.position = self.reference.sample(t).tolist()
        self.pub.publish(self.msg)

    def on_clock(self, msg: ClockMsg) -> None:
        t_ns = to_ns(msg.clock)
        if t_ns == self.last_tick:
            self.publish(t_ns, t_ns * 1e-9)    # the simulator's retry: this sample again
            return
        last, until = self.last_tick, self.published_until
        self.last_tick = t_ns
        # from t_k on for a first tick, a jump past the published samples, or time going back
        first = t_ns if until is None or t_ns > until or t_ns < last else until + self.dt_ns
        end = t_ns + self.lookahead * self.dt_ns
        for stamp in range(first, end + 1, self.dt_ns):
            self.publish(stamp, stamp * 1e-9)
        self.published_until = max(end, first - self.dt_ns)

    def on_timer(self) -> None:
        now = self.get_clock().now().nanoseconds
        self.publish(now, (now - self.t0_ns) * 1e-9)


def main(args=None) -> int:
    return run(ReferenceGenerator, args)


if __name__ == '__main__':
    sys.exit(main())
