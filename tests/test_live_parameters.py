"""
The controller's live parameters through the real parameter services, as `ros2 param set`.

A running controller process; a client of its own calls ``~/set_parameters`` and
``~/get_parameters``: a bad value is refused with the reason the start-up check gives and
changes nothing, a good one is applied from the next sample on, a read-only one is refused.
"""

import math
import time

import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.msg import ParameterValue
from rcl_interfaces.srv import GetParameters
from rcl_interfaces.srv import SetParameters
from rcl_interfaces.srv import SetParametersAtomically
from rclpy.node import Node
from sensor_msgs.msg import JointState

from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_ns
from conftest import CONFIG
from ros_helpers import call_service
from ros_helpers import InProcess
from ros_helpers import new_domain_id
from ros_helpers import node_process
from ros_helpers import one_link_sample
from ros_helpers import send_one_link_sample


def parameter_msg(name, value) -> ParameterMsg:
    if isinstance(value, list):
        v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=value)
    else:
        kind = {str: (ParameterType.PARAMETER_STRING, 'string_value'),
                float: (ParameterType.PARAMETER_DOUBLE, 'double_value')}[type(value)]
        v = ParameterValue(type=kind[0], **{kind[1]: value})
    return ParameterMsg(name=name, value=v)


class Operator(Node):
    """Calls the controller's parameter services and feeds it samples."""

    def __init__(self, context):
        super().__init__('operator', context=context)
        self.set_client = self.create_client(SetParameters, '/adaptive_controller/set_parameters')
        self.get_client = self.create_client(GetParameters, '/adaptive_controller/get_parameters')
        self.atomic_client = self.create_client(
            SetParametersAtomically, '/adaptive_controller/set_parameters_atomically')
        self.pub_js = self.create_publisher(JointState, 'joint_states', QOS)
        self.pub_ref = self.create_publisher(JointState, 'reference', QOS)
        self.commands = {}
        self.create_subscription(JointState, 'effort_command', lambda m: self.commands.__setitem__(
            to_ns(m.header.stamp), list(m.effort)), QOS)

    def set_parameter(self, name, value):
        result = call_service(self.set_client, SetParameters.Request(
            parameters=[parameter_msg(name, value)])).results[0]
        return result.successful, result.reason

    def set_atomically(self, values: dict):
        result = call_service(self.atomic_client, SetParametersAtomically.Request(
            parameters=[parameter_msg(n, v) for n, v in values.items()])).result
        return result.successful, result.reason

    def get(self, name):
        value = call_service(self.get_client, GetParameters.Request(names=[name])).values[0]
        return {ParameterType.PARAMETER_STRING: value.string_value,
                ParameterType.PARAMETER_DOUBLE: value.double_value}[value.type]

    def sample(self, k, q):
        """Return a reference and a state of stamp k; returns the command that answers it."""
        return send_one_link_sample(self.pub_ref, self.pub_js, (10**9 + k) * 100_000, q,
                                    self.commands)


@pytest.fixture(scope='module')
def running():
    domain = new_domain_id()
    controller = node_process('adaptive_controller', '--params-file', f'{CONFIG}/one_link.yaml',
                              domain_id=domain)
    ros = InProcess(domain)
    operator = ros.add(Operator(ros.context))
    ros.start()
    deadline = time.monotonic() + 30
    while not (operator.set_client.service_is_ready() and operator.get_client.service_is_ready()
               and operator.pub_js.get_subscription_count()
               and operator.pub_ref.get_subscription_count()):
        assert time.monotonic() < deadline, 'controller not discovered'
        time.sleep(0.02)
    time.sleep(0.5)       # our effort_command subscription matched on the controller's side too
    yield operator
    ros.close()
    controller.send_signal(2)
    out = controller.communicate(timeout=20)[0].decode()
    assert controller.returncode == 0, out
    running.log = out


@pytest.mark.parametrize('name, value, expected', [
    ('stale_policy', 'bogus', "expected one of ['hold', 'zero'], received 'bogus'"),
    ('max_input_age', -5.0, 'expected a finite number >= 0, received -5.0'),
    ('max_input_age', math.nan, 'expected a finite number >= 0, received nan'),
    ('watchdog_timeout', -1.0, 'expected a finite number >= 0 (0 switches it off)'),
    ('fault_error_bound', math.inf, 'expected a finite number >= 0 (0 switches it off)'),
])
def test_a_bad_value_is_refused_with_the_reason_and_changes_nothing(running, name, value,
                                                                    expected):
    before = running.get(name)
    ok, reason = running.set_parameter(name, value)
    assert not ok and f"parameter 'adaptive_controller.{name}': {expected}" in reason
    assert running.get(name) == before


def test_a_read_only_parameter_is_refused(running):
    ok, reason = running.set_parameter('A_c', [-1.0, 0.0, 0.0, -1.0])
    assert not ok and 'read-only' in reason


def test_stale_policy_set_live_is_applied_at_the_next_sample(running):
    # 'hold' repeats the last effort for a rejected state; after the set, 'zero' commands 0.
    for k in range(5):
        held = running.sample(k, -0.5)
    assert abs(held[0]) > 1.0
    assert running.sample(5, math.nan) == held                 # rejected: held
    assert running.set_parameter('stale_policy', 'zero') == (True, '')
    assert running.get('stale_policy') == 'zero'
    running.sample(6, -0.5)
    assert running.sample(7, math.nan) == [0.0]                # rejected: zero now
    assert running.set_parameter('stale_policy', 'hold') == (True, '')


def test_a_call_with_one_value_refused_changes_none_of_its_parameters(running):
    # set atomically: stale_policy 'zero' is valid, max_input_age -5 is not; the call is
    # refused and the controller still holds the last effort for a rejected state
    ok, reason = running.set_atomically({'stale_policy': 'zero', 'max_input_age': -5.0})
    assert not ok and 'max_input_age' in reason, reason
    assert running.get('stale_policy') == 'hold'
    for k in range(10, 13):
        held = running.sample(k, -0.5)
    assert abs(held[0]) > 1.0 and running.sample(13, math.nan) == held


def watchdog_zero_after(running, k, wait):
    """
    Send sample k, then watch up to ``wait`` s for the watchdog's zero command.

    It repeats the last stamp with zero effort. Returns the seconds it took, or None.
    """
    stamp = (10**9 + k) * 100_000
    running.sample(k, -0.5)
    sent = time.monotonic()
    while time.monotonic() < sent + wait:
        if running.commands.get(stamp) == [0.0]:
            return time.monotonic() - sent
        time.sleep(0.005)
    return None


def test_the_watchdog_timeout_set_live_is_the_one_that_acts(running):
    # No timed upper bounds (load only delays a trip): loosened to 2 s it does not trip within 1 s,
    # where the start-up 0.5 s would have; set to 0.2 s it trips, not before.
    assert running.set_parameter('watchdog_timeout', 2.0) == (True, '')
    assert running.get('watchdog_timeout') == 2.0
    assert watchdog_zero_after(running, 30, 1.0) is None
    assert running.set_parameter('watchdog_timeout', 0.2) == (True, '')
    took = watchdog_zero_after(running, 31, 30.0)
    assert took is not None and took >= 0.2


def test_a_watchdog_switched_on_live_from_off_acts(running):
    # 0 switches it off (no timer at all); set again, it arms one and trips
    assert running.set_parameter('watchdog_timeout', 0.0) == (True, '')
    assert watchdog_zero_after(running, 35, 1.0) is None
    assert running.set_parameter('watchdog_timeout', 0.2) == (True, '')
    took = watchdog_zero_after(running, 36, 30.0)
    assert took is not None and took >= 0.2
    assert running.set_parameter('watchdog_timeout', 0.5) == (True, '')


@pytest.mark.parametrize('name, value, expected', [
    ('effort_limit', [-1.0], 'expected 1 positive numbers, received [-1.0]'),
    ('effort_limit', [0.0], 'expected 1 positive numbers, received [0.0]'),
    ('effort_limit', [1.0, 2.0], 'expected 1 positive numbers, received [1.0, 2.0]'),
    ('Y', [1.0, 2.0, 2.0, 1.0], 'expected a positive definite matrix'),
    ('Y', [1.0, 2.0, 3.0], 'expected 1, 2 or 4 numbers for a 2x2 matrix'),
    ('Z', [-1.0], 'expected a positive definite matrix'),
    ('P1', [1.0, 0.0], 'expected 1, 5 or 25 numbers for a 5x5 matrix'),
    ('P2', [1.0], 'expected no change: theta2_hat was switched off at start (P2 not set)'),
])
def test_a_bad_gain_or_limit_is_refused_with_the_reason(running, name, value, expected):
    ok, reason = running.set_parameter(name, value)
    assert not ok and f"'adaptive_controller.{name}': {expected}" in reason


def reset(running):
    from std_srvs.srv import Trigger
    client = running.create_client(Trigger, '/adaptive_controller/reset')
    assert client.wait_for_service(timeout_sec=10)
    assert call_service(client, Trigger.Request()).success


def test_effort_limit_set_live_clips_from_the_next_sample(running):
    reset(running)
    efforts = [running.sample(40 + k, -0.5)[0] for k in range(5)]
    assert abs(efforts[-1]) > 1.0                   # one_link.yaml: no limit at start
    assert running.set_parameter('effort_limit', [0.25]) == (True, '')
    assert running.sample(45, -0.5) == [math.copysign(0.25, efforts[-1])]
    assert running.set_parameter('effort_limit', [1000.0]) == (True, '')
    assert abs(running.sample(46, -0.5)[0]) > 1.0


def test_adaptation_gains_set_live_change_the_laws_and_not_the_effort(running):
    # After ~/reset the node and a twin controller in this process (the same file) answer the same
    # samples alike; Y and Z set on both at the same sample keep them equal, the effort at that
    # sample does not jump (it uses the parameters held), and the later ones differ from a twin
    # that kept the old gains.
    import numpy as np

    from adaptive_ros.config import load_experiment
    from adaptive_ros.core.supervisor import Supervisor
    exp = load_experiment(f'{CONFIG}/one_link.yaml')
    twins = [Supervisor(exp.build()[2], exp.sample_period_ns) for _ in range(2)]
    reset(running)

    def both(k, q):
        got = running.sample(k, q)
        t = (10**9 + k) * 100_000
        ref, js = one_link_sample(t, q)
        out = [tw.sample(t, np.array(js.position), np.array(js.velocity),
                         np.array(ref.position)[[0, 1, 2]]).u.tolist() for tw in twins]
        return got, out

    for k in range(60, 65):
        got, (same, _) = both(k, -0.5 + 0.01 * k)
        assert got == same
    new_Y, new_Z = [3000.0, 500.0, 500.0, 3000.0], [4000.0]   # one_link.yaml: 6000 I, 8000
    assert running.set_parameter('Y', new_Y) == (True, '')
    assert running.set_parameter('Z', new_Z) == (True, '')
    twins[0].controller.law.set_gains(Y=np.array(new_Y).reshape(2, 2),
                                      Z=np.array(new_Z).reshape(1, 1))
    got, (changed, kept) = both(65, -0.5)
    assert got == changed == kept                    # no jump: u(t_k) uses the held K, Phi
    for k in range(66, 70):
        got, (changed, kept) = both(k, -0.5 + 0.02 * k)
        assert got == changed and got != kept
