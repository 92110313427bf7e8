"""
mcap_recorder: records topics into one MCAP file in rosbag2's own form.

CDR bytes come straight from ``raw=True`` subscriptions (no re-serialisation);
schemas are the installed .msg definitions; log time is the node's clock
(simulated time when ``use_sim_time`` is true). Topics are given by name
(``topics``), or every topic discovered when the list is empty; a topic's type
is learnt from the graph once a publisher appears.

Loss bound: the writer ends its chunk and flushes the file every
``flush_period`` seconds and whenever a chunk reaches ``chunk_size`` bytes, so
a SIGKILL loses at most the messages of the last ``flush_period`` (or one
chunk). ``adaptive-ros-recover`` turns such a file into a complete one.
SIGINT and SIGTERM finish the file.

Start-up without a sleep: ``gate_topics`` (the experiment runner gives
joint_states) are subscribed to only ``gate_delay`` after every ``ready_topics``
publisher is matched. The simulator waits for its joint_states subscribers, so
all processes can start at once and the loop still begins with the recording.
"""

from __future__ import annotations

import importlib
import json
import sys
import time

from rclpy.clock import Clock
from rclpy.clock import ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy

from adaptive_ros import __version__
from adaptive_ros.config import check_thread_priority
from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import RECORDER_PARAMETERS
from adaptive_ros.inputs import output_file
from adaptive_ros.nodes.common import declare_spec
from adaptive_ros.nodes.common import params_files
from adaptive_ros.nodes.common import run
from adaptive_ros.recording.mcap_io import CONFIG_METADATA
from adaptive_ros.recording.mcap_io import qos_yaml
from adaptive_ros.recording.mcap_io import Ros2McapWriter
from adaptive_ros.recording.run_file import config_metadata

PARAMETERS = RECORDER_PARAMETERS


def message_class(type_name: str):
    pkg, _, name = type_name.partition('/msg/')
    return getattr(importlib.import_module(f'{pkg}.msg'), name)


class McapRecorder(Node):
    NODE_NAME = 'mcap_recorder'

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        p = {name: declare_spec(self, name, spec) for name, spec in PARAMETERS.items()}
        output_file(p['output'], 'output')
        check_thread_priority('thread_priority', p['thread_priority'])
        if p['gate_delay'] < 0.0:
            raise ConfigurationError('gate_delay', 'a number >= 0', p['gate_delay'])
        if p['chunk_size'] <= 0 or not 0.0 < p['flush_period'] < float('inf'):
            raise ConfigurationError('chunk_size/flush_period', 'positive values',
                                     (p['chunk_size'], p['flush_period']))
        self.wanted = (None if p['topics'] is None
                       else {self.resolve_topic_name(t) for t in p['topics']})
        self.ready_topics = {self.resolve_topic_name(t) for t in (p['ready_topics'] or [])}
        self.gate_topics = {self.resolve_topic_name(t) for t in (p['gate_topics'] or [])}
        self.gate_delay = p['gate_delay']
        self.thread_priority = p['thread_priority']
        self.finished = False
        self.writer = Ros2McapWriter(p['output'], chunk_size=p['chunk_size'],
                                     library=f'adaptive_ros mcap_recorder {__version__}')
        # the experiment file: given, or the one this node was started with (ros2 run)
        config_file = p['config_file'] or next(iter(params_files()), '')
        if config_file:
            self.writer.add_metadata(CONFIG_METADATA, config_metadata(config_file))
        self.subscriptions_by_topic = {}
        self.counts: dict[str, int] = {}
        self.ready_at = None                  # monotonic time every ready topic matched
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.discover_timer = self.create_timer(p['discovery_period'], self.discover,
                                                clock=steady)
        self.flush_timer = self.create_timer(p['flush_period'], self.writer.flush, clock=steady)
        self.get_logger().info(f"recording {sorted(self.wanted) if self.wanted else 'all topics'}"
                               f" to {p['output']}")
        self.discover()

    def discover(self) -> None:
        gated = self.ready_at is None or time.monotonic() - self.ready_at < self.gate_delay
        self.subscribe_new(skip=self.gate_topics if gated else set())
        if self.ready_at is None and all(
                t in self.subscriptions_by_topic and
                self.subscriptions_by_topic[t].get_publisher_count() > 0
                for t in self.ready_topics):
            self.ready_at = time.monotonic()
            if self.ready_topics:
                self.get_logger().info('every ready topic matched')

    def subscribe_new(self, skip: set) -> None:
        """Subscribe to every wanted topic with a publisher that is not yet recorded."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subscriptions_by_topic or topic in skip or \
                    (self.wanted is not None and topic not in self.wanted):
                continue
            if len(types) != 1:
                self.get_logger().warning(f'{topic} has types {types}: not recorded',
                                          throttle_duration_sec=5.0)
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            self.subscribe(topic, types[0], infos)

    def subscribe(self, topic: str, type_name: str, infos) -> None:
        offered = infos[0].qos_profile
        best_effort = any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
                          for i in infos)
        transient = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                        for i in infos)
        # keep-all: the reader's history holds what the writer sent until this node takes
        # it, so a recorder that falls behind for a while loses nothing (keep-last would drop
        # the oldest once it is `depth` samples behind)
        qos = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                         reliability=ReliabilityPolicy.BEST_EFFORT if best_effort
                         else ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL if transient
                         else DurabilityPolicy.VOLATILE)
        try:
            cls = message_class(type_name)
            self.writer.add_topic(topic, type_name, qos_yaml(
                reliability='best_effort' if offered.reliability ==
                ReliabilityPolicy.BEST_EFFORT else 'reliable',
                durability='transient_local' if offered.durability ==
                DurabilityPolicy.TRANSIENT_LOCAL else 'volatile',
                depth=offered.depth))
        except (ImportError, AttributeError, FileNotFoundError) as exc:
            self.get_logger().warning(f'{topic} ({type_name}) not recorded: {exc}')
            self.subscriptions_by_topic[topic] = None
            return
        self.counts[topic] = 0

        def on_message(data: bytes, topic=topic) -> None:
            self.writer.write_raw(topic, data, self.get_clock().now().nanoseconds)
            self.counts[topic] += 1

        self.subscriptions_by_topic[topic] = self.create_subscription(
            cls, topic, on_message, qos, raw=True)
        self.get_logger().info(f'recording {topic} ({type_name})')

    def drain(self, executor, quiet: float = 0.3, limit: float = 5.0) -> None:
        """
        Take what is still queued before the file is finished.

        Stopped right after the last sample (the runner's SIGINT follows the simulator's
        exit), the reader's history still holds the samples this node had not taken yet:
        spin until nothing new came for ``quiet`` seconds, ``limit`` at most. Seen without
        it: a van der Pol recording short of its last 62 samples under load.
        """
        deadline = time.monotonic() + limit
        last, since = sum(self.counts.values()), time.monotonic()
        while time.monotonic() < deadline and time.monotonic() - since < quiet:
            executor.spin_once(timeout_sec=0.05)
            total = sum(self.counts.values())
            if total != last:
                last, since = total, time.monotonic()
        self.take_left()

    def take_left(self) -> int:
        """
        Take from each reader what the executor has not handed over; returns how many.

        The reader's history is the record of what arrived: a message whose event the
        executor has not dispatched yet is still there, and is written like the others.
        """
        taken = 0
        for sub in self.subscriptions_by_topic.values():
            if sub is None:                  # a topic found but not recorded
                continue
            while True:
                with sub.handle:
                    message = sub.handle.take_message(sub.msg_type, True)
                if message is None:
                    break
                sub.callback(message[0])
                taken += 1
        return taken

    def close_file(self) -> None:
        """Finish the file (summary, statistics, index) and print the counts; once."""
        if not self.finished:
            self.finished = True
            self.writer.finish()
            print(f'recorded counts: {json.dumps(self.counts, sort_keys=True)}', flush=True)

    def destroy_node(self):
        self.close_file()
        return super().destroy_node()


def main(args=None) -> int:
    return run(McapRecorder, args)


if __name__ == '__main__':
    sys.exit(main())
