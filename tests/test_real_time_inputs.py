"""
A loop that falls behind its inputs skips to the newest in real time, and takes all in lock-step.

The nodes run in this process on real DDS topics; a burst of samples is published while
nothing spins (a process that was descheduled, a slow moment), then the node spins. In real
time the controller answers the newest state of the burst only and the simulator applies the
newest command: with a queue they had worked through the burst in order, answering states
up to 170 ms old on a loaded machine while they seemed to answer every period. In lock-step
every sample counts, and every one is taken. A standby keeps every state all the same (it
repeats the old controller's last step from the state of its stamp).
"""

import time

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState

from adaptive_ros.core.supervisor import state_vector
from adaptive_ros.nodes.adaptive_controller import AdaptiveControllerNode
from adaptive_ros.nodes.cdr import JointStateReader
from adaptive_ros.nodes.common import Ages
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_stamp
from adaptive_ros.nodes.plant_simulator import PlantSimulator
from conftest import CONFIG
from ros_helpers import init_in_process

BURST = 20
MS = 1_000_000


class Loop:
    """A context with ``node`` and a publisher node of the test's own, spun only when asked."""

    def __init__(self, node_class, mode, *args):
        self.context = rclpy.Context()
        init_in_process(self.context, [
            '--ros-args', '--params-file', f'{CONFIG}/one_link.yaml', '-p', f'mode:={mode}',
            *args])
        self.node = node_class(context=self.context)
        self.source = Node('burst_source', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.source)

    def publisher(self, topic):
        pub = self.source.create_publisher(JointState, topic, QOS)
        deadline = time.monotonic() + 10
        while pub.get_subscription_count() < 1:          # discovered
            assert time.monotonic() < deadline, f'nothing subscribes to {topic}'
            self.executor.spin_once(timeout_sec=0.05)
        return pub

    def burst(self, pub, messages):
        """Publish ``messages`` with nothing spinning, then spin until they are all in."""
        for msg in messages:
            pub.publish(msg)
        time.sleep(0.3)               # delivered into the node's reader meanwhile
        deadline = time.monotonic() + 0.5
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def close(self):
        self.executor.shutdown()
        self.source.destroy_node()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def state(k):
    msg = JointState(name=['link'], position=[1e-3 * k], velocity=[0.0])
    msg.header.stamp = to_stamp(k * MS)
    return msg


def reference(k):
    msg = JointState(name=['q_r', 'q_r_dot', 'r'], position=[1e-3 * k, 0.0, 0.0])
    msg.header.stamp = to_stamp(k * MS)
    return msg


@pytest.mark.parametrize('mode', ['real_time', 'lock_step'])
def test_the_controller_answers_the_newest_state_of_a_burst_in_real_time(mode):
    loop = Loop(AdaptiveControllerNode, mode, '-p', 'watchdog_timeout:=0.0')
    try:
        node = loop.node
        answered = []
        node.pub_command.publish = lambda data: answered.append(
            JointStateReader()(data).stamp_ns)
        states, references = loop.publisher('joint_states'), loop.publisher('reference')
        if mode == 'real_time':      # the reference first: a state is answered with the latest
            loop.burst(references, [reference(k) for k in range(BURST)])
            assert node.supervisor.latest_reference[0] == (BURST - 1) * MS
            loop.burst(states, [state(k) for k in range(BURST)])
            assert answered == [(BURST - 1) * MS]
            assert node.ages.n == 1                    # how old it was, reported at exit
        else:                        # each state waits for the reference of its stamp
            loop.burst(states, [state(k) for k in range(BURST)])
            loop.burst(references, [reference(k) for k in range(BURST)])
            assert answered == [k * MS for k in range(BURST)]
            assert node.ages is None                   # simulated time: no age to tell
    finally:
        loop.close()


class StandbyLoop(Loop):
    """A standby controller (real time), its take-overs recorded, and the old one's ~/state."""

    TIMEOUT = 1.0

    def __init__(self):
        super().__init__(AdaptiveControllerNode, 'real_time', '-p', 'watchdog_timeout:=0.0',
                         '-p', 'takeover_from:=/old_controller',
                         '-p', f'takeover_timeout:={self.TIMEOUT}')
        node = self.node
        node.pub_command.publish = lambda data: None
        self.taken = []              # (the stamp handed over, the state answered, the log)
        take_over = node.supervisor.take_over
        node.supervisor.take_over = lambda handover, t_ns: self.taken.append(
            (handover.t_ns, t_ns, take_over(handover, t_ns))) or self.taken[-1][2]
        self.states, self.references = self.publisher('joint_states'), self.publisher('reference')
        self.watched = self.publisher('/old_controller/state')

    def spin(self, seconds):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.005)

    def old_answered(self, k):
        """Publish the old controller's ~/state of state k (its parameters before that step)."""
        law = self.node.controller.law
        msg = JointState(name=self.node.state_names, position=list(state_vector(
            law.state.vector, 0.0, np.zeros(law.n), False, False, 1e-3 * k)))
        msg.header.stamp, msg.header.frame_id = to_stamp(k * MS), 'the-old-process'
        self.watched.publish(msg)
        self.spin(0.05)


def test_a_standby_keeps_every_state_of_a_burst_to_repeat_the_last_step():
    # The old controller's last ~/state is of state 10 of a burst the standby took while it
    # did not spin. Answering takes the newest state only, but a standby keeps them all (a
    # second subscription, with a queue), so that at its take-over it repeats the old one's
    # last step from the state of that stamp: with the newest only it had state 19 alone and
    # could not ("its last step not repeated").
    loop = StandbyLoop()
    try:
        loop.burst(loop.references, [reference(k) for k in range(BURST + 5)])
        loop.old_answered(10)
        loop.burst(loop.states, [state(k) for k in range(BURST)])
        assert sorted(loop.node.supervisor.shadowed) == [k * MS for k in range(BURST)]
        assert not loop.taken                           # the old one is not silent yet
        time.sleep(loop.TIMEOUT)                        # now it is, for over the timeout
        for k in range(BURST, BURST + 5):
            loop.states.publish(state(k))
            loop.spin(0.05)
        assert len(loop.taken) == 1
        handed, at, said = loop.taken[0]
        assert handed == 10 * MS and at > (BURST - 1) * MS
        assert '1 of its steps repeated' in said, said
    finally:
        loop.close()


def test_a_standby_takes_over_once_the_states_kept_reach_the_last_stamp():
    # Silence is over, and a burst comes: the newest state (19) is answered before the queue
    # of the states kept has reached state 10, the old one's last; the take-over waits for
    # it (the next state), then repeats that step. Taking over at once, it could not.
    loop = StandbyLoop()
    try:
        loop.burst(loop.references, [reference(k) for k in range(BURST + 5)])
        loop.old_answered(10)
        for k in range(5):                              # the states a take-over needs seen
            loop.states.publish(state(k))
            loop.spin(0.02)
        time.sleep(loop.TIMEOUT)
        for k in range(5, BURST):
            loop.states.publish(state(k))
        time.sleep(0.1)                                 # delivered, nothing spinning
        loop.spin(0.3)
        assert not loop.taken                           # state 19: the kept ones were behind
        assert sorted(loop.node.supervisor.shadowed)[-1] == (BURST - 1) * MS
        loop.states.publish(state(BURST))
        loop.spin(0.1)
        assert len(loop.taken) == 1
        handed, at, said = loop.taken[0]
        assert (handed, at) == (10 * MS, BURST * MS)
        assert '1 of its steps repeated' in said, said
    finally:
        loop.close()


def command(k):
    msg = JointState(name=['link'], effort=[float(k)])
    msg.header.stamp = to_stamp(k * MS)
    return msg


def test_the_real_time_simulator_applies_the_newest_command_of_a_burst():
    loop = Loop(PlantSimulator, 'real_time')
    try:
        node = loop.node
        node.destroy_timer(node.timer)        # no samples of its own: the commands alone
        taken, read = [], node.read_command
        node.read_command = lambda data: taken.append(read(data)) or taken[-1]
        loop.burst(loop.publisher('effort_command'), [command(k) for k in range(BURST)])
        assert [msg.stamp_ns for msg in taken] == [(BURST - 1) * MS]
        assert node.u.tolist() == [BURST - 1.0]
    finally:
        loop.close()


def test_ages_are_a_bounded_histogram_read_to_its_bins():
    ages = Ages()
    for age_ns in [10_000] * 97 + [-5 * MS, 3 * MS, 500 * MS]:   # a stamp ahead: bin 0
        ages.add(age_ns)
    assert ages.summary() == {'answered': 100, 'p50_ms': 0.05, 'p99_ms': 3.05, 'max_ms': 500.0}
    assert len(ages.counts) == Ages.BINS + 1            # 500 ms went to the last bin
    assert ages.counts[-1] == 1
