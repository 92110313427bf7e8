"""
Checks of what a command or node is given: paths, recordings, numbers (no ROS, no argparse).

Each raises :class:`BadInput` naming the argument, what was expected and what was received;
the commands (``tools.cli``) and the nodes turn it into their one error line and exit code 2.
A truncated recording points to ``adaptive-ros-recover``.
"""

from __future__ import annotations

import math
import os

#: The first and last eight bytes of an MCAP file.
MCAP_MAGIC = b'\x89MCAP0\r\n'


def package_file(path: str) -> str:
    """
    Return the file ``path`` names: as given, else one of this package's own.

    A relative path is tried from the working directory first, then from the package's
    root (the source tree's, or the install's share/adaptive_ros), so that a shipped file
    ('config/record.yaml', 'config/models/two_link.xml') is found from anywhere, then from
    the share directory robot description wheels install into (``cmeel.prefix/share`` of
    the environment: 'example-robot-data/robots/ur_description/urdf/ur5_robot.urdf'), or
    from a ROS package's share directory where the path's first part is its name. A path
    found nowhere is returned as given, for the caller's own error.
    """
    if not path or os.path.isabs(path) or os.path.isfile(path):
        return path
    import sysconfig
    roots = [os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
             os.path.join(sysconfig.get_paths()['purelib'], 'cmeel.prefix', 'share')]
    try:
        from ament_index_python.packages import get_package_share_directory
    except ImportError:
        get_package_share_directory = None
    # this package's share directory, and that of a ROS package the path starts with
    # ('example-robot-data/robots/...' where rosdep installed ros-jazzy-example-robot-data)
    for name in ('adaptive_ros', path.split('/')[0]) if get_package_share_directory else ():
        try:
            share = get_package_share_directory(name)
        except Exception:    # noqa: BLE001 - not installed as a ROS package (a venv install)
            continue
        roots.append(share if name == 'adaptive_ros' else os.path.dirname(share))
    for root in roots:
        if os.path.isfile(os.path.join(root, path)):
            return os.path.join(root, path)
    return path


class BadInput(ValueError):
    """An input that cannot be used: ``argument``, what was expected, what was received."""

    def __init__(self, argument: str, expected: str, received):
        self.argument, self.expected, self.received = argument, expected, received
        super().__init__(f'{argument}: expected {expected}, received {received!r}')


def number(text: str, minimum: float | None = None, strict: bool = False) -> float:
    """Return a finite float (>= minimum, or > minimum when strict)."""
    bound = '' if minimum is None else f' {">" if strict else ">="} {minimum:g}'
    try:
        value = float(text)
    except ValueError:
        raise BadInput('value', f'a finite number{bound}', text) from None
    if not math.isfinite(value) or (minimum is not None and (
            value < minimum or (strict and value == minimum))):
        raise BadInput('value', f'a finite number{bound}', text)
    return value


def input_file(path: str, argument: str = 'input') -> str:
    """Return an existing, readable regular file."""
    if not os.path.exists(path):
        raise BadInput(argument, 'an existing file', path)
    if os.path.isdir(path):
        raise BadInput(argument, 'a file, not a directory', path)
    if not os.access(path, os.R_OK):
        raise BadInput(argument, 'a readable file', path)
    return path


def mcap_file(path: str, argument: str = 'recording', complete: bool = True) -> str:
    """Return an MCAP file; with ``complete``, a finished one (its closing magic is there)."""
    input_file(path, argument)
    size = os.path.getsize(path)
    with open(path, 'rb') as fh:
        head = fh.read(len(MCAP_MAGIC))
        if head != MCAP_MAGIC:
            raise BadInput(argument, 'an MCAP file', f'{path} (not MCAP: it starts with '
                                                     f'{head[:8]!r})')
        if complete:
            fh.seek(max(0, size - len(MCAP_MAGIC)))
            if size < 2 * len(MCAP_MAGIC) or fh.read() != MCAP_MAGIC:
                raise BadInput(argument, 'a complete MCAP file', f'{path}, a recording cut '
                               'short (rewrite its readable part with adaptive-ros-recover '
                               f'{path} OUT.mcap)')
    return path


def output_dir(path: str, argument: str = '--output') -> str:
    """Return a directory that exists or can be made, and can be written."""
    probe = path
    while probe and not os.path.exists(probe):
        probe = os.path.dirname(probe.rstrip('/')) or '.'
    if probe and not os.path.isdir(probe):
        raise BadInput(argument, 'a directory', f'{path} ({probe} is a file)')
    if not os.access(probe or '.', os.W_OK):
        raise BadInput(argument, 'a directory it can write', path)
    return path


def output_file(path: str, argument: str = 'output') -> str:
    """Return a file path that can be written (its directory exists or can be made)."""
    if not path:
        raise BadInput(argument, 'a file path', path)
    if os.path.isdir(path):
        raise BadInput(argument, 'a file path, not a directory', path)
    output_dir(os.path.dirname(os.path.abspath(path)), argument)
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise BadInput(argument, 'a file it can write', path)
    return path
