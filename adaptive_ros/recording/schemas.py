"""
ros2msg schemas of the installed .msg definitions, in the form rosbag2 writes them.

The text comes from the ``rosbags`` library (``generate_msgdef``, ros_version 2)
after the installed ``.msg`` files of the type and of every type it uses are
registered with it: the top-level definition first, then each dependency after
a line of 80 '=' and ``MSG: pkg/Type``, the name spelt as the field that uses
it spells it. That is what rosbag2's own writer does
(``local_message_definition_source.cpp``) and what Foxglove's parser resolves by
exact name; rosbag2's docs page shows ``MSG: pkg/msg/Type``, which Foxglove
cannot resolve for a field written ``pkg/Type``.

:func:`type_hash` reads the RIHS01 hash that rosidl generated beside the .msg
file (``share/<pkg>/msg/<Type>.json``), which rosbag2 on Jazzy stores as the
channel's ``topic_type_hash``.
"""

from __future__ import annotations

import functools
import json
import os
import re
import sys

from rosbags.typesys import get_types_from_msg
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

PRIMITIVES = {
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring',
}


def _search_roots() -> list[str]:
    roots = [os.path.join(sys.prefix, 'share')]
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            roots.append(os.path.join(prefix, 'share'))
    return roots


def _find(type_name: str, extension: str) -> str:
    pkg, _, name = normalise(type_name).partition('/msg/')
    for root in _search_roots():
        path = os.path.join(root, pkg, 'msg', f'{name}.{extension}')
        if os.path.isfile(path):
            return path
    raise FileNotFoundError(f'no {extension} file of {type_name} under {_search_roots()}')


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """Return the text of ``pkg/msg/Type`` (or ``pkg/Type``) from the installed .msg file."""
    with open(_find(type_name, 'msg'), encoding='utf-8') as fh:
        return fh.read()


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


@functools.lru_cache(maxsize=1)
def _typestore():
    # empty: every type is registered from the installed files, never from rosbags' copy
    return get_typestore(Stores.EMPTY)


def _register(type_name: str) -> None:
    store = _typestore()
    if type_name in store.fielddefs:
        return
    for dep in dependencies(type_name):
        _register(dep)
    store.register(get_types_from_msg(msg_text(type_name), type_name))


@functools.lru_cache(maxsize=None)
def ros2msg_schema(type_name: str) -> str:
    """Return the complete definition of ``type_name`` with every dependency, rosbag2's form."""
    type_name = normalise(type_name)
    _register(type_name)
    text, _ = _typestore().generate_msgdef(type_name, ros_version=2)
    return text


@functools.lru_cache(maxsize=None)
def type_hash(type_name: str) -> str | None:
    """Return the RIHS01 type hash of ``type_name`` as rosidl made it; None if not installed."""
    type_name = normalise(type_name)
    try:
        with open(_find(type_name, 'json'), encoding='utf-8') as fh:
            hashes = json.load(fh)['type_hashes']
    except (FileNotFoundError, KeyError, ValueError):
        return None
    return next((h['hash_string'] for h in hashes if h['type_name'] == type_name), None)
