"""
Every executable answers bad input with one line and exit code 2, before doing any work.

Each row runs one executable's ``main`` on one bad input, as its console script does: the
exit code is 2, stderr and stdout hold no traceback, and exactly one line names the
argument, what was expected and what was received. The rows run in one process
(tests/refusals.py: start-up is most of a refusal's cost), and each executable's first row
again as a process of its own, through its installed console script. Every console script
of setup.py must have rows here. A refusal meets no one: discovery is off for them all.
"""

import ast
import os
import subprocess
import sys

import pytest

from conftest import CONFIG
from conftest import ROOT
from ros_helpers import isolated_env
from ros_helpers import refuse_in_one_process

BIN = os.path.dirname(sys.executable)
NODES = {'plant_simulator', 'reference_generator', 'adaptive_controller', 'mcap_recorder',
         'mcap_replayer'}


def entry_points() -> dict:
    """Return {console script: 'module:function'} of setup.py."""
    tree = ast.parse(open(os.path.join(ROOT, 'setup.py'), encoding='utf-8').read())
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for key, value in zip(node.keys, node.values):
                if isinstance(key, ast.Constant) and key.value == 'console_scripts':
                    pairs = [ast.literal_eval(v).split('=') for v in value.elts]
                    return {name.strip(): entry.strip() for name, entry in pairs}
    raise AssertionError('no console_scripts in setup.py')


def console_scripts() -> set:
    return set(entry_points())


@pytest.fixture(scope='module')
def files(tmp_path_factory):
    """Return a file that is not MCAP, one that is not YAML, a truncated recording, a directory."""
    d = tmp_path_factory.mktemp('inputs')
    (d / 'notes.txt').write_text('not a recording\n')
    (d / 'binary.yaml').write_bytes(b'\x00\xff\xfe: [\n\x89')
    (d / 'a_dir').mkdir()
    import yaml
    tree = yaml.safe_load(open(f'{CONFIG}/one_link.yaml', encoding='utf-8'))
    tree['/**/plant_simulator']['ros__parameters']['plant'] = 'builtins:print'
    (d / 'print_plant.yaml').write_text(yaml.safe_dump(tree))
    # MuJoCo plants: a model file that is not there, one that is not MJCF, one whose
    # actuator is not an effort (motor) actuator
    model = open(f'{CONFIG}/models/two_link.xml', encoding='utf-8').read()
    (d / 'position.xml').write_text(model.replace(
        '<motor name="elbow_motor" joint="elbow" gear="1"/>',
        '<position name="elbow_motor" joint="elbow" kp="10"/>'))
    for name, path in (('mj_missing', d / 'missing.xml'), ('mj_not_mjcf', d / 'notes.txt'),
                       ('mj_position', d / 'position.xml')):
        tree = yaml.safe_load(open(f'{CONFIG}/two_link_mujoco.yaml', encoding='utf-8'))
        tree['/**/plant_simulator']['ros__parameters']['parameters']['model'] = str(path)
        (d / f'{name}.yaml').write_text(yaml.safe_dump(tree))
    # arms from their descriptions: the controller's description (the plant's is the UR5's)
    # not XML, not a URDF, a floating base, a negative mass; a locked joint the Panda
    # lacks; the plant's description with a floating base or a negative mass; an MJCF
    # whose mesh is not there
    urdf = open(f'{CONFIG}/models/two_link.urdf', encoding='utf-8').read()
    descriptions = {
        'd_not_xml': urdf.replace('<robot name="two_link">', '<robot name="two_link"'),
        'd_not_urdf': '<?xml version="1.0"?>\n<notarobot/>\n',
        'd_floating': urdf.replace('type="revolute">\n    <parent link="base"/>',
                                   'type="floating">\n    <parent link="base"/>'),
        'd_mass': urdf.replace('<mass value="1.0"/>', '<mass value="-1.0"/>', 1)}
    for name, text in descriptions.items():
        (d / f'{name}.urdf').write_text(text)
        tree = yaml.safe_load(open(f'{CONFIG}/ur5_1khz.yaml', encoding='utf-8'))
        tree['/**/adaptive_controller']['ros__parameters']['parameters']['description'] = \
            str(d / f'{name}.urdf')
        (d / f'{name}.yaml').write_text(yaml.safe_dump(tree))
        tree = yaml.safe_load(open(f'{CONFIG}/ur5_1khz.yaml', encoding='utf-8'))
        plant = tree['/**/plant_simulator']['ros__parameters']['parameters']
        plant['model'] = str(d / f'{name}.urdf')
        del plant['payload_body']
        (d / f'p_{name}.yaml').write_text(yaml.safe_dump(tree))
    tree = yaml.safe_load(open(f'{CONFIG}/panda_1khz.yaml', encoding='utf-8'))
    tree['/**/adaptive_controller']['ros__parameters']['parameters']['locked_joints'] = \
        ['panda_finger_joint1', 'panda_finger_joint9']
    (d / 'd_locked.yaml').write_text(yaml.safe_dump(tree))
    (d / 'mesh.xml').write_text(model.replace(
        '<worldbody>', '<asset><mesh name="m" file="missing.stl"/></asset>\n  <worldbody>'))
    tree = yaml.safe_load(open(f'{CONFIG}/two_link_mujoco.yaml', encoding='utf-8'))
    tree['/**/plant_simulator']['ros__parameters']['parameters']['model'] = str(d / 'mesh.xml')
    (d / 'mj_mesh.yaml').write_text(yaml.safe_dump(tree))
    # baselines: a controller that is not one, a gain of the wrong length
    for name, change in (('no_controller', {'controller': 'nope'}),
                         ('bad_gain', {'gains': {'kp': [1.0, 2.0]}})):
        tree = yaml.safe_load(open(f'{CONFIG}/ur5_1khz_pid.yaml', encoding='utf-8'))
        tree['/**/adaptive_controller']['ros__parameters'].update(change)
        (d / f'{name}.yaml').write_text(yaml.safe_dump(tree))
    # campaigns: an unknown key, an unknown distribution, a parameter the experiment lacks
    good = {'experiment': f'{CONFIG}/one_link.yaml', 'trials': 2,
            'draw': {'plant_simulator.parameters.m': {'uniform': [0.8, 1.2]}}}
    for name, change in (('c_key', {'trails': 3}),
                         ('c_dist', {'draw': {'plant_simulator.parameters.m': {'beta': [1, 2]}}}),
                         ('c_param', {'draw': {'plant_simulator.parameters.mass':
                                               {'uniform': [0.8, 1.2]}}}),
                         ('c_trials', {'trials': 0}),
                         ('c_same', {'draw': None,
                                     'grid': {'adaptive_controller.start_frozen': [False,
                                                                                   True]}}),
                         ('c_spd', {'draw': {'adaptive_controller.Y':
                                             {'scale': {'normal': [-1.0, 0.1]}}}}),
                         ('c_ok', {})):
        (d / f'{name}.yaml').write_text(yaml.safe_dump({**good, **change}))
    # tune files: an unknown key, an unknown sampler, a search on what is not a gain, bounds
    tune = {'experiment': f'{CONFIG}/one_link.yaml',
            'campaign': {'trials': 2, 'draw': good['draw']},
            'search': {'adaptive_controller.Y': [0.5, 2.0]}}
    for name, change in (('t_key', {'budget': 3}), ('t_sampler', {'sampler': 'grid'}),
                         ('t_gain', {'search': {'adaptive_controller.structure': [0.5, 2.0]}}),
                         ('t_bounds', {'search': {'adaptive_controller.Y': [2.0, 0.5]}}),
                         ('t_saturated', {'cost': {'saturated_samples': -1}}),
                         ('t_same', {'campaign': {'trials': 40}}),
                         ('t_ok', {})):
        (d / f'{name}.yaml').write_text(yaml.safe_dump({**tune, **change}))
    from adaptive_ros.tools import sim
    assert sim.main([f'{CONFIG}/one_link.yaml', '--output', str(d / 'run'),
                     '--duration', '0.05']) == 0
    data = (d / 'run' / 'run.mcap').read_bytes()
    (d / 'cut.mcap').write_bytes(data[:len(data) // 2])
    return d


#: (file, what the refusal says besides the parameter and the file)
ARM_DESCRIPTIONS = (('d_not_xml', ('a robot description that parses as XML', 'line 9')),
                    ('d_not_urdf', ('a robot description Pinocchio parses', "'robot' element")),
                    ('d_floating', ('a fixed-base serial arm', 'shoulder is a FreeFlyer')),
                    ('d_mass', ('links of positive mass', 'link link1: mass -1.0')))


def rows():
    one = f'{CONFIG}/one_link.yaml'
    out = []

    def add(exe, args, *expected):
        out.append((exe, args, expected))

    for exe in ('adaptive-ros-sim', 'adaptive-ros-experiment'):
        add(exe, ['{d}/missing.yaml'], 'config', 'an existing file')
        add(exe, ['{d}/a_dir'], 'config', 'not a directory')
        add(exe, ['{d}/binary.yaml'], 'a well-formed YAML file')
        add(exe, [one, '--duration', '-1'], '--duration', 'a finite number >= 0', "'-1'")
        add(exe, [one, '--duration', 'nan'], '--duration', 'a finite number >= 0', "'nan'")
        add(exe, [one, '--duration', 'inf'], '--duration', "'inf'")
        add(exe, [one, '--output', '{d}/notes.txt'], '--output', 'a directory')
        add(exe, ['{d}/print_plant.yaml'], 'plant_simulator.plant',
            'a subclass of adaptive_ros.models.base.Plant', 'builtins:print')
        add(exe, ['{d}/mj_missing.yaml'], 'plant_simulator.parameters.model',
            'an existing MJCF or URDF file', 'missing.xml')
        add(exe, ['{d}/mj_not_mjcf.yaml'], 'plant_simulator.parameters.model',
            'an MJCF file MuJoCo loads', 'notes.txt')
        add(exe, ['{d}/mj_position.yaml'], 'plant_simulator.parameters.model',
            'motor (effort) actuators only', 'elbow_motor')
        add(exe, ['{d}/mj_mesh.yaml'], 'plant_simulator.parameters.model', 'missing.stl')
        add(exe, ['{d}/no_controller.yaml'], 'adaptive_controller.controller',
            "one of ['pid', 'slotine_li'] or 'module:Class'", 'nope')
        add(exe, ['{d}/bad_gain.yaml'], 'adaptive_controller.gains.kp', '1 or 6 numbers')
        for case, expected in ARM_DESCRIPTIONS:
            add(exe, [f'{{d}}/{case}.yaml'], 'adaptive_controller.parameters.description',
                f'{case}.urdf', *expected)
        add(exe, ['{d}/d_locked.yaml'], 'adaptive_controller.parameters.locked_joints',
            'panda_finger_joint9')
        add(exe, ['{d}/p_d_floating.yaml'], 'plant_simulator.parameters.model',
            'free joint', "'link1'", 'd_floating.urdf')
        add(exe, ['{d}/p_d_mass.yaml'], 'plant_simulator.parameters.model',
            'mass and inertia of moving bodies', "'link1'", 'd_mass.urdf')
    camp = 'adaptive-ros-campaign'
    add(camp, ['{d}/missing.yaml', '--output', '{d}/c'], 'campaign', 'an existing file')
    add(camp, ['{d}/binary.yaml', '--output', '{d}/c'], 'a well-formed YAML file')
    add(camp, ['{d}/c_key.yaml', '--output', '{d}/c'], 'campaign.trails', 'one of')
    add(camp, ['{d}/c_dist.yaml', '--output', '{d}/c'], 'campaign.draw.plant_simulator',
        "one of ['uniform', 'normal', 'log_uniform']")
    add(camp, ['{d}/c_param.yaml', '--output', '{d}/c'], 'plant_simulator.parameters.mass')
    add(camp, ['{d}/c_trials.yaml', '--output', '{d}/c'], 'campaign.trials', 'an integer >= 1')
    add(camp, ['{d}/c_same.yaml', '--output', '{d}/c'], 'campaign.trials',
        'a draw that makes the trials differ', '2 trials and nothing drawn')
    add(camp, ['{d}/c_key.yaml', '--output', '{d}/notes.txt'], '--output', 'a directory')
    add(camp, ['{d}/c_ok.yaml', '--output', '{d}/c', '--workers', '0'], '--workers',
        'an integer 1-1024')
    add(camp, ['{d}/c_spd.yaml', '--output', '{d}/c'], 'campaign.draw.adaptive_controller.Y',
        'factors > 0')
    add(camp, ['{d}/c_ok.yaml', '--output', '{d}/c', '--scheduler', 'tcp://127.0.0.1:9'],
        '--scheduler', 'a reachable Dask scheduler')
    add('adaptive-ros-compare', ['{d}/missing.yaml', '--output', '{d}/c'], 'campaign',
        'an existing file')
    add('adaptive-ros-compare', ['{d}/c_ok.yaml', '{d}/c_ok.yaml', '--output', '{d}/c'],
        'campaigns', 'files of distinct names')
    add('adaptive-ros-compare', ['{d}/c_key.yaml', '--output', '{d}/c'], 'campaign.trails')
    add('adaptive-ros-compare', ['{d}/c_ok.yaml', '--output', '{d}/notes.txt'], '--output',
        'a directory')
    add('adaptive-ros-tune', ['{d}/t_ok.yaml', '--output', '{d}/t', '--scheduler',
                              'tcp://127.0.0.1:9'], '--scheduler', 'a reachable Dask scheduler')
    add('adaptive-ros-tune', ['{d}/missing.yaml', '--output', '{d}/t'], 'tune', 'an existing file')
    add('adaptive-ros-tune', ['{d}/t_key.yaml', '--output', '{d}/t'], 'tune.budget', 'one of')
    add('adaptive-ros-tune', ['{d}/t_sampler.yaml', '--output', '{d}/t'], 'tune.sampler',
        "one of ['tpe', 'cmaes']")
    add('adaptive-ros-tune', ['{d}/t_gain.yaml', '--output', '{d}/t'],
        'tune.search.adaptive_controller.structure', 'a gain the experiment sets')
    add('adaptive-ros-tune', ['{d}/t_bounds.yaml', '--output', '{d}/t'],
        'tune.search.adaptive_controller.Y', '0 < low < high')
    add('adaptive-ros-tune', ['{d}/t_saturated.yaml', '--output', '{d}/t'],
        'tune.cost.saturated_samples', 'an integer >= 0')
    add('adaptive-ros-tune', ['{d}/t_same.yaml', '--output', '{d}/t'], 'campaign.trials',
        '40 trials and nothing drawn')
    add('adaptive-ros-tune', ['{d}/t_key.yaml', '--output', '{d}/notes.txt'], '--output',
        'a directory')
    cert = 'adaptive-ros-certify'
    add(cert, ['{d}/missing.yaml', '--seed', '5', '--output', '{d}/k'], 'file',
        'an existing file')
    add(cert, ['{d}/c_ok.yaml', '--seed', '5', '--trials', '0', '--output', '{d}/k'], '--trials',
        'an integer')
    add(cert, ['{d}/c_ok.yaml', '--seed', '5', '--rate', '1.5', '--output', '{d}/k'],
        'certify.rate', 'a number between 0 and 1')
    add(cert, ['{d}/t_ok.yaml', '--seed', '0', '--output', '{d}/k'],    # its plants' seed
        'certify.seed', 'fresh plants')
    add(cert, ['{d}/c_key.yaml', '--seed', '5', '--output', '{d}/k'], 'campaign.trails')
    add('adaptive-ros-experiment', [one, '--domain-id', '300'], '--domain-id', 'an integer 0-232')
    add('adaptive-ros-experiment', [one, '--thread-priority', '150'], '--thread-priority',
        'an integer 0-99')
    add('adaptive-ros-experiment', [one, '--timeout', '0'], '--timeout', 'a finite number > 0')
    for exe in ('adaptive-ros-plot', 'adaptive-ros-rerun'):
        add(exe, ['{d}/notes.txt'], 'an MCAP file', 'not MCAP')
        add(exe, ['{d}/cut.mcap'], 'a complete MCAP file', 'adaptive-ros-recover')
        add(exe, ['{d}/missing.mcap'], 'an existing file')
        add(exe, ['{d}/a_dir'], 'not a directory')
    add('adaptive-ros-plot', ['{d}/run/run.mcap', '--output', '{d}/notes.txt'], '--output',
        'a directory')
    add('adaptive-ros-rerun', ['{d}/run/run.mcap', '--params', '{d}/missing.yaml'], '--params',
        'an existing file')
    add('adaptive-ros-rerun', ['{d}/run/run.mcap', '--tolerance', 'nan'], '--tolerance')
    add('adaptive-ros-rerun', ['{d}/run/run.mcap', '--output', '{d}/notes.txt'], '--output',
        'a directory')
    add('adaptive-ros-recover', ['{d}/notes.txt', '{d}/out.mcap'], 'source', 'an MCAP file')
    add('adaptive-ros-recover', ['{d}/missing.mcap', '{d}/out.mcap'], 'source',
        'an existing file')
    add('adaptive-ros-recover', ['{d}/cut.mcap', '{d}/a_dir'], 'target', 'not a directory')
    add('adaptive-ros-recover', ['{d}/cut.mcap', '{d}/cut.mcap'], 'target',
        'a file other than the source')
    add('adaptive-ros-bench', ['--output', '{d}/a_dir'], '--output', 'not a directory')
    add('adaptive-ros-bench', ['--domain-id', '-3'], '--domain-id', 'an integer 0-232')
    for exe in ('plant_simulator', 'reference_generator', 'adaptive_controller'):
        add(exe, ['--ros-args', '--params-file', '{d}/missing.yaml'], '--params-file',
            'an existing file')
        add(exe, ['--ros-args', '--params-file', '{d}/binary.yaml'], '--params-file',
            'a parameter file rcl can parse')
    add('plant_simulator', ['--ros-args', '--params-file', '{d}/print_plant.yaml'],
        'plant_simulator.plant', 'a subclass of adaptive_ros.models.base.Plant')
    for case, expected in (('mj_missing', 'an existing MJCF or URDF file'),
                           ('mj_not_mjcf', 'an MJCF file MuJoCo loads'),
                           ('mj_position', 'motor (effort) actuators only')):
        add('plant_simulator', ['--ros-args', '--params-file', f'{{d}}/{case}.yaml'],
            'plant_simulator.parameters.model', expected)
    for case, expected in ARM_DESCRIPTIONS[:2]:
        add('adaptive_controller', ['--ros-args', '--params-file', f'{{d}}/{case}.yaml'],
            'adaptive_controller.parameters.description', f'{case}.urdf', *expected)
    add('plant_simulator', ['--ros-args', '--params-file', '{d}/mj_mesh.yaml'],
        'plant_simulator.parameters.model', 'missing.stl')
    add('mcap_recorder', ['--ros-args', '-p', 'output:={d}/a_dir'], 'output', 'not a directory')
    add('mcap_recorder', ['--ros-args', '-p', 'output:={d}/notes.txt/run.mcap'], 'output',
        'a directory')
    add('mcap_recorder', ['--ros-args', '-p', 'output:={d}/out.mcap', '-p', 'flush_period:=-1.0'],
        'flush_period')
    add('mcap_replayer', ['--ros-args', '-p', 'input:={d}/notes.txt'], 'input', 'an MCAP file')
    add('mcap_replayer', ['--ros-args', '-p', 'input:={d}/cut.mcap'], 'input',
        'adaptive-ros-recover')
    add('mcap_replayer', ['--ros-args', '-p', 'input:={d}/missing.mcap'], 'input',
        'an existing file')
    add('mcap_replayer', ['--ros-args', '-p', 'input:={d}/run/run.mcap', '-p', 'rate:=-2.0'],
        'rate')
    return out


ROWS = rows()


def test_every_executable_is_in_the_table():
    assert {exe for exe, _, _ in ROWS} == console_scripts()


IDS = [f'{r[0]} {" ".join(r[1])}'.replace('{d}/', '') for r in ROWS]


def assert_one_line_refusal(code, text, expected, files, cwd):
    assert code == 2, text
    assert 'Traceback' not in text, text
    lines = [line for line in text.splitlines() if 'expected' in line]
    assert len(lines) == 1, text
    assert all(e in lines[0] for e in expected), lines[0]
    assert 'received' in lines[0], lines[0]
    # before any work: nothing written where an output would go
    assert not (files / 'out.mcap').exists()
    assert not list(cwd.iterdir()), list(cwd.iterdir())


@pytest.fixture(scope='module')
def refused(files, tmp_path_factory):
    """Run every row in one process: [(exit code, output, working directory)] in ROWS order."""
    entries = entry_points()
    cwds = [tmp_path_factory.mktemp('row') for _ in ROWS]
    rows = [{'entry': entries[exe], 'argv': [a.format(d=files) for a in args], 'cwd': str(cwd)}
            for (exe, args, _), cwd in zip(ROWS, cwds)]
    results = refuse_in_one_process(rows, tmp_path_factory.mktemp('batch'))
    return [(r['code'], r['output'], cwd) for r, cwd in zip(results, cwds)]


@pytest.mark.parametrize('i', range(len(ROWS)), ids=IDS)
def test_bad_input_gets_one_line_and_exit_code_2(files, refused, i):
    code, text, cwd = refused[i]
    assert_one_line_refusal(code, text, ROWS[i][2], files, cwd)


FIRST_ROWS = {exe: i for i, (exe, _, _) in reversed(list(enumerate(ROWS)))}


@pytest.mark.parametrize('exe', sorted(FIRST_ROWS))
def test_each_console_script_refuses_as_a_process_of_its_own(files, tmp_path, exe):
    _, args, expected = ROWS[FIRST_ROWS[exe]]
    argv = [os.path.join(BIN, exe)] + [a.format(d=files) for a in args]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=60, cwd=tmp_path,
                          env=isolated_env(), stdin=subprocess.DEVNULL)
    assert_one_line_refusal(done.returncode, done.stdout + done.stderr, expected, files,
                            tmp_path)
