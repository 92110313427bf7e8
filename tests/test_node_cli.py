"""Nodes as programs: bad configurations, --help, colcon build, ~/reset and ~/freeze."""

import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger
import yaml

from adaptive_ros.dds import discovery_env
from adaptive_ros.dds import PROFILE
from adaptive_ros.dds import PROFILE_VARIABLE
from adaptive_ros.nodes.common import QOS
from adaptive_ros.nodes.common import to_ns
from conftest import CONFIG
from conftest import ROOT
from ros_helpers import call_service
from ros_helpers import InProcess
from ros_helpers import isolated_env
from ros_helpers import new_domain_id
from ros_helpers import node_process
from ros_helpers import refuse_in_one_process
from ros_helpers import send_one_link_sample
from test_config import base
from test_config import MALFORMED

NODES = ['plant_simulator', 'reference_generator', 'adaptive_controller']


def write_config(tmp_path, mutate, name='one_link'):
    with open(f'{CONFIG}/{name}.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    mutate(tree)
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(tree))
    return str(path)


def section(tree, node):
    return tree[f'/**/{node}']['ros__parameters']


BAD = {
    'plant_simulator': [
        (lambda t: section(t, 'plant_simulator').update(initial_state=[0.0, 0.0, 1.0]),
         'plant_simulator.initial_state'),
        (lambda t: section(t, 'plant_simulator').update(substeps=2.5),
         'plant_simulator.substeps'),
        (lambda t: section(t, 'plant_simulator').update(plant='pendulum'),
         'plant_simulator.plant'),
        (lambda t: section(t, 'plant_simulator').update(min_clock_subscribers=-1),
         'plant_simulator.min_clock_subscribers'),
    ],
    'reference_generator': [
        (lambda t: section(t, 'reference_generator')['parameters'].update(a0=-16.0),
         'reference_generator.parameters.a0/a1'),
        (lambda t: section(t, 'reference_generator').update(reference='spline'),
         'reference_generator.reference'),
        (lambda t: section(t, 'reference_generator').update(shape=1.0),
         'reference_generator.shape'),
        (lambda t: section(t, 'reference_generator').update(min_subscribers=-1),
         'reference_generator.min_subscribers'),
    ],
    'adaptive_controller': [
        (lambda t: section(t, 'adaptive_controller').update(A_c=[1.0, 2.0, 3.0]),
         'adaptive_controller.A_c'),
        (lambda t: section(t, 'adaptive_controller').update(R=[100.0, -500.0]),
         'adaptive_controller.R'),
        (lambda t: section(t, 'adaptive_controller').update(Y=[6000]),
         'adaptive_controller.Y'),
    ],
}


def assert_refused(code, text, name):
    """Exit code 2 and one 'bad configuration' line quoting the whole parameter name."""
    assert code == 2, text
    lines = [line for line in text.splitlines() if 'bad configuration' in line]
    assert len(lines) == 1, text
    assert f"parameter '{name}': expected " in lines[0] and ', received ' in lines[0], text
    assert 'Traceback' not in text, text


BAD_CASES = [(n, i) for n in NODES for i in range(len(BAD[n]))]


@pytest.mark.parametrize('node, case', BAD_CASES)
def test_bad_configuration_exits_nonzero_naming_the_parameter(refused, node, case):
    mutate, name = BAD[node][case]
    assert_refused(*refused[('bad', node, case)], name)


# The offline loader's table, run against the node that owns each parameter. Left out: the
# checks that need two nodes' files at once (a controller joint the plant lacks, a reference
# that lacks a signal), which a single node cannot see; the experiment runner makes them.
CROSS_NODE = {'unknown joint', 'wrong reference for the structure', 'missing section',
              'unknown node'}
OWNER = {'/**/adaptive_controller': 'adaptive_controller',
         '/**/plant_simulator': 'plant_simulator',
         '/**/reference_generator': 'reference_generator', '/**': 'plant_simulator'}


def _owner(mutate):
    tree, before = base(), base()
    mutate(tree)
    return next(OWNER[k] for k in tree
                if yaml.safe_dump(tree.get(k)) != yaml.safe_dump(before.get(k)))


NODE_TABLE = [(label, mutate, name) for label, mutate, name in MALFORMED
              if label not in CROSS_NODE]


@pytest.mark.parametrize('label, mutate, name', NODE_TABLE, ids=[c[0] for c in NODE_TABLE])
def test_malformed_table_on_the_owning_node(refused, label, mutate, name):
    assert_refused(*refused[('table', label)], name)


def root_sections_only(tmp_path) -> str:
    """Return one_link.yaml with its sections for the root namespace only ('name:')."""
    with open(f'{CONFIG}/one_link.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    path = tmp_path / 'root_only.yaml'
    path.write_text(yaml.safe_dump({k.replace('/**/', ''): v for k, v in tree.items()}))
    return str(path)


@pytest.fixture(scope='module')
def refused(tmp_path_factory):
    """
    Every refusal of this module run in one process (tests/refusals.py, discovery off).

    Returns {case: (exit code, output)}: ('bad', node, i), ('table', label),
    ('namespace', node).
    """
    cases = {}
    for node, i in BAD_CASES:
        path = write_config(tmp_path_factory.mktemp('bad'), BAD[node][i][0])
        cases[('bad', node, i)] = (node, ['--ros-args', '--params-file', path])
    for label, mutate, _ in NODE_TABLE:
        path = write_config(tmp_path_factory.mktemp('table'), mutate)
        cases[('table', label)] = (_owner(mutate), ['--ros-args', '--params-file', path])
    root_only = root_sections_only(tmp_path_factory.mktemp('namespace'))
    for node in NODES:
        cases[('namespace', node)] = (node, ['--ros-args', '--params-file', root_only, '-r',
                                             '__ns:=/robot1'])
    keys = list(cases)
    rows = [{'entry': f'adaptive_ros.nodes.{cases[k][0]}:main', 'argv': cases[k][1],
             'cwd': str(tmp_path_factory.mktemp('cwd'))} for k in keys]
    results = refuse_in_one_process(rows, tmp_path_factory.mktemp('batch'))
    return {k: (r['code'], r['output']) for k, r in zip(keys, results)}


def test_a_refusal_is_the_same_in_a_process_of_its_own(tmp_path, refused):
    # what the batch found, through a node process started as the others are
    mutate, name = BAD['adaptive_controller'][0]
    proc = node_process('adaptive_controller', '--params-file', write_config(tmp_path, mutate),
                        domain_id=None)
    text = proc.communicate(timeout=60)[0].decode()
    assert_refused(proc.returncode, text, name)
    assert refused[('bad', 'adaptive_controller', 0)][0] == proc.returncode


@pytest.mark.parametrize('node', NODES)
def test_a_namespaced_node_without_its_section_says_so(refused, node):
    # A root-namespace section does not match /robot1/<node>: the node names itself and the file's
    # sections, and exits 2 (it used to run another experiment without a word).
    code, text = refused[('namespace', node)]
    selector = {'plant_simulator': 'plant', 'reference_generator': 'reference',
                'adaptive_controller': 'structure'}[node]
    assert code == 2, text
    assert f"parameter '/robot1/{node}.{selector}': expected a value" in text, text
    assert f"'{node}'" in text and '/**/' in text      # its sections, and the form that works


@pytest.mark.parametrize('node', NODES + ['mcap_recorder', 'mcap_replayer'])
def test_help(node):
    out = subprocess.run([sys.executable, '-m', f'adaptive_ros.nodes.{node}', '--help'],
                         capture_output=True, text=True, timeout=60, env=isolated_env())
    assert out.returncode == 0
    assert out.stdout.startswith(f'usage: {node}')
    assert '--params-file' in out.stdout


@pytest.mark.skipif(shutil.which('colcon', path=os.path.dirname(sys.executable)) is None,
                    reason='colcon is not installed in this environment')
def test_colcon_build_installs_executables_index_and_config(tmp_path):
    src = tmp_path / 'ws' / 'src' / 'adaptive_ros'
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        '.venv', 'runs', '.git', 'build', 'install', 'log', '__pycache__', '*.egg-info',
        'node_modules'))
    ws = tmp_path / 'ws'
    colcon = os.path.join(os.path.dirname(sys.executable), 'colcon')
    build = subprocess.run([colcon, 'build'], cwd=ws, capture_output=True, text=True,
                           timeout=300, env=isolated_env())
    assert build.returncode == 0, build.stdout + build.stderr
    prefix = ws / 'install' / 'adaptive_ros'
    for exe in ['plant_simulator', 'reference_generator', 'adaptive_controller',
                'mcap_recorder', 'adaptive-ros-experiment', 'adaptive-ros-sim']:
        assert os.access(prefix / 'lib' / 'adaptive_ros' / exe, os.X_OK), exe
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' /
            'adaptive_ros').exists()
    share = prefix / 'share' / 'adaptive_ros' / 'config'
    assert sorted(p.name for p in share.iterdir()) == \
        sorted([p for p in os.listdir(CONFIG) if p.endswith('.yaml')]
               + ['campaigns', 'envelopes', 'models', 'tuning'])
    assert sorted(p.name for p in (share / 'envelopes').iterdir()) == \
        sorted(os.listdir(os.path.join(CONFIG, 'envelopes')))
    assert sorted(p.name for p in (share / 'models').iterdir()) == \
        sorted(os.listdir(os.path.join(CONFIG, 'models')))
    assert (prefix / 'share' / 'adaptive_ros' / 'package.xml').exists()
    # The installed executable starts and imports the installed package.
    script = (f'. "{ws}/install/setup.sh" && "{prefix}/lib/adaptive_ros/adaptive_controller" '
              f'--help && "{prefix}/lib/adaptive_ros/adaptive-ros-sim" '
              f'"{prefix}/share/adaptive_ros/config/one_link.yaml" --duration 0.01 && '
              # the MJCF model found in the install's share directory, from another directory
              f'"{prefix}/lib/adaptive_ros/adaptive-ros-sim" '
              f'"{prefix}/share/adaptive_ros/config/two_link_mujoco.yaml" --duration 0.01 && '
              # the Fast DDS profile the tools set, installed with the package
              f'"{sys.executable}" -c "import os; from adaptive_ros.dds import '
              f'PROFILE; print(\'profile\', PROFILE, os.path.isfile(PROFILE))"')
    run = subprocess.run(['bash', '-c', script], capture_output=True, text=True, timeout=120,
                         env=isolated_env(), cwd=tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    assert 'usage: adaptive_controller' in run.stdout and '101 samples' in run.stdout
    assert 'two_link_mujoco.yaml: 11 samples' in run.stdout
    profile = re.search(r'^profile (\S+) (\w+)$', run.stdout, re.M)
    assert profile.group(1).startswith(str(ws / 'install')) and profile.group(2) == 'True'
    # colcon test runs pytest (not unittest's "Ran 0 tests") and reports what it collected
    selection = 'tests/test_references.py'
    tested = subprocess.run([colcon, 'test', '--return-code-on-test-failure',
                             '--pytest-args', selection], cwd=ws, capture_output=True,
                            text=True, timeout=300, env=isolated_env())
    assert tested.returncode == 0, tested.stdout + tested.stderr
    collected = subprocess.run([sys.executable, '-m', 'pytest', '--collect-only', '-q',
                                selection], cwd=ROOT, capture_output=True, text=True)
    expected = int(re.search(r'(\d+) tests? collected', collected.stdout).group(1))
    result = subprocess.run([colcon, 'test-result', '--all'], cwd=ws, capture_output=True,
                            text=True, timeout=60)
    assert f'Summary: {expected} tests, 0 errors, 0 failures, 0 skipped' in result.stdout, \
        result.stdout + result.stderr
    assert expected > 10


class Probe(Node):
    """Feeds the controller states and references and calls its services."""

    def __init__(self, context):
        super().__init__('probe', context=context)
        self.pub_js = self.create_publisher(JointState, 'joint_states', QOS)
        self.pub_ref = self.create_publisher(JointState, 'reference', QOS)
        self.states = {}
        self.sub = self.create_subscription(
            JointState, 'adaptive_controller/state',
            lambda m: self.states.__setitem__(to_ns(m.header.stamp), m), QOS)
        self.reset = self.create_client(Trigger, 'adaptive_controller/reset')
        self.freeze = self.create_client(SetBool, 'adaptive_controller/freeze')

    def send(self, k, q=0.05):
        msg = send_one_link_sample(self.pub_ref, self.pub_js, k * 100_000, q, self.states)
        return np.array([msg.position[msg.name.index('K_0_0')],
                         msg.position[msg.name.index('K_0_1')]])


def test_reset_and_freeze_on_a_running_controller():
    domain = new_domain_id()
    controller = node_process('adaptive_controller', '--params-file',
                              f'{CONFIG}/one_link.yaml', domain_id=domain)
    ros = InProcess(domain)
    probe = ros.add(Probe(ros.context))
    ros.start()
    try:
        deadline = time.monotonic() + 30
        while not (probe.pub_js.get_subscription_count() and probe.sub.get_publisher_count()
                   and probe.pub_ref.get_subscription_count()
                   and probe.reset.service_is_ready() and probe.freeze.service_is_ready()):
            assert time.monotonic() < deadline, 'controller not discovered'
            time.sleep(0.02)
        K = [probe.send(k) for k in range(4)]           # K used at each sample
        assert np.array_equal(K[0], [0.0, 0.0])
        assert not np.array_equal(K[3], K[2])            # adapting with e != 0
        assert call_service(probe.freeze, SetBool.Request(data=True)).success
        frozen = [probe.send(k) for k in range(4, 8)]
        assert all(np.array_equal(f, frozen[0]) for f in frozen[1:])
        assert call_service(probe.freeze, SetBool.Request(data=False)).success
        moving = [probe.send(k) for k in range(8, 11)]
        assert not np.array_equal(moving[-1], moving[0])
        assert call_service(probe.reset, Trigger.Request()).success
        assert np.array_equal(probe.send(11), [0.0, 0.0])
    finally:
        ros.close()
        controller.send_signal(2)
        out = controller.communicate(timeout=20)[0].decode()
    assert controller.returncode == 0, out


def test_a_command_line_value_the_file_shadows_is_named_in_a_warning():
    # rcl applies the file's /** section (which -p joins) before the node's own section, so a -p of
    # a value that section sets does not take effect: the node says so.
    domain = new_domain_id()
    proc = node_process('reference_generator', '--params-file', f'{CONFIG}/one_link.yaml',
                        '-p', 'parameters.a0:=10.0', '-p', 'preview:=false', domain_id=domain)
    ros = InProcess(domain)
    probe = ros.add(Node('probe', context=ros.context))
    try:
        deadline = time.monotonic() + 30
        while 'reference_generator' not in probe.get_node_names():
            assert time.monotonic() < deadline, 'reference_generator not up'
            time.sleep(0.02)
    finally:
        ros.close()
    proc.send_signal(2)
    text = proc.communicate(timeout=20)[0].decode()
    assert proc.returncode == 0, text
    warnings = [line for line in text.splitlines() if 'did not take effect' in line]
    assert len(warnings) == 1 and '-p parameters.a0:=10.0' in warnings[0], text
    assert '(parameters.a0 = 16.0)' in warnings[0] and '/**/reference_generator' in warnings[0]


def test_discovery_env_sets_its_defaults_and_keeps_a_users_own():
    assert discovery_env({}) == {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
                                 PROFILE_VARIABLE: PROFILE}
    own = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'FASTDDS_DEFAULT_PROFILES_FILE': '/x.xml'}
    assert discovery_env(dict(own)) == own
    assert discovery_env({PROFILE_VARIABLE: '/y.xml'})[PROFILE_VARIABLE] == '/y.xml'
    assert os.path.isfile(PROFILE)
