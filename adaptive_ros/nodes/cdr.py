"""
CDR for the loop's messages: what the nodes publish and take on every sample.

rclpy converts a Python message to CDR and back in C, field by field: here that is
about 4.5 of the 6 µs of a JointState publish and 10 of the 11 µs of a take. The
names of a joint or signal list do not change from one sample to the next, so a
writer keeps the serialised message and rewrites only the stamp and the numbers in
place, and a :class:`JointStateReader` that has seen a topic's layout once reads the
next message of that layout with one precompiled unpack.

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
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

_CDR_LE = b'\x00\x01\x00\x00'
_LE = _CDR_LE[:2]                      # encapsulation kind CDR_LE; bytes 2-3 are options
_U32 = struct.Struct('<I')
_STAMP = struct.Struct('<iI')          # builtin_interfaces/Time: int32 sec, uint32 nanosec
_NS = 1_000_000_000


class MalformedMessage(ValueError):
    """Bytes that are not a serialised message of the expected type."""


def _align(offset: int, size: int) -> int:
    """
    ``offset`` (from the start of the buffer) aligned for a primitive of ``size`` bytes.

    CDR counts alignment from the end of the 4-byte encapsulation header.
    """
    rel = offset - 4
    return offset + (-rel % size)


class _Template:
    """A serialised message built field by field (all values zero)."""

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

    def arrays(self, counts: Sequence[int]) -> tuple[int, struct.Struct]:
        """
        Sequences<float64> of ``counts`` zeros to the end of the message.

        Returns where the first count is and a Struct that packs counts and values
        from there on, pads included (zeros, as in the template).
        """
        self.pad(4)
        start, fmt = len(self.buf), ['<']
        for count in counts:
            self.u32(count)
            fmt.append('I')
            if count:
                before = len(self.buf)
                self.pad(8)
                fmt.append(f'{len(self.buf) - before}x{count}d')
                self.buf += bytes(8 * count)
        return start, struct.Struct(''.join(fmt))


def _put_stamp(buf: bytearray, offset: int, t_ns: int) -> None:
    sec, nanosec = divmod(int(t_ns), _NS)
    try:
        _STAMP.pack_into(buf, offset, sec, nanosec)
    except struct.error:
        raise ValueError(f'stamp {t_ns} ns is outside builtin_interfaces/Time (int32 seconds)'
                         ) from None


def _wrong_values(names: Sequence[str], counts: Sequence[int], arrays, exc=None) -> ValueError:
    for name, count, values in zip(names, counts, arrays):
        if len(values) != count:
            return ValueError(f'{name}: {len(values)} values for {count} slots')
    return ValueError(f'{", ".join(names)}: not float64 values ({exc})')


class JointStateWriter:
    """
    sensor_msgs/JointState with fixed ``name`` and array lengths, as CDR bytes.

    ``lengths`` = (len(position), len(velocity), len(effort)); each is 0 or
    len(names), as a joint_state_broadcaster or a command message has them.
    :meth:`pack` writes the stamp and the values in place and returns the message.
    """

    _FIELDS = ('position', 'velocity', 'effort')

    def __init__(self, names: Sequence[str], lengths: tuple[int, int, int],
                 frame_id: str = ''):
        t = _Template()
        self._stamp = t.stamp()
        t.string(frame_id)
        t.u32(len(names))
        for name in names:
            t.string(name)
        self.names, self.lengths = tuple(names), tuple(lengths)
        self._tail_at, self._tail = t.arrays(lengths)
        self._buf = t.buf

    def pack(self, t_ns: int, position=(), velocity=(), effort=()) -> bytes:
        """Return the message stamped ``t_ns`` with these values (float sequences or arrays)."""
        buf = self._buf
        _put_stamp(buf, self._stamp, t_ns)
        p, v, e = self.lengths
        # floats from an array: unpacking the array itself would make a NumPy scalar each
        if type(position) is np.ndarray:
            position = position.tolist()
        if type(velocity) is np.ndarray:
            velocity = velocity.tolist()
        if type(effort) is np.ndarray:
            effort = effort.tolist()
        if len(position) != p or len(velocity) != v or len(effort) != e:
            raise _wrong_values(self._FIELDS, self.lengths, (position, velocity, effort))
        try:
            self._tail.pack_into(buf, self._tail_at, p, *position, v, *velocity, e, *effort)
        except struct.error as exc:
            raise _wrong_values(self._FIELDS, self.lengths, (position, velocity, effort), exc
                                ) from None
        return bytes(buf)


class Float64ArrayWriter:
    """std_msgs/Float64MultiArray with an empty layout and ``count`` values, as CDR bytes."""

    def __init__(self, count: int):
        t = _Template()
        t.u32(0)                 # layout.dim: empty
        t.u32(0)                 # layout.data_offset
        self.count = count
        self._tail_at, self._tail = t.arrays([count])
        self._buf = t.buf

    def pack(self, data) -> bytes:
        if type(data) is np.ndarray:
            data = data.tolist()
        if len(data) != self.count:
            raise _wrong_values(('data',), (self.count,), (data,))
        try:
            self._tail.pack_into(self._buf, self._tail_at, self.count, *data)
        except struct.error as exc:
            raise _wrong_values(('data',), (self.count,), (data,), exc) from None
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
    names = []
    for _ in range(count):
        length, offset = _read_u32(data, offset)
        end = offset + length
        if not length or end > len(data):
            raise struct.error('a name without its NUL, or past the end')
        names.append(bytes(data[offset:end - 1]).decode('utf-8'))
        offset = end
    return tuple(names), offset


def _parse_joint_state(data: bytes) -> tuple[JointStateView, int, tuple]:
    """Return the view, the end of the names and the three (count offset, count) of the arrays."""
    try:
        sec, nanosec = _STAMP.unpack_from(data, 4)
        length, offset = _read_u32(data, 12)          # header.frame_id
        names, names_end = _read_names(data, offset + length)
        arrays, blocks, offset = [], [], names_end
        for _ in range(3):                            # position, velocity, effort
            blocks.append(_align(offset, 4))
            values, offset = _read_doubles(data, offset)
            arrays.append(values)
    except (struct.error, UnicodeDecodeError) as exc:
        raise MalformedMessage(f'not a sensor_msgs/JointState ({len(data)} bytes): {exc}'
                               ) from None
    view = JointStateView(sec * _NS + nanosec, names, *arrays)
    return view, names_end, tuple(zip(blocks, map(len, arrays)))


def frame_id(data: bytes) -> str:
    """Return header.frame_id of a serialised message with a std_msgs/Header first."""
    if data[:2] != _LE:
        return _deserialize(data, JointState).header.frame_id
    try:
        length, offset = _read_u32(data, 12)
        if not length or offset + length > len(data):
            raise struct.error('a frame_id without its NUL, or past the end')
        return bytes(data[offset:offset + length - 1]).decode('utf-8')
    except (struct.error, UnicodeDecodeError) as exc:
        raise MalformedMessage(f'no header ({len(data)} bytes): {exc}') from None


def read_joint_state(data: bytes) -> JointStateView:
    """
    Return a serialised sensor_msgs/JointState as a :class:`JointStateView`.

    Raises :class:`MalformedMessage` for bytes that are not one.
    """
    if data[:2] != _LE:
        return JointStateView.from_msg(_deserialize(data, JointState))
    return _parse_joint_state(data)[0]


class JointStateReader:
    """
    :func:`read_joint_state` for one topic, fast for the layout it saw last.

    A message of the same length whose frame_id and names are the same bytes as the
    last one's has its numbers where that one had them: one precompiled unpack reads
    stamp, counts and values, and the counts are checked against the layout's.
    """

    def __init__(self):
        self._size = -1
        self._prefix = b''
        self._names_end = 0
        self._names = ()
        self._struct = None
        self._counts = ()
        self._count_at = ()
        self._slices = ()

    def __call__(self, data: bytes) -> JointStateView:
        if data[:2] != _LE:
            return read_joint_state(data)
        if len(data) == self._size and data[12:self._names_end] == self._prefix:
            f = self._struct.unpack_from(data, 4)
            i, j, k = self._count_at
            if (f[i], f[j], f[k]) == self._counts:
                (a, b), (c, d), (e, g) = self._slices
                return JointStateView(f[0] * _NS + f[1], self._names, f[a:b], f[c:d], f[e:g])
        view, names_end, blocks = _parse_joint_state(data)
        self._learn(data, view, names_end, blocks)
        return view

    def _learn(self, data: bytes, view: JointStateView, names_end: int, blocks) -> None:
        """Learn the unpack of ``data``'s layout: stamp, then each array's count and values."""
        fmt, offset, slices, index = ['<iI', f'{names_end - 12}x'], names_end, [], 2
        for count_at, count in blocks:
            fmt.append(f'{count_at - offset}xI')
            offset, index = count_at + 4, index + 1
            if count:
                data_at = _align(offset, 8)
                fmt.append(f'{data_at - offset}x{count}d')
                offset = data_at + 8 * count
            slices.append((index, index + count))
            index += count
        self._struct = struct.Struct(''.join(fmt))
        self._size, self._names_end = len(data), names_end
        self._prefix, self._names = bytes(data[12:names_end]), view.name
        self._counts = tuple(count for _, count in blocks)
        self._count_at = tuple(start - 1 for start, _ in slices)    # each count precedes
        self._slices = tuple(slices)


def read_clock(data: bytes) -> int:
    """Return a serialised rosgraph_msgs/Clock: its time in nanoseconds."""
    if data[:2] != _LE:
        s = _deserialize(data, Clock).clock
        return int(s.sec) * _NS + int(s.nanosec)
    try:
        sec, nanosec = _STAMP.unpack_from(data, 4)
    except struct.error as exc:
        raise MalformedMessage(f'not a rosgraph_msgs/Clock ({len(data)} bytes): {exc}'
                               ) from None
    return sec * _NS + nanosec


def _deserialize(data: bytes, msg_type):
    try:
        return deserialize_message(data, msg_type)
    except Exception as exc:          # rclpy raises RuntimeError or its own RCLError
        raise MalformedMessage(f'not a {msg_type.__name__}: {exc}') from None
