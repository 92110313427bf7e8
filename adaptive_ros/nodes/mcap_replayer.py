"""
mcap_replayer: plays an MCAP file back onto its topics with the recorded timing.

The CDR bytes of each message are published as they were recorded, in log-time
order, at ``rate`` times the recorded speed (0: as fast as possible), from
``start_offset`` seconds into the recording, for the ``topics`` given (all if
not set). With ``publish_clock`` it publishes /clock with each message's log
time first, so that nodes on simulated time follow the log (and the last time
once more at the end, which rclpy's best-effort time source may have dropped
under a fast replay). It waits for
``wait_for_subscribers`` matched subscribers on every topic before the first
message, waits until the last messages are acknowledged, and exits.

A lossless start needs both sides matched. ``wait_for_subscribers`` proves only
this side: a subscriber that the replayer's writer has matched may not have
matched the writer yet, and a volatile reader drops what arrives before it has
(the first 31 messages of a fast replay, once). So, as rosbag2's player does,
``start_paused`` holds the playback until ``~/resume`` (std_srvs/Trigger) is
called by whoever has seen its own subscriptions matched; ``~/pause`` holds it
again, and the timing resumes where it stopped.
"""

from __future__ import annotations

import sys
import time

from mcap.reader import make_reader
from rclpy.clock import Clock
from rclpy.clock import ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.task import Future
from rosgraph_msgs.msg import Clock as ClockMsg
from std_srvs.srv import Trigger
import yaml

from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import Spec
from adaptive_ros.inputs import mcap_file
from adaptive_ros.nodes.common import CountingPublisher
from adaptive_ros.nodes.common import declare_spec
from adaptive_ros.nodes.common import run
from adaptive_ros.nodes.common import to_stamp
from adaptive_ros.nodes.mcap_recorder import message_class

PARAMETERS = {
    'input': Spec('string', '', 'the MCAP file to play'),
    'rate': Spec('double', 1.0, 'playback speed factor (0: as fast as possible)'),
    'start_offset': Spec('double', 0.0, 'seconds into the recording to start from'),
    'topics': Spec('string_array', None, 'topics to play (all if not set)'),
    'publish_clock': Spec('bool', False, 'publish /clock with the log times'),
    'wait_for_subscribers': Spec('integer', 0, 'matched subscribers to wait for on each topic'),
    'wait_timeout': Spec('double', 30.0, 'longest wait for subscribers, s'),
    'start_paused': Spec('bool', False, 'hold the playback until ~/resume is called'),
}
_BATCH = 500     # messages published per timer call at most


ACK_TIMEOUT = 30        # s: how long the last messages wait for their subscribers at the end


def qos_from_metadata(metadata: dict) -> QoSProfile:
    """
    Return the recorded offered reliability and durability (rosbag2's YAML), keep-all history.

    Keep-all makes a reliable publisher wait for a slow subscriber instead of
    overwriting what it has not acknowledged: playing fast must not drop messages.
    """
    try:
        offered = yaml.safe_load(metadata.get('offered_qos_profiles', ''))[0]
    except (TypeError, IndexError, KeyError, yaml.YAMLError):
        offered = {}
    reliability = str(offered.get('reliability', 'reliable'))
    durability = str(offered.get('durability', 'volatile'))
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL,
        reliability=ReliabilityPolicy.BEST_EFFORT if reliability in ('best_effort', '2')
        else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if durability in ('transient_local', '1')
        else DurabilityPolicy.VOLATILE)


class McapReplayer(Node):
    NODE_NAME = 'mcap_replayer'

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        p = {name: declare_spec(self, name, spec) for name, spec in PARAMETERS.items()}
        mcap_file(p['input'], 'input')
        if not 0.0 <= p['rate'] < float('inf'):
            raise ConfigurationError('rate', 'a number >= 0', p['rate'])
        self.rate, self.publish_clock = p['rate'], p['publish_clock']
        self.min_subscribers, self.wait_timeout = p['wait_for_subscribers'], p['wait_timeout']
        wanted = None if p['topics'] is None else set(p['topics'])
        self.done = Future()
        self._fh = open(p['input'], 'rb')
        reader = make_reader(self._fh)
        summary = reader.get_summary()
        if summary is None:
            raise ConfigurationError('input', 'a finished MCAP file with a summary (adaptive-ros-'
                                     'recover rewrites one that has none)', p['input'])
        self.topic_publishers = {}
        for channel in summary.channels.values():
            if wanted is not None and channel.topic not in wanted:
                continue
            schema = summary.schemas[channel.schema_id]
            self.topic_publishers[channel.id] = CountingPublisher(
                self, message_class(schema.name), channel.topic,
                qos_from_metadata(channel.metadata))
        self.clock_pub = CountingPublisher(self, ClockMsg, '/clock', qos_from_metadata({})) \
            if self.publish_clock else None
        start = summary.statistics.message_start_time + int(p['start_offset'] * 1e9) \
            if summary.statistics else None
        self._messages = reader.iter_messages(topics=None if wanted is None else sorted(wanted),
                                              start_time=start, log_time_order=True)
        self._next = None
        self._t0_log = None
        self._t0_wall = None
        self._waiting_since = time.monotonic()
        self._last_clock = None
        self._paused_at = time.monotonic() if p['start_paused'] else None
        self.create_service(Trigger, '~/pause', self.on_pause)
        self.create_service(Trigger, '~/resume', self.on_resume)
        self.timer = self.create_timer(0.001, self.on_timer,
                                       clock=Clock(clock_type=ClockType.STEADY_TIME))
        count = len(self.topic_publishers)
        self.get_logger().info(f"playing {p['input']}: {count} topics at rate {self.rate}"
                               + (' (paused: call ~/resume)' if self.paused else ''))

    @property
    def paused(self) -> bool:
        return self._paused_at is not None

    def on_pause(self, request, response):
        if not self.paused:
            self._paused_at = time.monotonic()
        response.success, response.message = True, 'paused'
        return response

    def on_resume(self, request, response):
        if self.paused:
            if self._t0_wall is not None:       # the recorded timing goes on where it stopped
                self._t0_wall += time.monotonic() - self._paused_at
            self._paused_at = None
            self._waiting_since = time.monotonic()
        response.success, response.message = True, 'playing'
        return response

    def _ready(self) -> bool:
        if self.min_subscribers <= 0:
            return True
        pubs = list(self.topic_publishers.values()) + ([self.clock_pub] if self.clock_pub else [])
        if all(pub.get_subscription_count() >= self.min_subscribers for pub in pubs):
            return True
        if time.monotonic() - self._waiting_since > self.wait_timeout:
            self.get_logger().warning('subscribers not matched in time: playing anyway')
            return True
        return False

    def on_timer(self) -> None:
        if self.done.done() or self.paused:
            return
        if self._t0_wall is None:
            if not self._ready():
                return
            self._t0_wall = time.monotonic()
        for _ in range(_BATCH):
            if self._next is None:
                self._next = next(self._messages, None)
                if self._next is None:
                    self.finish()
                    return
            _, channel, message = self._next
            if self._t0_log is None:
                self._t0_log = message.log_time
            if self.rate > 0.0:
                due = self._t0_wall + (message.log_time - self._t0_log) * 1e-9 / self.rate
                if time.monotonic() < due:
                    return
            if self.clock_pub is not None and message.log_time != self._last_clock:
                self.clock_pub.publish(ClockMsg(clock=to_stamp(message.log_time)))
                self._last_clock = message.log_time
            if channel.id in self.topic_publishers:
                self.topic_publishers[channel.id].publish(bytes(message.data))
            self._next = None

    def finish(self) -> None:
        # a keep-all writer destroyed with samples unacknowledged loses them: wait for a slow
        # subscriber (5 s was too little for 2 000 messages at rate 0 on a loaded machine)
        for pub in list(self.topic_publishers.values()) + [self.clock_pub]:
            if pub is not None:
                if not pub.publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT)):
                    self.get_logger().warning(f'{pub.topic_name}: not every subscriber '
                                              f'acknowledged within {ACK_TIMEOUT} s')
        if self.clock_pub is not None and self._last_clock is not None:
            # once more, after the flood: rclpy's time source subscribes best effort with
            # depth 1 and may have dropped the last tick; the same time is no jump
            self.clock_pub.publish(ClockMsg(clock=to_stamp(self._last_clock)))
            self.clock_pub.publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT))
        self.get_logger().info('playback finished')
        self._fh.close()
        self.done.set_result(0)


def main(args=None) -> int:
    return run(McapReplayer, args)


if __name__ == '__main__':
    sys.exit(main())
