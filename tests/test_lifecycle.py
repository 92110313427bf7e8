"""
The managed bring-up.

The controller and the simulator as lifecycle nodes, driven through their standard ~/change_state
services from another process.
"""

import time

import numpy as np
import pytest
from rclpy.node import Node
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from adaptive_ros.nodes.common import QOS
from adaptive_ros.tools.lifecycle import LifecycleClient
from conftest import CONFIG
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_parameters
from ros_helpers import node_process
from ros_helpers import one_link_sample

MANAGED = node_parameters({'adaptive_controller': {'autostart': False,
                                                   'watchdog_timeout': 0.0},
                           'plant_simulator': {'autostart': False}})


class Probe(Node):
    """Publishes one-link samples and keeps the efforts the controller answers."""

    def __init__(self, context):
        super().__init__('probe', context=context)
        keep_all = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                              reliability=ReliabilityPolicy.RELIABLE)
        self.efforts = []
        self.create_subscription(JointState, 'effort_command', self.efforts.append, keep_all,
                                 raw=True)
        self.pub_states = self.create_publisher(JointState, 'joint_states', QOS)
        self.pub_reference = self.create_publisher(JointState, 'reference', QOS)
        self.k = 0

    def send(self, q: float = 0.01) -> None:
        ref, js = one_link_sample(self.k * 100_000, q)
        self.k += 1
        self.pub_reference.publish(ref)
        self.pub_states.publish(js)

    def received(self) -> list:
        return [list(deserialize_message(d, JointState).effort) for d in self.efforts]


def settle(probe, samples: int = 5, wait: float = 0.5) -> list:
    """Send ``samples`` samples and return the efforts answered since."""
    before = len(probe.efforts)
    for _ in range(samples):
        probe.send()
        time.sleep(0.02)
    time.sleep(wait)
    return probe.received()[before:]


@pytest.fixture
def managed_controller():
    domain = new_domain_id()
    proc = node_process('adaptive_controller', '--params-file', f'{CONFIG}/one_link.yaml',
                        *MANAGED, domain_id=domain)
    ros = InProcess(domain)
    probe = ros.add(Probe(ros.context))
    ros.start()
    client = LifecycleClient(domain)
    try:
        yield client, probe, proc
    finally:
        client.close()
        ros.close()
        proc.terminate()
        print(proc.communicate(timeout=15)[0].decode())


def matched(probe, limit: float = 10.0) -> None:
    """Wait until the controller's subscriptions (made by configure) match the probe."""
    deadline = time.monotonic() + limit
    while probe.pub_states.get_subscription_count() < 1 or \
            probe.pub_reference.get_subscription_count() < 1:
        assert time.monotonic() < deadline, 'the controller never subscribed'
        time.sleep(0.05)


def test_every_transition_and_no_effort_unless_active(managed_controller):
    client, probe, proc = managed_controller
    node = '/adaptive_controller'
    assert client.state(node) == 'unconfigured'
    assert client.change(node, 'configure') and client.state(node) == 'inactive'
    matched(probe)
    # the subscriptions exist once configured, but an inactive controller answers nothing
    assert settle(probe) == []
    assert client.change(node, 'activate') and client.state(node) == 'active'
    answered = settle(probe)
    assert len(answered) == 5 and answered[-1] != [0.0]      # adapting: K moved off zero
    assert client.change(node, 'deactivate') and client.state(node) == 'inactive'
    time.sleep(0.3)
    assert probe.received()[-1] == [0.0]                    # the safe effort, once
    assert settle(probe) == []                              # then nothing
    assert client.change(node, 'activate')
    resumed = settle(probe, samples=1)
    # from the parameters held, not the initial ones (which give u = 0 at the first sample)
    assert len(resumed) == 1 and resumed[0] != [0.0]
    assert client.change(node, 'deactivate') and client.change(node, 'cleanup')
    assert client.state(node) == 'unconfigured'
    assert settle(probe) == []
    # released: its subscriptions and services are gone
    assert probe.pub_states.get_subscription_count() == 0
    assert '/adaptive_controller/reset' not in dict(probe.get_service_names_and_types())
    # configured again after the cleanup: the same parameters, the initial adaptive state
    assert client.change(node, 'configure') and client.change(node, 'activate')
    matched(probe)
    again = settle(probe, samples=1)
    assert again == [[0.0]]                                 # K(0) = 0: u(0) = 0
    assert client.change(node, 'deactivate') and client.change(node, 'shutdown')
    assert client.state(node) == 'finalized'


def test_transitions_requested_at_once_are_taken_in_turn(managed_controller):
    # change_in_turn sends them all before any answer: the node takes them in the order sent
    # (out of order, activate before configure is no transition of the state machine, and
    # rclpy's lifecycle node answers that with an exception, not a response)
    client, probe, _ = managed_controller
    node = '/adaptive_controller'
    assert client.change_in_turn(node, ['configure', 'activate', 'deactivate',
                                        'activate']) == [True, True, True, True]
    assert client.state(node) == 'active'
    matched(probe)
    assert len(settle(probe, samples=1)) == 1                # answering


def test_a_bad_configuration_is_refused_and_the_node_stays_unconfigured():
    domain = new_domain_id()
    bad = node_parameters({'adaptive_controller': {'R': [1.0, 2.0, 2.0, 1.0]}})
    proc = node_process('adaptive_controller', '--params-file', f'{CONFIG}/one_link.yaml',
                        *MANAGED, *bad, domain_id=domain)
    client = LifecycleClient(domain)
    try:
        assert client.state('/adaptive_controller') == 'unconfigured'
        assert client.change('/adaptive_controller', 'configure') is False
        assert client.state('/adaptive_controller') == 'unconfigured'
    finally:
        client.close()
        proc.terminate()
        out = proc.communicate(timeout=15)[0].decode()
    lines = [line for line in out.splitlines() if 'bad configuration' in line]
    assert len(lines) == 1 and 'adaptive_controller.R' in lines[0] and \
        'positive definite' in lines[0] and 'still unconfigured' in lines[0]


def test_the_simulator_runs_only_while_active():
    # A managed simulator (one_link, lock-step, the test's controller and reference: none)
    # publishes nothing until active, and holds its samples while inactive.
    domain = new_domain_id()
    solo = node_parameters({'plant_simulator': {'min_subscribers': 1,
                                                'min_clock_subscribers': 0,
                                                'command_timeout': 30.0}})
    proc = node_process('plant_simulator', '--params-file', f'{CONFIG}/one_link.yaml',
                        *MANAGED, *solo, domain_id=domain)
    ros = InProcess(domain)

    class Answerer(Node):
        """Answers each state with zero effort at its stamp, as a controller would."""

        def __init__(self, context):
            super().__init__('answerer', context=context)
            self.stamps = []
            self.pub = self.create_publisher(JointState, 'effort_command', QOS)
            self.create_subscription(JointState, 'joint_states', self.on_state, QOS)

        def on_state(self, msg):
            self.stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
            self.pub.publish(JointState(header=msg.header, name=['link'], effort=[0.0]))

    answerer = ros.add(Answerer(ros.context))
    ros.start()
    client = LifecycleClient(domain)
    try:
        node = '/plant_simulator'
        assert client.change(node, 'configure')
        time.sleep(1.0)
        assert answerer.stamps == []
        assert client.change(node, 'activate')
        time.sleep(1.0)
        assert client.change(node, 'deactivate')
        time.sleep(0.3)
        paused = len(answerer.stamps)
        time.sleep(0.5)
        assert paused > 10 and len(answerer.stamps) == paused
        stamps = np.array(answerer.stamps)
        assert np.all(np.diff(stamps) > 0) and stamps[0] == 0
        assert client.change(node, 'activate')
        time.sleep(0.5)
        more = np.array(answerer.stamps)
        # resumed where it stopped: the next sample (or the paused one published again)
        assert len(more) > paused and more[paused] in (stamps[-1], stamps[-1] + 100_000)
    finally:
        client.close()
        ros.close()
        proc.terminate()
        proc.wait(timeout=15)
