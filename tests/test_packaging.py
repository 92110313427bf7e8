"""
Every run-time dependency is declared where each install route looks for it.

The imports of the package (every module of adaptive_ros, by its syntax tree) are matched
against what the routes install: setup.py's install_requires (pip), package.xml's
exec_depend (rosdep: ROS packages, and PyPI packages through rosdep's pip keys) and
requirements-ros.txt (what rosdep has no key for), each pinned as requirements.txt pins it
(this repository's own environment). An import that no route installs fails here.
"""

import ast
import os
import re
import sys
import xml.etree.ElementTree as ET

from conftest import ROOT

PACKAGE = os.path.join(ROOT, 'adaptive_ros')
#: what each third-party import is installed as: (PyPI distribution or None for ROS itself,
#: its rosdep key or None where rosdep has none)
IMPORTS = {
    'numpy': ('numpy', 'python3-numpy'), 'scipy': ('scipy', 'python3-scipy'),
    'yaml': ('PyYAML', 'python3-yaml'), 'matplotlib': ('matplotlib', 'python3-matplotlib'),
    'mcap': ('mcap', 'mcap-ros2-support'),
    'mcap_ros2': ('mcap-ros2-support', 'mcap-ros2-support'),
    'rosbags': ('rosbags', 'python3-rosbags-pip'), 'mujoco': ('mujoco', 'python3-mujoco-pip'),
    'pyarrow': ('pyarrow', None), 'dask': ('dask', None), 'distributed': ('distributed', None),
    'optuna': ('optuna', None), 'cmaes': ('cmaes', None), 'pinocchio': ('pin', 'pinocchio'),
    'rclpy': (None, 'rclpy'), 'rcl_interfaces': (None, 'rcl_interfaces'),
    'builtin_interfaces': (None, 'builtin_interfaces'), 'sensor_msgs': (None, 'sensor_msgs'),
    'std_msgs': (None, 'std_msgs'), 'std_srvs': (None, 'std_srvs'),
    'rosgraph_msgs': (None, 'rosgraph_msgs'), 'lifecycle_msgs': (None, 'lifecycle_msgs'),
    'ament_index_python': (None, 'ament_index_python'),
}


def imported() -> set:
    """Return the top-level names of every absolute import in the package."""
    names = set()
    for folder, _, files in os.walk(PACKAGE):
        for name in files:
            if name.endswith('.py'):
                tree = ast.parse(open(os.path.join(folder, name), encoding='utf-8').read())
                for node in ast.walk(tree):
                    if isinstance(node, ast.Import):
                        names |= {a.name.split('.')[0] for a in node.names}
                    elif isinstance(node, ast.ImportFrom) and node.level == 0:
                        names.add(node.module.split('.')[0])
    return names - set(sys.stdlib_module_names) - {'adaptive_ros'}


def pins(path) -> dict:
    out = {}
    for line in open(os.path.join(ROOT, path), encoding='utf-8'):
        line = line.split('#')[0].strip()
        if '==' in line:
            name, _, version = line.partition('==')
            out[re.sub(r'\[.*\]', '', name).lower()] = version
    return out


def install_requires() -> set:
    tree = ast.parse(open(os.path.join(ROOT, 'setup.py'), encoding='utf-8').read())
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call)
                and getattr(n.func, 'id', '') == 'setup')
    value = next(k.value for k in call.keywords if k.arg == 'install_requires')
    return {ast.literal_eval(e).lower() for e in value.elts}


def exec_depends() -> set:
    root = ET.parse(os.path.join(ROOT, 'package.xml')).getroot()
    return {e.text.strip() for e in root.findall('exec_depend')}


def test_every_import_is_one_the_routes_install():
    unknown = imported() - set(IMPORTS)
    assert not unknown, f'imports no install route knows of: {sorted(unknown)}'


def test_pip_installs_every_pypi_dependency_pinned_as_here():
    requires, pinned = install_requires(), pins('requirements.txt')
    for module in imported():
        dist = IMPORTS[module][0]
        if dist is not None:
            assert dist.lower() in requires, f'{module}: {dist} not in install_requires'
            assert dist.lower() in pinned, f'{dist} not pinned in requirements.txt'


def test_rosdep_or_requirements_ros_installs_every_dependency():
    depends, ros_pins, pinned = exec_depends(), pins('requirements-ros.txt'), \
        pins('requirements.txt')
    for module in imported():
        dist, key = IMPORTS[module]
        if key is not None:
            assert key in depends, f'{module}: rosdep key {key} not in package.xml'
        else:
            assert dist.lower() in ros_pins, f'{dist} not in requirements-ros.txt'
    for dist, version in ros_pins.items():
        assert pinned.get(dist) == version, f'{dist}: {version} here, {pinned.get(dist)} ' \
            'in requirements.txt'
