"""
The one-way stairs of doc/architecture.md, read from the source.

Every ``import`` of the package's own modules (read with ``ast``, the lazy ones inside
functions included) goes to the same layer or one above it; the layers below the nodes import
no ROS module. The leaves (``inputs``, ``topics``, ``dds``: checks, names and DDS settings,
importing nothing of the package) may be used from any layer.
"""

import ast
import os

import pytest

from conftest import ROOT

#: doc/architecture.md's table, top first: a layer imports only from itself and above.
LAYERS = ['core', 'models', 'references', 'structures', 'baselines', 'config', 'loops',
          'recording', 'nodes', 'tools']
LEAVES = {'inputs', 'topics', 'dds'}
#: the modules that talk to ROS (rclpy and the message packages)
ROS = {'rclpy', 'rosidl_runtime_py', 'sensor_msgs', 'std_msgs', 'rosgraph_msgs',
       'builtin_interfaces', 'lifecycle_msgs', 'rcl_interfaces', 'std_srvs', 'rosbag2_py'}


def layer_of(module):
    """Return the layer of ``adaptive_ros.x.y`` (None for another package)."""
    parts = module.split('.')
    if parts[0] != 'adaptive_ros' or len(parts) == 1:
        return None
    return 'loops' if parts[1] in ('loop', 'batch') else parts[1]


def imports(path, module):
    """Return every module ``path`` (the module ``module``) imports, absolute."""
    package = module if path.endswith('__init__.py') else module.rpartition('.')[0]
    found = []
    for node in ast.walk(ast.parse(open(path, encoding='utf-8').read())):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split('.')[:len(package.split('.')) - node.level + 1]
                found.append('.'.join(base + ([node.module] if node.module else [])))
            else:
                found.append(node.module)
    return found


def sources():
    """Yield (path, module) for every module of the package."""
    for folder, _, files in os.walk(os.path.join(ROOT, 'adaptive_ros')):
        for name in sorted(files):
            if name.endswith('.py'):
                path = os.path.join(folder, name)
                module = os.path.relpath(path, ROOT)[:-3].replace(os.sep, '.')
                yield path, module.removesuffix('.__init__')


def test_the_layers_are_the_packages_folders():
    found = {layer_of(m) for _, m in sources()} - {None}
    assert found == set(LAYERS) | LEAVES


def violations(path, module):
    """Return what ``module`` imports against the stairs, as 'module imports target'."""
    own = layer_of(module)
    bad = []
    for target in imports(path, module):
        other = layer_of(target)
        if other is None:
            below_the_nodes = own in LEAVES or LAYERS.index(own) < LAYERS.index('nodes')
            wrong = below_the_nodes and target.split('.')[0] in ROS
        elif own in LEAVES:
            wrong = other != own
        else:
            wrong = other not in LEAVES and LAYERS.index(other) > LAYERS.index(own)
        if wrong:
            bad.append(f'{module} imports {target}')
    return bad


@pytest.mark.parametrize('path, module', list(sources()),
                         ids=[m for _, m in sources()])
def test_a_module_imports_only_its_layer_and_the_ones_above(path, module):
    assert violations(path, module) == []


@pytest.mark.parametrize('module, line, target', [
    ('adaptive_ros.config', 'from adaptive_ros.recording.mcap_io import stamp',
     'adaptive_ros.recording.mcap_io'),
    ('adaptive_ros.batch.campaign', 'from adaptive_ros.nodes import common',
     'adaptive_ros.nodes'),
    ('adaptive_ros.core.controller', 'from ..structures import arm', 'adaptive_ros.structures'),
    ('adaptive_ros.models.plants', 'import rclpy', 'rclpy'),
    ('adaptive_ros.topics', 'from adaptive_ros.core import matrices', 'adaptive_ros.core'),
])
def test_a_step_down_is_found(tmp_path, module, line, target):
    # inside a function, as the package's lazy imports are
    path = tmp_path / 'module.py'
    path.write_text(f'def f():\n    {line}\n')
    assert violations(str(path), module) == [f'{module} imports {target}']
