"""
Property-based.

The controller node's message handling never raises, never publishes a non-finite effort and never
exceeds its limits, whatever arrives on its topics.
"""

import math

from hypothesis import given
from hypothesis import HealthCheck
from hypothesis import settings
from hypothesis import strategies as st
import numpy as np
import pytest
import rclpy
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from adaptive_ros.nodes.adaptive_controller import AdaptiveControllerNode
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.nodes.common import to_stamp
from conftest import CONFIG
from ros_helpers import init_in_process
from ros_helpers import one_link_sample

LIMIT = 5.0

floats = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                   st.sampled_from([math.nan, math.inf, -math.inf, 0.0, 1e300, -1e300]))
names = st.lists(st.sampled_from(['link', 'motor', 'wrist', 'q_r', 'q_r_dot', 'r', '']),
                 max_size=5)
stamps = st.integers(min_value=-2**40, max_value=2**40)      # negative: a bad sec


@st.composite
def joint_state(draw):
    msg = JointState(name=draw(names), position=draw(st.lists(floats, max_size=5)),
                     velocity=draw(st.lists(floats, max_size=5)),
                     effort=draw(st.lists(floats, max_size=5)))
    msg.header.stamp = to_stamp(draw(stamps))
    return msg


class Captured:
    """What a publisher was given (CDR bytes), read back by rclpy."""

    def __init__(self, msg_type):
        self.msg_type, self.efforts = msg_type, []

    def publish(self, data):
        msg = deserialize_message(data, self.msg_type)
        self.efforts.append(list(msg.effort) if hasattr(msg, 'effort') else list(msg.data))


def wire(msg) -> bytes:
    """``msg`` as a raw subscription hands it to the node."""
    return serialize_message(msg)


@pytest.fixture(scope='module', params=['lock_step', 'real_time'])
def controller(request):
    context = rclpy.Context()
    init_in_process(context, [
        '--ros-args', '--params-file', f'{CONFIG}/one_link.yaml', '-p',
        f'mode:={request.param}', '-p', f'effort_limit:=[{LIMIT}]', '-p',
        'watchdog_timeout:=0.0', '-p', 'fault_error_bound:=100.0'])
    node = AdaptiveControllerNode(context=context)
    node.captured_command = Captured(JointState)
    node.captured_forward = Captured(Float64MultiArray)
    node.pub_command.publish = node.captured_command.publish
    node.pub_forward.publish = node.captured_forward.publish
    node.pub_state.publish = lambda msg: None
    yield node
    node.destroy_node()
    rclpy.try_shutdown(context=context)


moderate = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)


@st.composite
def valid_pair(draw):
    """
    Draw a sample the controller must answer: a reference and a state of the same stamp.

    With the names the controller reads, in an order of their own, with an extra joint.
    """
    t = draw(st.integers(min_value=0, max_value=2**40))
    ref = JointState(name=['r', 'q_r', 'q_r_dot'],
                     position=[draw(moderate), draw(moderate), draw(moderate)])
    ref.header.stamp = to_stamp(t)
    js = JointState(name=['wrist', 'link'], position=[draw(moderate), draw(moderate)],
                    velocity=[draw(moderate), draw(moderate)])
    js.header.stamp = to_stamp(t)
    return [(True, wire(ref)), (False, wire(js))]


arbitrary = st.tuples(st.booleans(), st.one_of(joint_state().map(wire), st.binary()))


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(valid_pair(), st.lists(st.one_of(arbitrary.map(lambda m: [m]), valid_pair()),
                              max_size=15))
def test_arbitrary_messages(controller, first, rest):
    # Valid samples among arbitrary states and references and arbitrary bytes: the first is
    # answered with what the core computes, and nothing published is ever non-finite or above
    # effort_limit.
    controller.on_reset(Trigger.Request(), Trigger.Response())   # no fault left from before
    controller.supervisor.last_stamp_ns = None
    controller.supervisor.latest_reference = None
    controller.supervisor.references.clear()
    controller.supervisor.pending.clear()
    controller.captured_command.efforts.clear()
    controller.captured_forward.efforts.clear()
    # what the core commands for the first sample, from the law as reset (the effort (5) is
    # computed before the laws step; clipped to the limit as the node does)
    ref, js = (deserialize_message(first[i][1], JointState) for i in (0, 1))
    core = controller.controller
    _, F, w_bar = core.structure.evaluate(to_ns(js.header.stamp) * 1e-9,
                                          np.array([js.position[1]]), np.array([js.velocity[1]]),
                                          np.array(ref.position)[[1, 2, 0]])
    expected = np.clip(core.law.effort(F, w_bar), -LIMIT, LIMIT)
    answered = controller.counts['answered']
    for is_reference, msg in first + [m for group in rest for m in group]:
        if is_reference:
            controller.on_reference(msg)
        else:
            controller.on_state(msg)
    assert controller.counts['answered'] > answered            # the valid samples reach the law
    assert controller.captured_command.efforts[0] == list(expected)
    for efforts in (controller.captured_command.efforts, controller.captured_forward.efforts):
        for u in efforts:
            assert len(u) == 1
            assert np.all(np.isfinite(u))
            assert np.all(np.abs(u) <= LIMIT)


def test_valid_samples_are_answered_and_bad_ones_get_the_safe_output(controller):
    controller.on_reset(Trigger.Request(), Trigger.Response())
    controller.captured_command.efforts.clear()
    ref = JointState(name=['r', 'q_r', 'q_r_dot'], position=[0.0, 0.0, 0.0])
    for k, q in enumerate([0.01, math.nan, 0.01]):
        t = (10**9 + k) * 100_000
        ref.header.stamp = to_stamp(t)
        controller.on_reference(wire(ref))
        js = JointState(name=['wrist', 'link'], position=[0.0, q], velocity=[0.0, 0.0])
        js.header.stamp = to_stamp(t)
        controller.on_state(wire(js))
    # every state answered once: the NaN one with the safe (held) effort
    assert len(controller.captured_command.efforts) == 3
    assert controller.captured_command.efforts[1] == controller.captured_command.efforts[0]


@pytest.mark.parametrize('policy', ['hold', 'zero'])
def test_a_rejected_state_gets_the_stale_policy_with_a_nonzero_held_effort(controller, policy):
    # After valid samples the held effort is far from 0, so 'hold' and 'zero' differ.
    controller.on_reset(Trigger.Request(), Trigger.Response())
    controller.supervisor.stale_policy = policy
    try:
        for k in range(300, 305):
            u, _ = _sample(controller, k, -0.5)
        assert abs(u[0]) > 1.0
        rejected = controller.counts['rejected']
        bad, _ = _sample(controller, 305, math.nan)
        assert controller.counts['rejected'] == rejected + 1
        assert bad == (u if policy == 'hold' else [0.0])
    finally:
        controller.supervisor.stale_policy = 'hold'


def test_real_time_reference_older_than_max_input_age_gets_the_stale_policy(controller):
    if controller.lock_step:
        pytest.skip('the input-age rule is for real time; lock-step waits for the reference')
    controller.on_reset(Trigger.Request(), Trigger.Response())
    for k in range(400, 405):
        u, _ = _sample(controller, k, -0.5)
    age = controller.supervisor._max_input_age_ns
    assert age == 100_000_000                       # 0.1 s, the default
    t_ref = (2 * 10**9 + 404) * 100_000
    stale = controller.counts['stale']
    for dt, answered in ((age, True), (age + 1, False)):   # at the age: still fresh
        js = JointState(name=['link'], position=[-0.5], velocity=[0.0])
        js.header.stamp = to_stamp(t_ref + dt)
        before = controller.counts['answered']
        controller.on_state(wire(js))
        assert (controller.counts['answered'] == before + 1) is answered
    assert controller.counts['stale'] == stale + 1
    assert controller.captured_command.efforts[-1] == controller.captured_command.efforts[-2]


def _sample(controller, k, q):
    ref, js = one_link_sample((2 * 10**9 + k) * 100_000, q)
    controller.on_reference(wire(ref))
    states = []
    controller.pub_state.publish = lambda data: states.append(
        deserialize_message(data, JointState))
    controller.on_state(wire(js))
    controller.pub_state.publish = lambda data: None
    return controller.captured_command.efforts[-1], dict(zip(states[-1].name,
                                                             states[-1].position))


def test_saturation_is_reported_and_a_fault_latches_until_reset(controller):
    controller.on_reset(Trigger.Request(), Trigger.Response())
    # q = -1 rad: the effort to hold and return the link is far above the 5 N m limit
    for k in range(50):
        u, state = _sample(controller, k, -1.0)
    assert abs(u[0]) == LIMIT and state['saturated'] == 1.0 and state['fault'] == 0.0
    # |x| above fault_error_bound (100) latches the fault: zero effort, flagged
    u, state = _sample(controller, 60, 1000.0)
    assert u == [0.0] and state['fault'] == 1.0
    u, state = _sample(controller, 61, 0.0)              # a good sample does not clear it
    assert u == [0.0] and state['fault'] == 1.0
    response = controller.on_reset(Trigger.Request(), Trigger.Response())
    assert response.success and 'fault cleared' in response.message
    u, state = _sample(controller, 62, 0.0)
    assert state['fault'] == 0.0 and state['K_0_0'] == 0.0


def test_watchdog_trips_at_its_age_and_not_before(controller, monkeypatch):
    import adaptive_ros.nodes.adaptive_controller as module
    controller.on_reset(Trigger.Request(), Trigger.Response())
    now = [1000.0]
    monkeypatch.setattr(module.time, 'monotonic', lambda: now[0])
    controller.supervisor.watchdog_timeout = 0.3
    for k in range(100, 105):                              # states arrive at t = 1000 s
        u, _ = _sample(controller, k, -0.5)
    assert u != [0.0]
    sent = len(controller.captured_command.efforts)
    for now[0] in (1000.1, 1000.2, 1000.3):
        controller.on_watchdog()
    assert len(controller.captured_command.efforts) == sent      # still within the age
    now[0] = 1000.31
    controller.on_watchdog()
    assert controller.captured_command.efforts[-1] == [0.0]
    assert controller.supervisor.watchdog_tripped
    _sample(controller, 105, 0.001)                         # a new state re-arms it
    assert not controller.supervisor.watchdog_tripped


def test_the_last_stamp_seen_again_gets_the_same_answer_and_no_second_step(controller):
    controller.on_reset(Trigger.Request(), Trigger.Response())
    u1, state1 = _sample(controller, 200, -0.3)
    u2, state2 = _sample(controller, 200, -0.3)        # a retry: same stamp
    assert u2 == u1 and state2 == state1
    u3, state3 = _sample(controller, 201, -0.3)        # the next sample steps the law once
    assert state3['K_0_0'] != state1['K_0_0']


def test_a_standby_stands_by_takes_over_and_gives_control_back(monkeypatch):
    # takeover_from, driven message by message on a clock of the test's own: nothing
    # answered while the watched controller's ~/state comes, the next state answered once
    # it was silent for takeover_timeout (with its parameters), its own ~/state echoed back
    # ignored, control given back when the watched one answers again, and no watchdog zero
    # from a standby while the other controller has the robot
    import adaptive_ros.nodes.adaptive_controller as module
    from adaptive_ros.nodes.cdr import JointStateWriter
    now = [100.0]
    monkeypatch.setattr(module.time, 'monotonic', lambda: now[0])
    context = rclpy.Context()
    init_in_process(context, [
        '--ros-args', '--params-file', f'{CONFIG}/one_link_1khz.yaml', '-p',
        'mode:=real_time', '-p', 'takeover_from:=/adaptive_controller', '-p',
        'watchdog_timeout:=0.1'])
    node = AdaptiveControllerNode(context=context)
    try:
        commands, own = [], []
        node.pub_command.publish = commands.append
        node.pub_forward.publish = lambda data: None
        node.pub_state.publish = own.append
        other = JointStateWriter(node.state_names, (len(node.state_names), 0, 0),
                                 frame_id='4242-primary')
        values = np.zeros(len(node.state_names))
        P = node.state_names.index('V_s')
        values[:P] = np.arange(1, P + 1) * 0.01          # the watched one's parameters
        dt = 1_000_000

        def period(k, heard):
            t_ns = 1_765_000_000_000_000_000 + k * dt
            now[0] += 2.0 ** -10                # ~1 ms, exact in binary
            ref, js = one_link_sample(t_ns, 0.01)
            node.on_reference(wire(ref))
            node.on_state(wire(js))
            if node.sub_shadow is not None:      # standing by: every state kept, in turn
                node.on_shadow(wire(js))
            if heard:
                values[node.state_names.index('t')] = k * 1e-3
                node.on_watched(other.pack(t_ns, position=values))
        for k in range(10):
            period(k, heard=True)
        assert commands == [] and not node.standby.taken
        for k in range(10, 35):                  # the watched one silent
            period(k, heard=False)
        # taken over at the first state more than 20 ms after the last ~/state: 21 periods
        # of 2^-10 s after k = 9, so k = 30 to 34 answered
        assert node.standby.taken and len(commands) == 5, len(commands)
        answer = deserialize_message(own[0], JointState)
        assert answer.header.frame_id == node.instance
        # its parameters, then the last step repeated: not the file's zeros
        assert np.abs(np.array(answer.position[:P]) - values[:P]).max() < 1e-3
        assert np.array(answer.position[:P]).tolist() != [0.0] * P
        node.on_watched(own[-1])                 # its own ~/state, heard back: ignored
        assert node.standby.taken
        period(35, heard=True)                   # the watched one answers again
        assert not node.standby.taken
        answered = len(commands)
        for k in range(36, 45):
            period(k, heard=True)
        assert len(commands) == answered         # standing by again
        now[0] += 1.0                            # no state for a second: not its robot
        node.on_watchdog()
        assert len(commands) == answered
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_the_watchdogs_timer_runs_at_a_quarter_of_its_timeout_at_most_50_ms():
    # a timeout of 0.1 s is looked at every 25 ms, one of 1 s every 50 ms; set live, the
    # timer follows; 0 switches it off
    from rclpy.parameter import Parameter
    context = rclpy.Context()
    init_in_process(context, [
        '--ros-args', '--params-file', f'{CONFIG}/one_link_1khz.yaml', '-p',
        'mode:=real_time', '-p', 'watchdog_timeout:=0.1'])
    node = AdaptiveControllerNode(context=context)
    try:
        assert node.active and node.watchdog.timer_period_ns == 25_000_000
        for timeout, period in ((1.0, 50_000_000), (0.12, 30_000_000)):
            assert node.set_parameters([Parameter('watchdog_timeout', value=timeout)])[0] \
                .successful
            assert node.watchdog.timer_period_ns == period
        node.set_parameters([Parameter('watchdog_timeout', value=0.0)])
        assert node.watchdog is None
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
