"""The reference generator's lock-step publishing: lookahead, retries, time going back."""

import pytest
import rclpy
from rosgraph_msgs.msg import Clock as ClockMsg

from adaptive_ros.config import load_experiment
from adaptive_ros.nodes.common import to_ns, to_stamp
from adaptive_ros.nodes.reference_generator import ReferenceGenerator
from conftest import CONFIG
from ros_helpers import new_domain_id

DT = 100_000                       # sample_period_ns of flexible_joint.yaml


@pytest.fixture(params=[0, 1, 2])
def generator(request):
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=new_domain_id(), args=[
        '--ros-args', '--params-file', f'{CONFIG}/flexible_joint.yaml',
        '-p', f'lookahead:={request.param}'])
    node = ReferenceGenerator(context=context)
    node.sent = []
    node.pub.publish = lambda msg: node.sent.append((to_ns(msg.header.stamp),
                                                     list(msg.position)))
    yield node, request.param
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def ticks(node, ks):
    """Stamps (in samples) published on each tick of ``ks``."""
    out = []
    for k in ks:
        node.sent.clear()
        node.on_clock(ClockMsg(clock=to_stamp(k * DT)))
        out.append([t // DT for t, _ in node.sent])
    return out


def test_each_sample_once_and_ahead_by_lookahead(generator):
    node, ahead = generator
    got = ticks(node, range(6))
    assert got[0] == list(range(ahead + 1))
    assert got[1:] == [[k + ahead] for k in range(1, 6)]


def test_a_retry_publishes_its_own_sample_again_and_time_going_back_starts_over(generator):
    node, ahead = generator
    got = ticks(node, [0, 1, 1, 2, 0, 9])
    assert got[2] == [1]                                  # the simulator's retry of t_1
    assert got[3] == [2 + ahead]
    assert got[4] == list(range(ahead + 1))               # a restarted simulator
    assert got[5] == list(range(9, 10 + ahead))           # a jump forward


def test_values_are_the_reference_at_their_own_stamp(generator):
    node, _ = generator
    node.on_clock(ClockMsg(clock=to_stamp(0)))
    _, trajectory, _ = load_experiment(f'{CONFIG}/flexible_joint.yaml').build()
    assert node.sent
    for t_ns, values in node.sent:
        assert values == trajectory.sample(t_ns * 1e-9).tolist()
