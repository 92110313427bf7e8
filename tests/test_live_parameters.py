"""The controller's live parameters through the real parameter services, as `ros2 param set`.

A running controller process; a client of its own calls ``~/set_parameters`` and
``~/get_parameters``: a bad value is refused with the reason the start-up check gives and
changes nothing, a good one is applied from the next sample on, a read-only one is refused.
"""

import math
import time

import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.node import Node
from sensor_msgs.msg import JointState

from adaptive_ros.nodes.common import QOS, to_ns
from conftest import CONFIG
from ros_helpers import InProcess, call_service, new_domain_id, node_process, one_link_sample


class Operator(Node):
    """Calls the controller's parameter services and feeds it samples."""

    def __init__(self, context):
        super().__init__('operator', context=context)
        self.set_client = self.create_client(SetParameters, '/adaptive_controller/set_parameters')
        self.get_client = self.create_client(GetParameters, '/adaptive_controller/get_parameters')
        self.pub_js = self.create_publisher(JointState, 'joint_states', QOS)
        self.pub_ref = self.create_publisher(JointState, 'reference', QOS)
        self.commands = {}
        self.create_subscription(JointState, 'effort_command', lambda m: self.commands.__setitem__(
            to_ns(m.header.stamp), list(m.effort)), QOS)

    def set(self, name, value):
        if isinstance(value, list):
            v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=value)
        else:
            kind = {str: (ParameterType.PARAMETER_STRING, 'string_value'),
                    float: (ParameterType.PARAMETER_DOUBLE, 'double_value')}[type(value)]
            v = ParameterValue(type=kind[0], **{kind[1]: value})
        result = call_service(self.set_client, SetParameters.Request(
            parameters=[ParameterMsg(name=name, value=v)])).results[0]
        return result.successful, result.reason

    def get(self, name):
        value = call_service(self.get_client, GetParameters.Request(names=[name])).values[0]
        return {ParameterType.PARAMETER_STRING: value.string_value,
                ParameterType.PARAMETER_DOUBLE: value.double_value}[value.type]

    def sample(self, k, q):
        """A reference and a state of stamp k; returns the command that answers it."""
        t = (10**9 + k) * 100_000
        ref, js = one_link_sample(t, q)
        self.pub_ref.publish(ref)
        self.pub_js.publish(js)
        deadline = time.monotonic() + 10
        while t not in self.commands:
            assert time.monotonic() < deadline, f'no answer to sample {k}'
            time.sleep(0.005)
        return self.commands[t]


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
    ok, reason = running.set(name, value)
    assert not ok and f"parameter 'adaptive_controller.{name}': {expected}" in reason
    assert running.get(name) == before


def test_a_read_only_parameter_is_refused(running):
    ok, reason = running.set('A_c', [-1.0, 0.0, 0.0, -1.0])
    assert not ok and 'read-only' in reason


def test_stale_policy_set_live_is_applied_at_the_next_sample(running):
    """'hold' repeats the last effort for a rejected state; after the set, 'zero' commands 0."""
    for k in range(5):
        held = running.sample(k, -0.5)
    assert abs(held[0]) > 1.0
    assert running.sample(5, math.nan) == held                 # rejected: held
    assert running.set('stale_policy', 'zero') == (True, '')
    assert running.get('stale_policy') == 'zero'
    running.sample(6, -0.5)
    assert running.sample(7, math.nan) == [0.0]                # rejected: zero now
    assert running.set('stale_policy', 'hold') == (True, '')


def watchdog_zero_after(running, k, wait):
    """Send sample k, then watch up to ``wait`` s for the watchdog's zero command (it repeats
    the last stamp with zero effort); the seconds it took, or None."""
    stamp = (10**9 + k) * 100_000
    running.sample(k, -0.5)
    sent = time.monotonic()
    while time.monotonic() < sent + wait:
        if running.commands.get(stamp) == [0.0]:
            return time.monotonic() - sent
        time.sleep(0.005)
    return None


def test_the_watchdog_timeout_set_live_is_the_one_that_acts(running):
    """No timed upper bounds (load only delays a trip): loosened to 2 s it does not trip
    within 1 s, where the start-up 0.5 s would have; set to 0.2 s it trips, not before."""
    assert running.set('watchdog_timeout', 2.0) == (True, '')
    assert running.get('watchdog_timeout') == 2.0
    assert watchdog_zero_after(running, 30, 1.0) is None
    assert running.set('watchdog_timeout', 0.2) == (True, '')
    took = watchdog_zero_after(running, 31, 30.0)
    assert took is not None and took >= 0.2
