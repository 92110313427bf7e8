"""Experiment files: the shipped ones load; malformed ones fail naming the parameter."""

import copy

import pytest
import yaml

from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import load_experiment
from conftest import CONFIG

EXAMPLES = ['van_der_pol', 'one_link', 'flexible_joint', 'flexible_joint_paper']


def base(name='one_link'):
    with open(f'{CONFIG}/{name}.yaml', encoding='utf-8') as fh:
        return yaml.safe_load(fh)


def ctrl(tree):
    return tree['/**/adaptive_controller']['ros__parameters']


def plant(tree):
    return tree['/**/plant_simulator']['ros__parameters']


@pytest.mark.parametrize('name', EXAMPLES)
def test_shipped_configs_load(name):
    exp = load_experiment(f'{CONFIG}/{name}.yaml')
    assert exp.sample_period_ns > 0 and exp.duration > 0


def _set(path, value):
    def mutate(tree):
        node = tree
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return mutate


def _del(path):
    def mutate(tree):
        node = tree
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return mutate


C = ('/**/adaptive_controller', 'ros__parameters')
S = ('/**/plant_simulator', 'ros__parameters')
F = ('/**/reference_generator', 'ros__parameters')
G = ('/**', 'ros__parameters')


def _both(*mutations):
    def mutate(tree):
        for m in mutations:
            m(tree)
    return mutate


# (label, breakage, the exact name of the parameter the error must give)
MALFORMED = [
    ('A_c wrong shape', _set(C + ('A_c',), [1.0, 2.0, 3.0]), 'adaptive_controller.A_c'),
    ('A_c not Hurwitz', _set(C + ('A_c',), [0.0, 1.0, 1.0, -1.0]), 'adaptive_controller.A_c'),
    ('R not SPD', _set(C + ('R',), [100.0, -500.0]), 'adaptive_controller.R'),
    ('R not symmetric', _set(C + ('R',), [1.0, 0.5, 0.0, 1.0]), 'adaptive_controller.R'),
    ('Y wrong length', _set(C + ('Y',), [1.0, 2.0, 3.0]), 'adaptive_controller.Y'),
    ('Z not positive', _set(C + ('Z',), [0.0]), 'adaptive_controller.Z'),
    ('P1 wrong length', _set(C + ('P1',), [1.0, 2.0]), 'adaptive_controller.P1'),
    ('B0 wrong length', _set(C + ('B0',), [0.0, 1.0, 0.0]), 'adaptive_controller.B0'),
    ('integer in a double array', _set(C + ('R',), [100, 500]), 'adaptive_controller.R'),
    ('integer for a double', _set(G + ('duration',), 2), 'plant_simulator.duration'),
    ('zero sample time', _set(G + ('sample_period_ns',), 0), 'plant_simulator.sample_period_ns'),
    ('negative sample time', _set(G + ('sample_period_ns',), -100),
     'plant_simulator.sample_period_ns'),
    ('unknown structure', _set(C + ('structure',), 'two_link_x'), 'adaptive_controller.structure'),
    ('unknown plant', _set(S + ('plant',), 'pendulum'), 'plant_simulator.plant'),
    ('unknown parameter', _set(C + ('gamma',), 1.0), 'adaptive_controller.gamma'),
    ('unknown plant parameter', _set(S + ('parameters',), {'mass': 1.0}),
     'plant_simulator.parameters.mass'),
    ('unknown joint', _set(C + ('joints',), ['elbow']), 'adaptive_controller.joints'),
    ('missing gain', _del(C + ('Y',)), 'adaptive_controller.Y'),
    ('missing section', _del(('/**/reference_generator',)), '/reference_generator.reference'),
    ('missing plant', _del(S + ('plant',)), '/plant_simulator.plant'),
    ('unknown node', _set(('planner',), {'ros__parameters': {}}), 'planner'),
    ('wrong reference for the structure',
     _both(_set(F + ('reference',), 'sine'), _del(F + ('parameters',))),
     'reference_generator.reference'),
    ('events of unequal length', _set(S + ('events', 'value'), [0.8, 0.7]),
     'plant_simulator.events'),
    ('event on unknown parameter', _set(S + ('events', 'parameter'), ['mass']),
     'plant_simulator.events.parameter'),
    ('bad mode', _set(G + ('mode',), 'fast'), 'plant_simulator.mode'),
    ('thread priority above 99', _set(G + ('thread_priority',), 150),
     'plant_simulator.thread_priority'),
    ('initial state wrong length', _set(S + ('initial_state',), [0.0]),
     'plant_simulator.initial_state'),
    ('NaN gain', _set(C + ('Y',), [float('nan')]), 'adaptive_controller.Y'),
    ('NaN duration', _set(G + ('duration',), float('nan')), 'plant_simulator.duration'),
    ('reference model unstable', _set(F + ('parameters', 'a0'), -16.0),
     'reference_generator.parameters.a0/a1'),
    ('negative input delay', _set(S + ('input_delay',), -1), 'plant_simulator.input_delay'),
    ('negative normalisation', _set(C + ('normalisation',), -0.5),
     'adaptive_controller.normalisation'),
    ('unknown reference timing', _set(C + ('reference_timing',), 'preview'),
     'adaptive_controller.reference_timing'),
    ('start_frozen not a bool', _set(C + ('start_frozen',), 1),
     'adaptive_controller.start_frozen'),
    ('integral states above n', _set(C + ('integral_states',), 3),
     'adaptive_controller.integral_states'),
    ('negative integral states', _set(C + ('integral_states',), -1),
     'adaptive_controller.integral_states'),
    ('A_c not sized for the integral states', _set(C + ('integral_states',), 1),
     'adaptive_controller.A_c'),
]


@pytest.mark.parametrize('label, mutate, name', MALFORMED, ids=[m[0] for m in MALFORMED])
def test_malformed_config_names_the_parameter(tmp_path, label, mutate, name):
    tree = copy.deepcopy(base())
    mutate(tree)
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(tree))
    with pytest.raises(ConfigurationError) as err:
        load_experiment(str(path))
    assert err.value.name == name
    assert 'expected' in str(err.value) and 'received' in str(err.value)


def test_malformed_yaml(tmp_path):
    path = tmp_path / 'broken.yaml'
    path.write_text('adaptive_controller:\n  ros__parameters: [unclosed\n')
    with pytest.raises(ConfigurationError, match='well-formed YAML'):
        load_experiment(str(path))


def test_user_structure_without_editing_the_package(tmp_path, monkeypatch):
    # A regressor of the user's own, named 'module:Class', is imported and used.
    (tmp_path / 'my_structures.py').write_text(
        'import numpy as np\n'
        'from adaptive_ros.structures import OneLinkStructure\n'
        'class ErrorOnly(OneLinkStructure):\n'
        '    p = 1\n'
        '    def evaluate(self, t, positions, velocities, reference):\n'
        '        e, F, w = super().evaluate(t, positions, velocities, reference)\n'
        '        return e, F, np.array([[1.0]])\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    tree = base()
    ctrl(tree)['structure'] = 'my_structures:ErrorOnly'
    ctrl(tree)['P1'] = [1.0]
    path = tmp_path / 'mine.yaml'
    path.write_text(yaml.safe_dump(tree))
    exp = load_experiment(str(path))
    _, _, controller = exp.build()
    assert type(controller.structure).__name__ == 'ErrorOnly'
    assert controller.law.p == 1
