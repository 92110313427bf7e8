"""
The reference generator in real time: its time from its start, or from ~/start.

With ``wait_for_start`` the generator publishes the t = 0 sample (the two-link arm's start
pose, at rest) until ~/start is called, through the real service; from the call on it
publishes the trajectory from t = 0, so a move begins when the robot is ready.
"""

import time

import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from adaptive_ros.config import load_experiment
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.nodes.reference_generator import ReferenceGenerator
from conftest import CONFIG
from ros_helpers import init_in_process
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_parameters

FILE = f'{CONFIG}/two_link.yaml'


def generator(ros, **settings):
    args = ['--ros-args', '--params-file', FILE,
            *node_parameters({'reference_generator': {'mode': 'real_time', **settings}})]
    context = rclpy.Context()
    if ros is None:
        init_in_process(context, args)
    else:
        rclpy.init(context=context, domain_id=ros, args=args)
    node = ReferenceGenerator(context=context)
    published = []
    node.pub.publisher.publish = lambda data: published.append(
        (time.monotonic(), deserialize_message(data, JointState)))
    return node, context, published


def spin_for(node, context, seconds):
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)
    executor.remove_node(node)
    executor.shutdown()


def test_it_waits_at_t_zero_until_started_then_runs_from_the_call():
    domain = new_domain_id()
    node, context, published = generator(domain, wait_for_start=True)
    reference = load_experiment(FILE).build()[1]
    try:
        spin_for(node, context, 0.3)
        assert len(published) > 100
        start_pose = reference.sample(0.0)
        assert all(list(m.position) == list(start_pose) for _, m in published)   # at rest
        ros = InProcess(domain)
        client_node = ros.add(Node('starter', context=ros.context))
        client = client_node.create_client(Trigger, '/reference_generator/start')
        ros.start()
        try:
            deadline = time.monotonic() + 10
            assert client.wait_for_service(timeout_sec=10)
            before = time.time_ns()                # the node's clock is the system's
            future = client.call_async(Trigger.Request())
            while not future.done():               # the generator's own spin answers it
                spin_for(node, context, 0.02)
                assert time.monotonic() < deadline
            after = time.time_ns()
            assert future.result().success
            started = to_ns_from(future.result().message)
            assert before <= started <= after                   # t = 0 is the call
            count = len(published)
            spin_for(node, context, 0.5)
        finally:
            ros.close()
        later = [m for _, m in published[count:]]
        assert later, 'nothing published after ~/start'
        for m in later:                            # the trajectory from the call on
            t = (to_ns(m.header.stamp) - started) * 1e-9
            np.testing.assert_allclose(m.position, reference.sample(t), rtol=0, atol=1e-12)
        assert later[-1].position[0] > start_pose[0] + 1e-3          # it moves
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_without_waiting_it_runs_from_its_start():
    node, context, published = generator(None)
    reference = load_experiment(FILE).build()[1]
    try:
        spin_for(node, context, 0.3)
        t0 = node.t0_ns
        for _, m in published:
            t = (to_ns(m.header.stamp) - t0) * 1e-9
            np.testing.assert_allclose(m.position, reference.sample(t), rtol=0, atol=1e-12)
        assert published[-1][1].position[0] > reference.sample(0.0)[0]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def to_ns_from(message: str) -> int:
    return int(message.split()[2])
