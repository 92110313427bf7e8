"""
nodes.cdr against rclpy.

What the writers produce is what rclpy reads and what a typed publisher puts on the wire, byte for
byte; what rclpy writes, the readers read.
"""

import math
import struct
import time

import numpy as np
import pytest
import rclpy
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from adaptive_ros.nodes.cdr import ClockWriter
from adaptive_ros.nodes.cdr import Float64ArrayWriter
from adaptive_ros.nodes.cdr import JointStateReader
from adaptive_ros.nodes.cdr import JointStateView
from adaptive_ros.nodes.cdr import JointStateWriter
from adaptive_ros.nodes.cdr import MalformedMessage
from adaptive_ros.nodes.cdr import read_clock
from adaptive_ros.nodes.cdr import read_joint_state
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_stamp
from ros_helpers import InProcess

# (names, (len position, len velocity, len effort), frame_id): string lengths of every
# residue mod 4, empty arrays before and after full ones, non-ASCII names
CASES = [
    (['link', 'motor'], (2, 2, 2), ''),
    (['link'], (1, 1, 1), 'base'),
    (['motor'], (0, 0, 1), ''),
    (['a', 'bb', 'ccc', 'dddd', 'eeeee'], (5, 0, 0), 'x'),
    (['abcdef'], (0, 1, 0), 'abc'),
    ([], (0, 0, 0), ''),
    (['gelenk_ü', '关节'], (2, 0, 2), 'ß'),
]
STAMPS = [0, 1, 999_999_999, 1_000_000_000, 15_000 * 100_000, -1, -1_500_000_000,
          (2**31 - 1) * 10**9 + 999_999_999, -(2**31) * 10**9]


def values(lengths, seed=0):
    rng = np.random.default_rng(seed)
    return [rng.standard_normal(n) for n in lengths]


def as_msg(names, lengths, frame_id, t_ns, arrays) -> JointState:
    msg = JointState(name=list(names), position=arrays[0].tolist(),
                     velocity=arrays[1].tolist(), effort=arrays[2].tolist())
    msg.header.stamp = to_stamp(t_ns)
    msg.header.frame_id = frame_id
    return msg


@pytest.mark.parametrize('names, lengths, frame_id', CASES)
@pytest.mark.parametrize('t_ns', STAMPS)
def test_joint_state_writer_is_read_back_by_rclpy(names, lengths, frame_id, t_ns):
    arrays = values(lengths)
    data = JointStateWriter(names, lengths, frame_id).pack(t_ns, *arrays)
    assert deserialize_message(data, JointState) == as_msg(names, lengths, frame_id, t_ns,
                                                           arrays)


@pytest.mark.parametrize('names, lengths, frame_id', CASES)
@pytest.mark.parametrize('t_ns', STAMPS)
def test_reader_reads_what_rclpy_writes(names, lengths, frame_id, t_ns):
    arrays = values(lengths, seed=1)
    view = read_joint_state(serialize_message(as_msg(names, lengths, frame_id, t_ns, arrays)))
    assert view == JointStateView(t_ns, tuple(names), *(tuple(a.tolist()) for a in arrays))


def test_reader_reads_as_the_full_parse_whatever_came_before():
    # One reader over every case in turn, each repeated (its fast path), and rclpy's bytes.
    read = JointStateReader()
    for k in range(3):
        for names, lengths, frame_id in CASES:
            for seed in range(3):
                arrays = values(lengths, seed=seed)
                t_ns = STAMPS[(k + seed) % len(STAMPS)]
                for data in (JointStateWriter(names, lengths, frame_id).pack(t_ns, *arrays),
                             serialize_message(as_msg(names, lengths, frame_id, t_ns, arrays))):
                    assert read(data) == read_joint_state(data)


def test_reader_checks_the_counts_of_a_layout_of_the_same_size():
    position, effort = JointStateWriter(['a', 'b'], (2, 0, 0)), \
        JointStateWriter(['a', 'b'], (0, 0, 2))
    p, e = position.pack(1, [1.0, 2.0]), effort.pack(2, effort=[3.0, 4.0])
    assert len(p) == len(e)                     # same names, same size, other counts
    read = JointStateReader()
    assert read(p) == read(p) == JointStateView(1, ('a', 'b'), (1.0, 2.0), (), ())
    assert read(e) == JointStateView(2, ('a', 'b'), (), (), (3.0, 4.0))


def test_reader_rejects_what_it_cannot_read_and_reads_on():
    read = JointStateReader()
    good = JointStateWriter(['link'], (1, 1, 1)).pack(5, [1.0], [2.0], [3.0])
    assert read(good).position == (1.0,)
    with pytest.raises(MalformedMessage):
        read(good[:-4])
    assert read(good) == JointStateView(5, ('link',), (1.0,), (2.0,), (3.0,))


def test_writer_takes_lists_and_arrays_alike_and_keeps_every_bit():
    w = JointStateWriter(['a', 'b'], (2, 2, 2))
    odd = [math.nan, -0.0]
    from_list = w.pack(7, odd, [math.inf, -math.inf], [5e-324, 1e308])
    from_arrays = w.pack(7, np.array(odd), np.array([math.inf, -math.inf]),
                         np.array([5e-324, 1e308], dtype=np.float64))
    assert from_list == from_arrays
    view = read_joint_state(from_list)
    assert struct.pack('<2d', *view.position) == struct.pack('<2d', *odd)
    assert view.velocity == (math.inf, -math.inf) and view.effort == (5e-324, 1e308)


def test_each_pack_is_a_message_of_its_own():
    w = JointStateWriter(['a'], (1, 0, 0))
    first, second = w.pack(1, [1.0]), w.pack(2, [2.0])
    assert read_joint_state(first).position == (1.0,)
    assert read_joint_state(second) == JointStateView(2, ('a',), (2.0,), (), ())


def test_writer_refuses_wrong_lengths_and_stamps():
    w = JointStateWriter(['a', 'b'], (2, 0, 0))
    with pytest.raises(ValueError, match='position'):
        w.pack(0, [1.0])
    with pytest.raises(ValueError, match='position'):
        w.pack(0, np.zeros(3))
    with pytest.raises(ValueError, match='int32'):
        w.pack(2**31 * 10**9, [1.0, 2.0])
    with pytest.raises(ValueError, match='data'):
        Float64ArrayWriter(1).pack([1.0, 2.0])


@pytest.mark.parametrize('count', [0, 1, 4])
def test_float64_array_writer_is_read_back_by_rclpy(count):
    data = np.arange(count) - 1.5
    msg = deserialize_message(Float64ArrayWriter(count).pack(data), Float64MultiArray)
    assert list(msg.data) == data.tolist() and list(msg.layout.dim) == [] and \
        msg.layout.data_offset == 0


@pytest.mark.parametrize('t_ns', STAMPS)
def test_clock_both_ways(t_ns):
    assert deserialize_message(ClockWriter().pack(t_ns), Clock) == Clock(clock=to_stamp(t_ns))
    assert read_clock(serialize_message(Clock(clock=to_stamp(t_ns)))) == t_ns


def test_big_endian_is_read_through_rclpy():
    assert read_clock(b'\x00\x00\x00\x00' + struct.pack('>iI', 5, 7)) == 5_000_000_007
    be = (b'\x00\x00\x00\x00' + struct.pack('>iII', 1, 2, 1) + bytes(4)   # stamp, frame_id ''
          + struct.pack('>II', 1, 2) + b'a\x00' + bytes(2)                # name ['a']
          + struct.pack('>I', 1) + struct.pack('>d', 2.5)                 # position [2.5]
          + struct.pack('>II', 0, 0))                                     # velocity, effort
    assert read_joint_state(be) == JointStateView(1_000_000_002, ('a',), (2.5,), (), ())


@pytest.mark.parametrize('data', [
    b'', b'\x00\x01', b'\x00\x01\x00\x00\x01',
    JointStateWriter(['link', 'motor'], (2, 2, 2)).pack(0, [1.0] * 2, [1.0] * 2, [1.0] * 2)[:-1],
    JointStateWriter(['link', 'motor'], (2, 2, 2)).pack(0, [1.0] * 2, [1.0] * 2, [1.0] * 2)[:30],
    b'\x00\x01\x00\x00' + bytes(8) + struct.pack('<I', 2**31) + bytes(8),   # frame_id too long
    b'\x00\x01\x00\x00' + bytes(8) + struct.pack('<II', 1, 0) + struct.pack('<I', 2**32 - 1),
    b'\x00\x01\x00\x00' + bytes(8) + struct.pack('<II', 1, 0) + struct.pack('<II', 1, 0)
    + bytes(12),                                                   # a name without its NUL
    b'\x00\x01\x00\x00' + bytes(8) + struct.pack('<II', 1, 0) + struct.pack('<II', 1, 2)
    + b'\xff\x00' + bytes(14),                                     # a name not UTF-8
])
def test_unreadable_bytes_raise_malformed(data):
    with pytest.raises(MalformedMessage):
        read_joint_state(data)


def test_unreadable_clock_raises_malformed():
    with pytest.raises(MalformedMessage):
        read_clock(b'\x00\x01\x00\x00\x01')


def test_on_the_wire_the_writers_equal_a_typed_publisher():
    # A raw subscription gets the same bytes from a typed rclpy publisher and a writer.
    ros = InProcess(None)
    try:
        node = ros.add(rclpy.create_node('cdr_wire', context=ros.context))
        got = {}
        pubs = {}
        for topic, msg_type in (('js', JointState), ('fwd', Float64MultiArray),
                                ('clock', Clock)):
            got[topic] = []
            pubs[topic] = node.create_publisher(msg_type, topic, QOS)
            node.create_subscription(msg_type, topic, got[topic].append, QOS, raw=True)
        ros.start()
        deadline = time.monotonic() + 10.0
        while any(p.get_subscription_count() < 1 for p in pubs.values()):
            assert time.monotonic() < deadline, 'subscriptions never matched'
            time.sleep(0.01)
        sent = []
        for names, lengths, frame_id in CASES:
            arrays = values(lengths, seed=2)
            sent.append(('js', as_msg(names, lengths, frame_id, 123_456_789_012, arrays),
                         JointStateWriter(names, lengths, frame_id).pack(
                             123_456_789_012, *arrays)))
        sent.append(('fwd', Float64MultiArray(data=[1.0, -2.0]),
                     Float64ArrayWriter(2).pack([1.0, -2.0])))
        sent.append(('clock', Clock(clock=to_stamp(-5)), ClockWriter().pack(-5)))
        for topic, msg, data in sent:
            pubs[topic].publish(msg)
            pubs[topic].publish(data)
        deadline = time.monotonic() + 10.0
        while sum(map(len, got.values())) < 2 * len(sent):
            assert time.monotonic() < deadline, 'messages lost'
            time.sleep(0.01)
        for topic in got:
            received = got[topic]
            assert received[0::2] == received[1::2], topic
        assert received == [ClockWriter().pack(-5)] * 2
    finally:
        ros.close()
