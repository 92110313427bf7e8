"""The offline runner's MCAP: rosbag2's form, read by an independent reader, round-trips."""

import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.recording import topics as T
from adaptive_ros.recording.run_file import read_trajectory, write_trajectory
from adaptive_ros.recording.schemas import ros2msg_schema, type_hash
from adaptive_ros.tools import plot, sim
from conftest import CONFIG


@pytest.fixture(scope='module', params=['van_der_pol', 'one_link', 'flexible_joint'])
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
    """rosbag2 names each dependency exactly as the field spells it (pkg/Type, no /msg/)."""
    assert ros2msg_schema('sensor_msgs/msg/JointState') == JOINT_STATE_SCHEMA
    assert ros2msg_schema('sensor_msgs/JointState') == JOINT_STATE_SCHEMA


@pytest.mark.parametrize('type_name', sorted(set(T.RUN_TOPICS.values()) | {'rosgraph_msgs/msg/Clock'}))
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
    out, summary = run_dir
    saved = json.loads((out / 'summary.json').read_text())
    assert saved['max_position_error'] == summary['max_position_error']
    assert saved['all_finite'] is True


def test_write_then_read_round_trip_is_exact(tmp_path):
    exp = load_experiment(f'{CONFIG}/one_link.yaml')
    plant, reference, controller = exp.build()
    tr = run_closed_loop(plant, reference, controller, exp.sample_period_ns, 300)
    write_trajectory(str(tmp_path / 'run.mcap'), tr)
    back = read_trajectory(str(tmp_path / 'run.mcap'))
    assert np.array_equal(back.t_ns, tr.t_ns)
    for field in ('positions', 'velocities', 'applied_effort', 'reference', 'u', 'x', 'V_s',
                  'adaptive'):
        assert np.array_equal(getattr(back, field), getattr(tr, field)), field
    assert back.joint_names == tr.joint_names and back.state_names == tr.state_names


def test_figures_from_a_run(run_dir, tmp_path):
    out, _ = run_dir
    paths = plot.plot_run(str(out / 'run.mcap'), str(tmp_path))
    assert [Path(p).name for p in paths] == ['phase.png', 'states.png', 'error.png',
                                             'effort.png', 'adaptive.png']
    for p in paths:
        assert Path(p).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and Path(p).stat().st_size > 10_000


def test_sim_cli_reports_bad_config(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('adaptive_controller: 3\n')
    assert sim.main([str(bad)]) == 2
    assert 'adaptive_controller' in capsys.readouterr().err
