"""ros2msg schemas built from the installed .msg definitions, as rosbag2 stores them.

The top-level definition comes first; each dependency follows after a line of
80 '=' and a line ``MSG: pkg/msg/Type`` (rosbag2's message_definition_encoding).
"""

from __future__ import annotations

import functools
import os
import re
import sys

PRIMITIVES = {
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring',
}
_SEPARATOR = '=' * 80


def _search_roots() -> list[str]:
    roots = [os.path.join(sys.prefix, 'share')]
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            roots.append(os.path.join(prefix, 'share'))
    return roots


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The text of ``pkg/msg/Type`` (or ``pkg/Type``) from the installed .msg file."""
    pkg, _, name = normalise(type_name).partition('/msg/')
    for root in _search_roots():
        path = os.path.join(root, pkg, 'msg', f'{name}.msg')
        if os.path.isfile(path):
            with open(path, encoding='utf-8') as fh:
                return fh.read()
    raise FileNotFoundError(f'no definition of {type_name} under {_search_roots()}')


def normalise(type_name: str) -> str:
    """'sensor_msgs/JointState' or 'sensor_msgs/msg/JointState' -> 'sensor_msgs/msg/JointState'."""
    parts = type_name.split('/')
    if len(parts) == 2:
        return f'{parts[0]}/msg/{parts[1]}'
    if len(parts) == 3 and parts[1] == 'msg':
        return type_name
    raise ValueError(f'not a message type name: {type_name!r}')


def dependencies(type_name: str) -> list[str]:
    """Field types of ``type_name`` that are messages, as 'pkg/msg/Type', in order of use."""
    pkg = normalise(type_name).split('/')[0]
    out = []
    for line in msg_text(type_name).splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        if re.match(r'^\S+\s+\w+\s*=', line):
            continue  # a constant ("int8 X=1") is always primitive
        field_type = line.split()[0]
        base = re.sub(r'(\[.*\]|<=\d+)', '', field_type)
        if base in PRIMITIVES:
            continue
        full = normalise(base if '/' in base else f'{pkg}/{base}')
        if full not in out:
            out.append(full)
    return out


@functools.lru_cache(maxsize=None)
def ros2msg_schema(type_name: str) -> str:
    """The complete definition of ``type_name`` with every dependency, rosbag2's form."""
    seen, order = set(), []

    def visit(t):
        for dep in dependencies(t):
            if dep not in seen:
                seen.add(dep)
                order.append(dep)
                visit(dep)

    visit(normalise(type_name))
    text = msg_text(type_name).rstrip('\n')
    for dep in order:
        text += f'\n{_SEPARATOR}\nMSG: {dep}\n' + msg_text(dep).rstrip('\n')
    return text + '\n'
