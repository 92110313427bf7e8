"""
What the documentation says of the controller that no other test holds.

Every parameter declared with a description and the read-only flag config.py gives it; the
laws advanced by the stamp difference in real time and by the nominal period after a clock
jump; anti-windup; a non-finite effort latching the fault; adaptive-ros-rerun failing on a
recording whose efforts differ from the configuration's.
"""

import math

import numpy as np
import pytest
import rclpy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from adaptive_ros.config import load_experiment
from adaptive_ros.config import NODE_PARAMETERS
from adaptive_ros.config import RECORDER_PARAMETERS
from adaptive_ros.core.controller import sample_period
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.nodes.adaptive_controller import AdaptiveControllerNode
from adaptive_ros.nodes.mcap_recorder import McapRecorder
from adaptive_ros.nodes.plant_simulator import PlantSimulator
from adaptive_ros.nodes.reference_generator import ReferenceGenerator
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.recording.run_file import write_trajectory
from adaptive_ros.tools import rerun
from adaptive_ros.tools import sim
from conftest import CONFIG
from ros_helpers import init_in_process
from ros_helpers import one_link_sample

NODES = {'plant_simulator': PlantSimulator, 'reference_generator': ReferenceGenerator,
         'adaptive_controller': AdaptiveControllerNode, 'mcap_recorder': McapRecorder}


def make_node(cls, *args):
    context = rclpy.Context()
    init_in_process(context, ['--ros-args', '--params-file', f'{CONFIG}/one_link.yaml', *args])
    return cls(context=context), context


@pytest.mark.parametrize('kind', list(NODES))
def test_every_parameter_is_declared_with_its_description_and_read_only_flag(kind, tmp_path):
    extra = ['-p', f'output:={tmp_path}/x.mcap'] if kind == 'mcap_recorder' else []
    node, context = make_node(NODES[kind], *extra)
    try:
        specs = RECORDER_PARAMETERS if kind == 'mcap_recorder' else NODE_PARAMETERS[kind]
        declared = {name: node.describe_parameter(name) for name in specs}
        for name, spec in specs.items():
            d = declared[name]
            if name == 'use_sim_time':           # rclpy's own
                continue
            assert d.description == spec.description and d.description, name
            assert d.read_only == spec.read_only, name
        # and the class parameters of the chosen plant, structure or reference (one-link's
        # plant has five, its reference model six, its structure none)
        extra = [n for n in node._parameters if n.startswith('parameters.')]
        assert len(extra) == {'plant_simulator': 5, 'reference_generator': 6}.get(kind, 0)
        for name in extra:
            assert node.describe_parameter(name).description, name
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_real_time_laws_advance_by_the_stamp_difference_and_reset_on_a_jump():
    dt_ns = 1_000_000
    assert sample_period(None, 5, dt_ns, False) == (1e-3, False)            # first sample
    assert sample_period(0, 2_500_000, dt_ns, False) == (2.5e-3, False)       # the gap
    assert sample_period(0, 10 * dt_ns, dt_ns, False) == (1e-2, False)       # 10 periods
    assert sample_period(0, 10 * dt_ns + 1, dt_ns, False) == (1e-3, True)    # more: nominal
    assert sample_period(5, 4, dt_ns, False) == (1e-3, True)                 # backwards
    assert sample_period(5, 5, dt_ns, False) == (1e-3, True)                 # repeated
    assert sample_period(0, 2_500_000, dt_ns, True) == (1e-3, False)         # lock-step


def one_link(**controller):
    exp = load_experiment(f'{CONFIG}/one_link.yaml', overrides={'adaptive_controller': controller})
    return exp, exp.build()


def test_anti_windup_holds_the_laws_while_the_effort_saturates():
    # With effort_limit below what the start needs, the parameters stay put while clipped and move
    # again once the effort is within the limit; without anti-windup they move.
    for anti_windup in (True, False):
        exp, (plant, reference, controller) = one_link(effort_limit=[5.0],
                                                       anti_windup=anti_windup)
        tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 3000)
        assert tr.saturated.any() and not tr.saturated.all()
        moved = np.abs(np.diff(tr.adaptive, axis=0)).max(axis=1) > 0
        held = tr.saturated[:-1]              # the law steps after each sample's effort
        if anti_windup:
            assert not moved[held].any() and moved[~held].any()
        else:
            assert moved[held].any()
        assert np.abs(tr.u).max() <= 5.0


def test_a_non_finite_effort_latches_the_fault_until_reset():
    context = rclpy.Context()
    init_in_process(context, [
        '--ros-args', '--params-file', f'{CONFIG}/one_link.yaml', '-p', 'watchdog_timeout:=0.0'])
    node = AdaptiveControllerNode(context=context)
    sent = []
    node.pub_command.publish = lambda data: sent.append(data)
    node.pub_forward.publish = lambda data: None
    node.pub_state.publish = lambda data: None
    from rclpy.serialization import deserialize_message
    from rclpy.serialization import serialize_message
    try:
        def sample(k, q):
            ref, js = one_link_sample((3 * 10**9 + k) * 100_000, q)
            node.on_reference(serialize_message(ref))
            node.on_state(serialize_message(js))
            return list(deserialize_message(sent[-1], JointState).effort)
        # off: only non-finiteness can latch
        assert node.supervisor.fault_error_bound == 0.0
        sample(0, 1e200)                              # finite, but K F overflows next
        u = sample(1, 1e200)
        fault = node.supervisor.fault
        assert fault is not None and 'non-finite' in fault and u == [0.0]
        assert sample(2, 0.01) == [0.0]                # a good sample does not clear it
        node.on_reset(Trigger.Request(), Trigger.Response())
        u = sample(3, 0.01)
        assert node.supervisor.fault is None and math.isfinite(u[0])
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_rerun_exits_1_when_the_logged_efforts_differ(tmp_path, capsys):
    # A regression check: the stored configuration must reproduce the logged efforts.
    config = f'{CONFIG}/one_link.yaml'
    assert sim.main([config, '--output', str(tmp_path / 'same'), '--duration', '0.05']) == 0
    assert rerun.main([str(tmp_path / 'same' / 'run.mcap')]) == 0
    tr = read_trajectory(str(tmp_path / 'same' / 'run.mcap'))
    tr.u = tr.u + 1e-6                                  # what another build would have logged
    write_trajectory(str(tmp_path / 'differs.mcap'), tr, config)
    assert rerun.main([str(tmp_path / 'differs.mcap')]) == 1
    assert 'efforts differ' in capsys.readouterr().out
    assert rerun.main([str(tmp_path / 'differs.mcap'), '--tolerance', '2e-6']) == 0
