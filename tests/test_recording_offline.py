"""The offline runner's MCAP: rosbag2's form, read by an independent reader, round-trips."""

import json
from pathlib import Path

from mcap.reader import make_reader
import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

from adaptive_ros import topics as T
from adaptive_ros.config import load_experiment
from adaptive_ros.core.supervisor import state_labels
from adaptive_ros.core.supervisor import state_vector
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording.mcap_io import Ros2McapWriter
from adaptive_ros.recording.run_file import joint_state
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.recording.run_file import write_samples
from adaptive_ros.recording.run_file import write_trajectory
from adaptive_ros.recording.schemas import ros2msg_schema
from adaptive_ros.recording.schemas import type_hash
from adaptive_ros.tools import plot
from adaptive_ros.tools import sim
from conftest import CONFIG


@pytest.fixture(scope='module', params=['van_der_pol', 'one_link', 'flexible_joint', 'two_link'])
def run_dir(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(request.param)
    summary = sim.simulate(f'{CONFIG}/{request.param}.yaml', duration=0.05, output=str(out))
    return out, summary


def test_every_message_decodes_with_rosbags(run_dir):
    out, summary = run_dir
    counts = {}
    store = get_typestore(Stores.ROS2_JAZZY)
    with AnyReader([out / 'run.mcap'], default_typestore=store) as reader:
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            assert msg is not None
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
    assert counts == summary['message_counts']
    assert set(counts) == set(T.RUN_TOPICS)
    assert len(set(counts.values())) == 1 and summary['samples'] in counts.values()


def test_file_is_in_rosbag2_form(run_dir):
    out, _ = run_dir
    with open(out / 'run.mcap', 'rb') as fh:
        reader = make_reader(fh)
        header = reader.get_header()
        summary = reader.get_summary()
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert header.profile == 'ros2'
    assert metadata['rosbag2']['ROS_DISTRO'] == 'jazzy'
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        assert channel.message_encoding == 'cdr'
        assert schema.encoding == 'ros2msg'
        assert schema.name == T.RUN_TOPICS[channel.topic]
        assert schema.data.decode() == ros2msg_schema(schema.name)
        assert 'offered_qos_profiles' in channel.metadata
        assert channel.metadata['topic_type_hash'] == type_hash(schema.name)


JOINT_STATE_SCHEMA = """std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
"""


def test_schema_text_is_rosbag2s():
    # rosbag2 names each dependency exactly as the field spells it (pkg/Type, no /msg/).
    assert ros2msg_schema('sensor_msgs/msg/JointState') == JOINT_STATE_SCHEMA
    assert ros2msg_schema('sensor_msgs/JointState') == JOINT_STATE_SCHEMA


@pytest.mark.parametrize('type_name',
                         sorted(set(T.RUN_TOPICS.values()) | {'rosgraph_msgs/msg/Clock'}))
def test_every_dependency_is_named_as_its_field_spells_it(type_name):
    blocks = ros2msg_schema(type_name).split('\n' + '=' * 80 + '\n')
    field_types = set()
    for block in blocks:
        for line in block.splitlines():
            if line and not line.startswith('MSG: '):
                field_types.add(line.split()[0].split('[')[0])
    names = [block.splitlines()[0][len('MSG: '):] for block in blocks[1:]]
    assert names and all(n in field_types and '/msg/' not in n for n in names)
    assert len(names) == len(set(names))


def test_type_hash_is_the_installed_one():
    import json
    table = json.loads((get_share('sensor_msgs') / 'msg/JointState.json').read_text())
    assert type_hash('sensor_msgs/msg/JointState') == table['type_hashes'][0]['hash_string']
    assert type_hash('sensor_msgs/msg/JointState').startswith('RIHS01_')
    assert type_hash('no_such_pkg/msg/Nothing') is None


def get_share(pkg):
    import sys
    return Path(sys.prefix) / 'share' / pkg


def test_summary_json(run_dir):
    # summary.json says what the recording holds, recomputed here from the file.
    out, _ = run_dir
    saved = json.loads((out / 'summary.json').read_text())
    tr = read_trajectory(str(out / 'run.mcap'))
    assert saved['samples'] == len(tr.t_ns)
    assert saved['duration_s'] == tr.t[-1]
    # each joint's error from its position and its reference (q1_r, q2_r for an arm)
    e = np.abs(tr.x[:, :1])
    if tr.reference_names:
        names = list(tr.reference_names)
        cols = [names.index(f'q{j + 1}_r') for j in range(len(tr.error_joints))] \
            if 'q1_r' in names else [0]
        e = np.abs(tr.positions[:, :len(cols)] - tr.reference[:, cols])
    assert saved['max_position_error'] == pytest.approx(float(e.max()), rel=1e-12)
    assert list(saved['max_position_error_by_joint'].values()) == pytest.approx(
        e.max(axis=0).tolist(), rel=1e-12)
    assert saved['max_abs_effort'] == float(np.abs(tr.u).max())
    assert saved['final_effort'] == [float(v) for v in tr.u[-1]]
    assert saved['all_finite'] is True
    with open(out / 'run.mcap', 'rb') as fh:
        stats = make_reader(fh).get_summary().statistics
    assert sum(saved['message_counts'].values()) == stats.message_count


@pytest.mark.parametrize('name', ['one_link', 'flexible_joint_1khz'])
def test_write_then_read_round_trip_is_exact(tmp_path, name):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    plant, reference, controller = exp.build()
    tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 300)
    write_trajectory(str(tmp_path / 'run.mcap'), tr)
    back = read_trajectory(str(tmp_path / 'run.mcap'))
    assert np.array_equal(back.t_ns, tr.t_ns)
    for field in ('positions', 'velocities', 'applied_effort', 'reference', 'u', 'x', 'V_s',
                  'adaptive'):
        assert np.array_equal(getattr(back, field), getattr(tr, field)), field
    assert back.joint_names == tr.joint_names and back.state_names == tr.state_names
    # the integral states (flexible_joint_1khz: sigma in front of x) are known by name
    assert back.integral_states == tr.integral_states == (name == 'flexible_joint_1khz')
    assert back.summary()['max_position_error'] == tr.summary()['max_position_error']


def test_a_zero_held_later_at_an_answered_stamp_leaves_the_answer(tmp_path):
    # The controller's watchdog (no state for 0.5 s after the run) and its deactivation
    # command zero at the last stamp answered; a recorder still running records it after the
    # answer. The sample is the answer (a CI run read the zero: lock-step != offline).
    exp = load_experiment(f'{CONFIG}/one_link.yaml')
    tr = run_closed_loop(*exp.build(), exp.sample_period_ns, 50)
    last, later = int(tr.t_ns[-1]), int(tr.t_ns[-1]) + 600_000_000
    labels = state_labels(tr.state_names, tr.x.shape[1])
    with Ros2McapWriter(str(tmp_path / 'run.mcap')) as w:
        for topic, type_name in T.RUN_TOPICS.items():
            w.add_topic(topic, type_name)
        write_samples(w, tr)
        w.write(T.EFFORT_COMMAND, joint_state(last, tr.command_joints, effort=[0.0]), later)
        w.write(T.CONTROLLER_STATE, joint_state(last, labels, state_vector(
            tr.adaptive[-1], tr.V_s[-1], tr.x[-1], True, False)), later)
    assert tr.u[-1, 0] != 0.0
    back = read_trajectory(str(tmp_path / 'run.mcap'))
    assert np.array_equal(back.u, tr.u) and np.array_equal(back.saturated, tr.saturated)


def test_figures_from_a_run(run_dir, tmp_path, monkeypatch):
    # Each figure plots the recording's own numbers, on labelled axes with units; each
    # joint's error is named by the joint, and V_s is drawn on the decades the run holds.
    out, _ = run_dir
    figures = {}
    save = plot._save

    def keep(fig, path):
        figures[Path(path).name] = [(ax.get_xlabel(), ax.get_ylabel(),
                                     [(line.get_xdata(), line.get_ydata(), line.get_label())
                                      for line in ax.get_lines()], ax.get_ylim())
                                    for ax in fig.axes]
        return save(fig, path)
    monkeypatch.setattr(plot, '_save', keep)
    paths = plot.plot_run(str(out / 'run.mcap'), str(tmp_path))
    assert [Path(p).name for p in paths] == ['phase.png', 'states.png', 'error.png',
                                             'effort.png', 'adaptive.png']
    for p in paths:
        assert Path(p).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    tr = read_trajectory(str(out / 'run.mcap'))
    joints = tr.error_joints
    assert joints == {'van_der_pol': ('oscillator',), 'two_link': ('shoulder', 'elbow')}.get(
        out.name.rstrip('0123456789'), ('link',))
    n = len(joints)
    assert len(figures['phase.png']) == n                   # one portrait per joint
    for j, (xl, yl, lines, _) in enumerate(figures['phase.png']):
        assert joints[j] in xl and '[rad]' in xl and '[rad/s]' in yl
        assert np.array_equal(lines[0][0], tr.x[:, j])
        assert np.array_equal(lines[0][1], tr.x[:, n + j])  # its velocity error
    for j, (xl, yl, lines, _) in enumerate(figures['states.png']):
        assert xl == 'time [s]' and yl == 'position [rad]'
        assert np.array_equal(lines[0][0], tr.t)
        assert np.array_equal(lines[0][1], tr.positions[:, j])
    (_, yl, errors, _), (_, _, rest, _), (xl, _, v_lines, ylim) = figures['error.png']
    assert yl == 'position error [rad]' and xl == 'time [s]'
    assert [label for _, _, label in errors] == list(joints)
    for j, (_, y, _) in enumerate(errors):
        assert np.array_equal(y, tr.x[:, j])
    assert len(errors) + len(rest) == tr.x.shape[1]
    for j in range(n):                                      # the velocity errors, by name
        assert rest[j][2] == f'{joints[j]} velocity error'
        assert np.array_equal(rest[j][1], tr.x[:, n + j])
    top = np.nanmax(tr.V_s)
    assert ylim == pytest.approx((top * 1e-12, top * 3))    # not from 1e-300
    assert np.array_equal(v_lines[0][1], np.clip(tr.V_s, top * 1e-12, None))
    (xl, yl, lines, _), = figures['effort.png']
    assert xl == 'time [s]' and yl == 'effort [N m]'
    assert np.array_equal(lines[0][1], tr.u[:, 0])
    plotted = [y for _, _, lines, _ in figures['adaptive.png'] for _, y, _ in lines]
    assert len(plotted) == tr.adaptive.shape[1]
    for i, y in enumerate(plotted):
        assert np.array_equal(y, tr.adaptive[:, i])
    assert figures['adaptive.png'][-1][0] == 'time [s]'


def test_a_summary_gives_the_largest_error_over_the_joints_and_each_joints(run_dir):
    # what the runner prints first: for an arm the largest of every joint's, and each by name
    out, summary = run_dir
    tr = read_trajectory(str(out / 'run.mcap'))
    per_joint = np.abs(tr.x[:, :len(tr.error_joints)]).max(axis=0)
    assert summary['max_position_error_by_joint'] == dict(zip(tr.error_joints,
                                                              per_joint.tolist()))
    assert summary['max_position_error'] == per_joint.max()
    final = np.abs(tr.x[-1, :len(tr.error_joints)])
    assert summary['final_position_error_by_joint'] == dict(zip(tr.error_joints,
                                                                final.tolist()))
    assert summary['final_position_error'] == final.max()


def test_sim_cli_reports_bad_config(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('adaptive_controller: 3\n')
    assert sim.main([str(bad)]) == 2
    assert 'adaptive_controller' in capsys.readouterr().err
