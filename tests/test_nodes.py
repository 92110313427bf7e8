"""
The three nodes in separate processes, lock-step, launch-free (adaptive-ros-experiment).

Each run has its own ROS_DOMAIN_ID and discovery stays on loopback. The recorder is the
subscriber in another process whose messages are checked: it holds every sample of every
topic, the bounds are those of the offline tests, and the trajectory equals the offline
runner's.
"""

from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from test_examples import FIGURES
from test_robot_rates import CASES as RATE_CASES
from test_two_link import FIGURES as ARM_FIGURES

from adaptive_ros import topics as T
from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording.mcap_io import read_messages
from adaptive_ros.recording.mcap_io import stamp_ns
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools.experiment import run_experiment
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG
from foxglove_check import assert_foxglove_decodes_everything
from ros_helpers import new_domain_id


def received(mcap_path) -> dict:
    """Return {topic: {stamp: message}} of what the recorder took (the first of a stamp)."""
    out = defaultdict(dict)
    for topic, _, msg in read_messages(mcap_path, topics=[T.JOINT_STATES, T.REFERENCE,
                                                          T.EFFORT_COMMAND]):
        out[topic.lstrip('/')].setdefault(stamp_ns(msg.header.stamp), msg)
    return out


def offline(name, duration):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    plant, reference, controller = exp.build()
    return run_closed_loop(plant, reference, controller, exp.sample_period_ns,
                           steps_of(duration, exp.sample_period_ns))


# Each example as long as its figures need, so that the run reaches every figure held below
# (a 4-process lock-step loop runs some 800 samples/s here): one-link past its largest error
# (0.146 s), effort (0.084 s) and the mass change (0.5 s); the flexible joint past its largest
# error (0.859 s) and effort (1.001 s); the paper's gains past their largest effort (0.999 s);
# the arms past their largest errors (1.04, 2.06 s) and efforts (3.03 s); van der Pol past
# its largest effort (9.01 s), to 10 s of its 60; the flexible joint at 1 kHz its whole move;
# the UR5 from its description past the payload (0.5 s): six joints through MuJoCo and
# Pinocchio in separate processes; Slotine-Li in the controller node (controller:
# slotine_li) a third of a second. The offline tests (test_examples, test_two_link,
# test_robot_rates, test_arm, test_baselines) run the whole of each.
CASES = {'one_link': 0.6, 'flexible_joint': 1.002, 'van_der_pol': 10.0,
         'flexible_joint_paper': 1.0, 'two_link': 3.1, 'two_link_mujoco': 3.1,
         'flexible_joint_1khz': 1.5, 'ur5_1khz': 0.6, 'ur5_1khz_slotine_li': 0.3}
#: van der Pol's |x(10 s)| / |x(0)| (the offline runner's, to the digits measured)
VDP_DECAY_10S = 0.2625552911170486


@pytest.fixture(scope='module', params=list(CASES))
def experiment(request, tmp_path_factory):
    name = request.param
    summary = run_experiment(f'{CONFIG}/{name}.yaml', str(tmp_path_factory.mktemp(name)),
                             duration=CASES[name], domain_id=new_domain_id(), plot=False)
    summary['trajectory'] = read_trajectory(summary['mcap'])        # read once, for all
    return name, summary, received(summary['mcap'])


def test_every_process_exits_cleanly(experiment):
    _, summary, _ = experiment
    assert summary['exit_codes'] == {'mcap_recorder': 0, 'adaptive_controller': 0,
                                     'reference_generator': 0, 'plant_simulator': 0}


def test_bounds_on_what_a_subscriber_received(experiment):
    # The simulator, the reference generator and the controller wait for the recorder, each
    # on its own side (config/record.yaml), so it holds every sample of the three topics;
    # the bounds hold on what it received.
    name, summary, data = experiment
    js, ref, cmd = data['joint_states'], data['reference'], data['effort_command']
    samples = steps_of(CASES[name], load_experiment(f'{CONFIG}/{name}.yaml').sample_period_ns) + 1
    assert len(js) == samples and set(cmd) == set(js)
    assert name == 'van_der_pol' or set(ref) >= set(js)
    recorded = summary['trajectory']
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
    elif name.startswith('ur5_1khz'):
        # each joint's command by the description's name, and what the recorder received
        # is the offline run's, number for number
        run = offline(name, CASES[name])
        assert all(list(cmd[t].name) == list(run.command_joints) for t in stamps)
        assert len(run.command_joints) == 6
        u = np.array([cmd[t].effort for t in stamps])
        assert np.array_equal(u, run.u)
        q = np.array([[js[t].position[js[t].name.index(j)] for j in run.joint_names]
                      for t in stamps])
        assert np.array_equal(q, run.positions)
    elif name == 'flexible_joint_paper':
        assert np.abs(recorded.u).max() <= FIGURES['paper gains max |u|'] * within
        assert np.abs(recorded.positions[:, 0]).max() < 1e-3      # the link barely moves
    else:
        x = np.array([[js[t].position[0], js[t].velocity[0]] for t in sorted(js)])
        decay = np.linalg.norm(x[-1]) / np.linalg.norm(x[0])
        assert decay == pytest.approx(VDP_DECAY_10S, rel=1e-9)
        assert np.abs(u).max() <= FIGURES['vdp max |u|'] * within


def test_lock_step_equals_the_offline_runner(experiment):
    name, summary, _ = experiment
    recorded = summary['trajectory']
    reference = offline(name, CASES[name])
    # the same numbers, not close ones: difference 0, as doc/nodes.md says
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
