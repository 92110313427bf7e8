"""CDR for the loop's messages: what the nodes publish and take on every sample.

rclpy converts a Python message to CDR and back in C, field by field: here that is
about 4.5 of the 6 µs of a JointState publish and most of a take. The names of a
joint or signal list do not change from one sample to the next, so a writer keeps
the serialised message and rewrites only the stamp and the numbers in place, and a
reader decodes a names list once and recognises it by its bytes afterwards.

The encoding is plain CDR (XCDR1), what rmw_fastrtps and rmw_cyclonedds put on the
wire for these types and what rosbag2 records: a 4-byte encapsulation header, then
each primitive aligned to its size counted from the end of that header; a string is
a uint32 length (with its NUL) and the bytes; a sequence a uint32 count and the
elements. A reader handles little-endian CDR itself and hands any other
encapsulation to ``rclpy.serialization.deserialize_message``.
"""

from __future__ import annotations

import struct
from typing import NamedTuple, Sequence

import numpy as np

from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

_CDR_LE = b'\x00\x01\x00\x00'
_U32 = struct.Struct('<I')
_STAMP = struct.Struct('<iI')          # builtin_interfaces/Time: int32 sec, uint32 nanosec
_NS = 1_000_000_000


class MalformedMessage(ValueError):
    """Bytes that are not a serialised message of the expected type."""


def _align(offset: int, size: int) -> int:
    """``offset`` (from the start of the buffer) aligned for a primitive of ``size`` bytes.

    CDR counts alignment from the end of the 4-byte encapsulation header.
    """
    rel = offset - 4
    return offset + (-rel % size)


class _Template:
    """A serialised message built field by field, with the offsets of its number blocks."""

    def __init__(self):
        self.buf = bytearray(_CDR_LE)

    def pad(self, size: int) -> None:
        self.buf += bytes(_align(len(self.buf), size) - len(self.buf))

    def u32(self, value: int) -> None:
        self.pad(4)
        self.buf += _U32.pack(value)

    def string(self, text: str) -> None:
        data = text.encode('utf-8') + b'\0'
        self.u32(len(data))
        self.buf += data

    def stamp(self) -> int:
        self.pad(4)
        offset = len(self.buf)
        self.buf += bytes(_STAMP.size)
        return offset

    def doubles(self, count: int) -> int:
        """A sequence<float64> of ``count`` zeros; returns the offset of its first element."""
        self.u32(count)
        if count:
            self.pad(8)
        offset = len(self.buf)
        self.buf += bytes(8 * count)
        return offset


def _put_stamp(buf: bytearray, offset: int, t_ns: int) -> None:
    sec, nanosec = divmod(int(t_ns), _NS)
    try:
        _STAMP.pack_into(buf, offset, sec, nanosec)
    except struct.error:
        raise ValueError(f'stamp {t_ns} ns is outside builtin_interfaces/Time (int32 seconds)'
                         ) from None


class _Block:
    """``count`` float64 at ``offset`` of a template."""

    __slots__ = ('offset', 'count', 'struct')

    def __init__(self, offset: int, count: int):
        self.offset, self.count = offset, count
        self.struct = struct.Struct(f'<{count}d')

    def put(self, buf: bytearray, values, what: str) -> None:
        if isinstance(values, np.ndarray):
            data = values.astype('<f8', copy=False).tobytes()
            if len(data) != 8 * self.count:
                raise ValueError(f'{what}: {values.size} values for {self.count} slots')
            buf[self.offset:self.offset + len(data)] = data
            return
        try:
            self.struct.pack_into(buf, self.offset, *values)
        except struct.error as exc:
            raise ValueError(f'{what}: {exc} (values {list(values)}, {self.count} slots)'
                             ) from None


class JointStateWriter:
    """sensor_msgs/JointState with fixed ``name`` and array lengths, as CDR bytes.

    ``lengths`` = (len(position), len(velocity), len(effort)); each is 0 or
    len(names), as a joint_state_broadcaster or a command message has them.
    :meth:`pack` writes the stamp and the values in place and returns the message.
    """

    def __init__(self, names: Sequence[str], lengths: tuple[int, int, int],
                 frame_id: str = ''):
        t = _Template()
        self._stamp = t.stamp()
        t.string(frame_id)
        t.u32(len(names))
        for name in names:
            t.string(name)
        self.names = tuple(names)
        self._blocks = tuple(_Block(t.doubles(n), n) for n in lengths)
        self._buf = t.buf

    def pack(self, t_ns: int, position=(), velocity=(), effort=()) -> bytes:
        """The message stamped ``t_ns`` with these values (sequences of floats or arrays)."""
        buf = self._buf
        _put_stamp(buf, self._stamp, t_ns)
        p, v, e = self._blocks
        if p.count:
            p.put(buf, position, 'position')
        if v.count:
            v.put(buf, velocity, 'velocity')
        if e.count:
            e.put(buf, effort, 'effort')
        return bytes(buf)


class Float64ArrayWriter:
    """std_msgs/Float64MultiArray with an empty layout and ``count`` values, as CDR bytes."""

    def __init__(self, count: int):
        t = _Template()
        t.u32(0)                 # layout.dim: empty
        t.u32(0)                 # layout.data_offset
        self._block = _Block(t.doubles(count), count)
        self._buf = t.buf

    def pack(self, data) -> bytes:
        self._block.put(self._buf, data, 'data')
        return bytes(self._buf)


class ClockWriter:
    """rosgraph_msgs/Clock as CDR bytes."""

    def __init__(self):
        t = _Template()
        self._stamp = t.stamp()
        self._buf = t.buf

    def pack(self, t_ns: int) -> bytes:
        _put_stamp(self._buf, self._stamp, t_ns)
        return bytes(self._buf)


class JointStateView(NamedTuple):
    """The fields of a sensor_msgs/JointState the loop reads, as Python values."""

    stamp_ns: int
    name: tuple
    position: tuple
    velocity: tuple
    effort: tuple

    @classmethod
    def from_msg(cls, msg: JointState) -> 'JointStateView':
        s = msg.header.stamp
        return cls(int(s.sec) * _NS + int(s.nanosec), tuple(msg.name), tuple(msg.position),
                   tuple(msg.velocity), tuple(msg.effort))


_names_cache: dict[bytes, tuple] = {}


def _read_u32(data, offset: int) -> tuple[int, int]:
    offset = _align(offset, 4)
    return _U32.unpack_from(data, offset)[0], offset + 4


def _read_doubles(data, offset: int) -> tuple[tuple, int]:
    count, offset = _read_u32(data, offset)
    if not count:
        return (), offset
    offset = _align(offset, 8)
    end = offset + 8 * count
    if end > len(data):
        raise struct.error(f'{count} doubles past the end')
    return struct.unpack_from(f'<{count}d', data, offset), end


def _read_names(data, offset: int) -> tuple[tuple, int]:
    count, offset = _read_u32(data, offset)
    start = offset
    lengths = []
    for _ in range(count):
        length, offset = _read_u32(data, offset)
        lengths.append(length)
        offset += length
    if offset > len(data):
        raise struct.error('names past the end')
    key = bytes(data[start:offset])
    names = _names_cache.get(key)
    if names is None:
        names, o = [], start
        for length in lengths:
            o = _align(o, 4) + 4
            names.append(bytes(data[o:o + length - 1]).decode('utf-8'))
            o += length
        names = tuple(names)
        if len(_names_cache) < 256:        # a few distinct lists in practice
            _names_cache[key] = names
    return names, offset


def read_joint_state(data: bytes) -> JointStateView:
    """A serialised sensor_msgs/JointState as a :class:`JointStateView`.

    Raises :class:`MalformedMessage` for bytes that are not one.
    """
    if data[:2] != _CDR_LE[:2]:
        return JointStateView.from_msg(_deserialize(data, JointState))
    try:
        sec, nanosec = _STAMP.unpack_from(data, 4)
        length, offset = _read_u32(data, 12)          # header.frame_id
        names, offset = _read_names(data, offset + length)
        position, offset = _read_doubles(data, offset)
        velocity, offset = _read_doubles(data, offset)
        effort, offset = _read_doubles(data, offset)
    except (struct.error, UnicodeDecodeError) as exc:
        raise MalformedMessage(f'not a sensor_msgs/JointState ({len(data)} bytes): {exc}'
                               ) from None
    return JointStateView(sec * _NS + nanosec, names, position, velocity, effort)


def read_clock(data: bytes) -> int:
    """A serialised rosgraph_msgs/Clock: its time in nanoseconds."""
    if data[:2] != _CDR_LE[:2]:
        s = _deserialize(data, Clock).clock
        return int(s.sec) * _NS + int(s.nanosec)
    try:
        sec, nanosec = _STAMP.unpack_from(data, 4)
    except struct.error as exc:
        raise MalformedMessage(f'not a rosgraph_msgs/Clock ({len(data)} bytes): {exc}'
                               ) from None
    return sec * _NS + nanosec


def _deserialize(data: bytes, msg_type):
    from rclpy.serialization import deserialize_message
    try:
        return deserialize_message(data, msg_type)
    except Exception as exc:          # rclpy raises RuntimeError or its own RCLError
        raise MalformedMessage(f'not a {msg_type.__name__}: {exc}') from None
