"""
MCAP files in rosbag2's own form, written and read without ROS.

Written: profile ``ros2``, schemas ``ros2msg`` (from the installed .msg files),
messages ``cdr``, channel metadata ``offered_qos_profiles`` and ``topic_type_hash``
(RIHS01, as rosbag2 on Jazzy), and the ``rosbag2`` metadata record with
``ROS_DISTRO``. ``ros2 bag info/play``, Foxglove and the
``rosbags`` library read it.
"""

from __future__ import annotations

import os

from mcap.writer import CompressionType
from mcap.writer import Writer
from mcap_ros2._dynamic import serialize_dynamic
from mcap_ros2.reader import read_ros2_messages

from adaptive_ros import __version__
from adaptive_ros.recording.schemas import normalise
from adaptive_ros.recording.schemas import ros2msg_schema
from adaptive_ros.recording.schemas import type_hash

_NEVER = '    sec: 9223372036\n    nsec: 854775807\n'


def qos_yaml(reliability: str = 'reliable', durability: str = 'volatile',
             history: str = 'keep_last', depth: int = 100) -> str:
    """Return an ``offered_qos_profiles`` entry in the YAML form rosbag2 (Jazzy) stores."""
    return (f'- history: {history}\n  depth: {depth}\n  reliability: {reliability}\n'
            f'  durability: {durability}\n  deadline:\n{_NEVER}  lifespan:\n{_NEVER}'
            f'  liveliness: automatic\n  liveliness_lease_duration:\n{_NEVER}'
            '  avoid_ros_namespace_conventions: false\n')


class Ros2McapWriter:
    """
    Append-only writer of one rosbag2-style MCAP file.

    ``chunk_size`` bounds what an unfinished file can lose: messages reach the
    disk a chunk at a time, so after a crash at most the last (unfinished)
    chunk is missing (doc/recording.md).
    """

    def __init__(self, path: str, chunk_size: int = 1 << 20, compression: str = 'zstd',
                 library: str = f'adaptive_ros {__version__}'):
        self.path = path
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        self._fh = open(path, 'wb')
        comp = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                'none': CompressionType.NONE}[compression]
        self._writer = Writer(self._fh, chunk_size=chunk_size, compression=comp)
        self._writer.start(profile='ros2', library=library)
        self._writer.add_metadata('rosbag2', {'ROS_DISTRO': 'jazzy'})
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._encoders: dict[str, object] = {}
        self._sequence: dict[str, int] = {}
        self._types: dict[str, str] = {}
        self.counts: dict[str, int] = {}
        self._finished = False

    def add_topic(self, topic: str, type_name: str, qos: str | None = None) -> None:
        """Register ``topic`` of ``type_name`` (idempotent)."""
        if topic in self._channels:
            return
        type_name = normalise(type_name)
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                type_name, 'ros2msg', ros2msg_schema(type_name).encode())
        metadata = {'offered_qos_profiles': qos or qos_yaml()}
        rihs = type_hash(type_name)
        if rihs is not None:
            metadata['topic_type_hash'] = rihs
        self._channels[topic] = self._writer.register_channel(
            topic, 'cdr', self._schemas[type_name], metadata)
        self._sequence[topic] = 0
        self.counts[topic] = 0
        self._types[topic] = type_name

    def write_raw(self, topic: str, data: bytes, log_time: int,
                  publish_time: int | None = None) -> None:
        """Write CDR bytes already serialised (from a raw subscription)."""
        self._writer.add_message(self._channels[topic], log_time=int(log_time), data=bytes(data),
                                 publish_time=int(log_time if publish_time is None
                                                  else publish_time),
                                 sequence=self._sequence[topic])
        self._sequence[topic] += 1
        self.counts[topic] += 1

    def encode(self, type_name: str, message: dict) -> bytes:
        """CDR bytes of ``message`` (a dict of fields) for ``type_name``."""
        type_name = normalise(type_name)
        if type_name not in self._encoders:
            self._encoders[type_name] = serialize_dynamic(
                type_name, ros2msg_schema(type_name))[type_name]
        return self._encoders[type_name](message)

    def write(self, topic: str, message: dict, log_time: int) -> None:
        """Encode ``message`` for the topic's type and write it."""
        self.write_raw(topic, self.encode(self._types[topic], message), log_time)

    def add_metadata(self, name: str, data: dict) -> None:
        self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})

    def flush(self) -> None:
        """End the chunk in progress and push everything to the file (bounds crash loss)."""
        if not self._finished:
            self._writer.flush()

    def finish(self) -> None:
        """Write the summary and footer; the file is complete after this."""
        if not self._finished:
            self._finished = True
            self._writer.finish()
            self._fh.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.finish()


def stamp(t_ns: int) -> dict:
    """builtin_interfaces/Time of integer nanoseconds."""
    return {'sec': int(t_ns // 1_000_000_000), 'nanosec': int(t_ns % 1_000_000_000)}


def stamp_ns(msg_stamp) -> int:
    return int(msg_stamp.sec) * 1_000_000_000 + int(msg_stamp.nanosec)


#: Metadata record holding the experiment file a run was made with (adaptive-ros-rerun reads it).
CONFIG_METADATA = 'adaptive_ros'


def read_metadata(path: str) -> dict:
    """Every metadata record of an MCAP file, by name."""
    from mcap.reader import make_reader
    with open(path, 'rb') as fh:
        return {m.name: dict(m.metadata) for m in make_reader(fh).iter_metadata()}


def read_messages(path: str, topics=None):
    """Yield (topic, log_time_ns, decoded message) from a ROS 2 MCAP file, in log-time order."""
    for m in read_ros2_messages(path, topics=topics):
        yield m.channel.topic, m.log_time_ns, m.ros_msg
