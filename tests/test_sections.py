"""
Parameter-file sections: the loader matches them to nodes exactly as rcl does.

Each case writes a file whose base section ('/**/plant_simulator') configures the plant and a
second section (of the form under test) sets ``parameters.mu``; a node of the test's own, with
that name and namespace, is given the file through rclpy, and what rcl handed it is compared
with what the loader took. So the offline runner, the experiment runner and the nodes read a
file the same way.
"""

import pytest
import rclpy
from rclpy.node import Node
import yaml

from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import load_experiment
from conftest import CONFIG

FORMS = ['plant_simulator', '/plant_simulator', '/**/plant_simulator', '/robot1/plant_simulator',
         '/*/plant_simulator', '/robot1/*', '/**', '/a/**/plant_simulator', '/a/b/plant_simulator',
         '/**/b/plant_simulator', '/*', '/robot1/**', 'nested robot1', 'nested a/b']
NAMESPACES = ['/', '/robot1', '/a/b', '/robot2']


def experiment_file(tmp_path, form):
    with open(f'{CONFIG}/van_der_pol.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    body = {'ros__parameters': {'parameters': {'mu': 7.0}}}
    if form.startswith('nested '):
        node = body
        for part in reversed(form.split(' ', 1)[1].split('/')):
            node = {part: node} if node is not body else {part: {'plant_simulator': body}}
        tree.update(node)
    elif form in tree:                                   # the base's own form
        tree[form]['ros__parameters'].setdefault('parameters', {})['mu'] = 7.0
    else:
        tree[form] = body
    path = tmp_path / 'sections.yaml'
    path.write_text(yaml.safe_dump(tree, sort_keys=False))
    return str(path)


def what_rcl_gives(path, namespace) -> dict:
    context = rclpy.Context()
    rclpy.init(args=['--ros-args', '--params-file', path], context=context, domain_id=99)
    try:
        node = Node('plant_simulator', namespace=namespace, context=context,
                    automatically_declare_parameters_from_overrides=True)
        values = {name: p.value for name, p in node.get_parameters_by_prefix('').items()}
        node.destroy_node()
        return values
    finally:
        rclpy.try_shutdown(context=context)


@pytest.mark.parametrize('namespace', NAMESPACES)
@pytest.mark.parametrize('form', FORMS)
def test_loader_matches_sections_as_rcl_does(tmp_path, form, namespace):
    path = experiment_file(tmp_path, form)
    by_rcl = what_rcl_gives(path, namespace)
    loaded = load_experiment(path, namespace=namespace).nodes['plant_simulator']
    assert by_rcl['plant'] == loaded['plant'] == 'van_der_pol'
    assert loaded['parameters.mu'] == by_rcl['parameters.mu']
    assert by_rcl['sample_period_ns'] == loaded['sample_period_ns']


def test_a_node_without_a_section_is_named_with_the_files_sections(tmp_path):
    with open(f'{CONFIG}/one_link.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    tree = {('plant_simulator' if k == '/**/plant_simulator' else k): v for k, v in tree.items()}
    path = tmp_path / 'root_only.yaml'
    path.write_text(yaml.safe_dump(tree, sort_keys=False))
    load_experiment(str(path))                       # the root namespace still matches
    with pytest.raises(ConfigurationError) as err:
        load_experiment(str(path), namespace='/robot1')
    assert err.value.name == '/robot1/plant_simulator.plant'
    assert 'no section matches it' in str(err.value) and "'plant_simulator'" in str(err.value)


@pytest.mark.parametrize('section', ['/**/planner', 'robot1', '/robot1/plant_simulator/extra'])
def test_a_section_for_no_node_of_the_package_is_refused(tmp_path, section):
    with open(f'{CONFIG}/one_link.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    tree[section] = {'ros__parameters': {'x': 1.0}}
    path = tmp_path / 'extra.yaml'
    path.write_text(yaml.safe_dump(tree, sort_keys=False))
    with pytest.raises(ConfigurationError) as err:
        load_experiment(str(path))
    assert err.value.name == section
