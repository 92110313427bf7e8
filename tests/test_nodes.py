"""
The three nodes in separate processes, lock-step, launch-free (adaptive-ros-experiment).

Each run has its own ROS_DOMAIN_ID and discovery stays on loopback. A collector
node in the test process subscribes to what the nodes publish; the bounds are
those of the offline tests, and the trajectory equals the offline runner's.
"""

from pathlib import Path

import numpy as np
import pytest
from rclpy.node import Node
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from test_examples import FIGURES
from test_robot_rates import CASES as RATE_CASES
from test_two_link import FIGURES as ARM_FIGURES

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.nodes.common import to_ns
from adaptive_ros.recording import topics as T
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools.experiment import run_experiment
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG
from foxglove_check import assert_foxglove_decodes_everything
from ros_helpers import InProcess
from ros_helpers import new_domain_id


class Collector(Node):
    """
    Records joint_states, reference and effort_command; :meth:`by_stamp` reads them.

    Raw and keep-all, so that a loop faster than this thread's executor does not push
    samples out of the subscriptions' history; rclpy deserialises them afterwards.
    """

    def __init__(self, context):
        super().__init__('test_collector', context=context)
        self.raw = {'joint_states': [], 'reference': [], 'effort_command': []}
        keep_all = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                              reliability=ReliabilityPolicy.RELIABLE)
        for topic, store in self.raw.items():
            self.create_subscription(JointState, topic, store.append, keep_all, raw=True)

    def by_stamp(self) -> dict:
        out = {}
        for topic, store in self.raw.items():
            msgs = (deserialize_message(data, JointState) for data in store)
            out[topic] = {to_ns(m.header.stamp): m for m in msgs}
        return out


# the collector is a third subscriber of joint_states, reference and effort_command, each
# waited for on the publisher's side as the recorder is
COUNTING_THE_COLLECTOR = {
    'plant_simulator': {'min_subscribers': 3}, 'reference_generator': {'min_subscribers': 3},
    'adaptive_controller': {'min_subscribers': {
        'effort_command': 3, 'effort_controller_commands': 1, 'state': 1}}}


def run_with_collector(name, duration, tmp_path):
    domain = new_domain_id()
    ros = InProcess(domain)
    collector = ros.add(Collector(ros.context))
    ros.start()
    try:
        summary = run_experiment(f'{CONFIG}/{name}.yaml', str(tmp_path), duration=duration,
                                 domain_id=domain, plot=False,
                                 extra_args=COUNTING_THE_COLLECTOR)
    finally:
        ros.close()
    return summary, collector.by_stamp()


def offline(name, duration):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    plant, reference, controller = exp.build()
    return run_closed_loop(plant, reference, controller, exp.sample_period_ns,
                           steps_of(duration, exp.sample_period_ns))


# each example's whole run but van der Pol's (20 s of its 60 s, to keep the suite short;
# README, Nodes, says so)
CASES = {'one_link': 2.0, 'flexible_joint': 1.5, 'van_der_pol': 20.0,
         'flexible_joint_paper': 1.5, 'two_link': 4.0, 'two_link_mujoco': 4.0,
         'flexible_joint_1khz': 1.5}


@pytest.fixture(scope='module', params=list(CASES))
def experiment(request, tmp_path_factory):
    name = request.param
    summary, data = run_with_collector(name, CASES[name], tmp_path_factory.mktemp(name))
    return name, summary, data


def test_every_process_exits_cleanly(experiment):
    _, summary, _ = experiment
    assert summary['exit_codes'] == {'mcap_recorder': 0, 'adaptive_controller': 0,
                                     'reference_generator': 0, 'plant_simulator': 0}


def test_bounds_on_what_a_subscriber_received(experiment):
    # The simulator, the reference generator and the controller wait for this subscriber, each
    # on its own side (COUNTING_THE_COLLECTOR), so it holds every sample of the three topics;
    # the bounds hold on them and on the recording too.
    name, summary, data = experiment
    js, ref, cmd = data['joint_states'], data['reference'], data['effort_command']
    samples = steps_of(CASES[name], load_experiment(f'{CONFIG}/{name}.yaml').sample_period_ns) + 1
    assert len(js) == samples and set(cmd) == set(js)
    assert name == 'van_der_pol' or set(ref) >= set(js)
    recorded = read_trajectory(summary['mcap'])
    if name == 'flexible_joint_1khz':      # integral action: x = [sigma, e1, ...]
        assert recorded.integral_states == 1 and len(recorded.t_ns) == samples
        e1 = recorded.positions[:, 0] - recorded.reference[:, 0]
        assert np.abs(e1).max() == pytest.approx(RATE_CASES[name][0][0], rel=1e-3)
        assert np.array_equal(np.abs(recorded.x[:, 1]), np.abs(e1))
        return
    stamps = sorted(js)
    u = np.array([cmd[t].effort[0] for t in stamps])
    # within the figures the offline runs are held to (test_examples.FIGURES): the same
    # numbers reach a subscriber in another process
    within = 1 + 1e-9
    if name == 'one_link':
        e = np.array([js[t].position[0] - ref[t].position[0] for t in stamps])
        assert np.abs(e).max() <= FIGURES['one_link max |e|'] * within
        assert np.abs(recorded.x[:, 0]).max() == pytest.approx(FIGURES['one_link max |e|'],
                                                               rel=1e-9)
    elif name == 'flexible_joint':
        e = np.array([js[t].position[0] - ref[t].position[0] for t in stamps])
        assert np.abs(e).max() <= FIGURES['flexible max |e1|'] * within
        assert np.abs(u).max() <= FIGURES['flexible max |u|'] * within
        assert np.abs(recorded.u).max() == pytest.approx(FIGURES['flexible max |u|'], rel=1e-9)
    elif name.startswith('two_link'):      # the package's arm, or MuJoCo's
        # both joints in the command, by name; the error per joint from the reference's
        # q1_r and q2_r against the shoulder's and the elbow's positions
        assert all(list(cmd[t].name) == ['shoulder', 'elbow'] for t in stamps)
        e = np.array([[js[t].position[j] - ref[t].position[3 * j] for j in (0, 1)]
                      for t in stamps])
        assert np.all(np.abs(e).max(axis=0) <= np.array(ARM_FIGURES['1 kHz max |e|']) * within)
        u = np.array([cmd[t].effort for t in stamps])
        assert np.all(np.abs(u).max(axis=0) <= np.array(ARM_FIGURES['1 kHz max |u|']) * within)
        assert np.abs(recorded.x[:, :2]).max(axis=0).tolist() == pytest.approx(
            ARM_FIGURES['1 kHz max |e|'], rel=1e-9)
    elif name == 'flexible_joint_paper':
        assert np.abs(recorded.u).max() <= FIGURES['paper gains max |u|'] * within
        assert np.abs(recorded.positions[:, 0]).max() < 1e-3      # the link barely moves
    else:
        x = np.array([[js[t].position[0], js[t].velocity[0]] for t in sorted(js)])
        assert np.linalg.norm(x[-1]) < 0.15 * np.linalg.norm(x[0])
        assert np.abs(u).max() <= FIGURES['vdp max |u|'] * within


def test_lock_step_equals_the_offline_runner(experiment):
    name, summary, _ = experiment
    recorded = read_trajectory(summary['mcap'])
    reference = offline(name, CASES[name])
    # the same numbers, not close ones: difference 0, as the README says
    assert np.array_equal(recorded.t_ns, reference.t_ns)
    for field in ('positions', 'velocities', 'reference', 'u', 'x', 'V_s', 'adaptive'):
        assert np.array_equal(getattr(recorded, field), getattr(reference, field)), field


def test_every_recorded_message_decodes_in_foxglove(experiment):
    _, summary, _ = experiment
    assert_foxglove_decodes_everything(summary['mcap'], T.RUN_TOPICS)


def test_a_clean_run_logs_no_error(experiment):
    # The simulator finishing is the end of the run, not a fault; test_recipe.py lets the
    # controller outlive the simulator past its watchdog (INFO there, no ERROR), and test_faults.py
    # holds that a simulator killed mid-run still trips it as an error.
    _, summary, _ = experiment
    logs = Path(summary['mcap']).parent / 'logs'
    for node in summary['exit_codes']:
        text = (logs / f'{node}.log').read_text()
        assert '[ERROR]' not in text and 'Traceback' not in text, node
