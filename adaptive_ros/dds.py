"""
The DDS settings every process of the package starts with: the package's Fast DDS profile.

``fastdds_profile.xml`` beside this module (what it sets, and why, is in its comments and in
doc/recording.md): quicker discovery of processes started together, and reliable writers
that ask for acknowledgments every 20 ms and wait, rather than fail, while a lock-step
output's history is full. The nodes apply it to their own process before ``rclpy.init``
(:func:`adaptive_ros.nodes.common.run`), so ``ros2 run`` by hand gets it too; the tools and
the tests give it to the processes they start.

A user's own settings win: a profile file already named by either of Fast DDS's variables
is kept (it then needs the data_writer settings for the recording's guarantee).
"""

from __future__ import annotations

import fcntl
import os

#: The package's Fast DDS profile.
PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'fastdds_profile.xml')
#: Fast DDS 2.x reads this one (FASTDDS_DEFAULT_PROFILES_FILE only from 3.x on).
PROFILE_VARIABLE = 'FASTRTPS_DEFAULT_PROFILES_FILE'


def profile_env(env) -> dict:
    """Name :data:`PROFILE` in ``env`` unless one is named; return it."""
    if not env.get(PROFILE_VARIABLE) and not env.get('FASTDDS_DEFAULT_PROFILES_FILE'):
        env[PROFILE_VARIABLE] = PROFILE
    return env


def discovery_env(env) -> dict:
    """
    Set the defaults of a process the tools or tests start in ``env`` and return it.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (this machine must not send DDS traffic off
    loopback) and the profile above, each unless already set. A node started by hand is
    given the profile only (:func:`profile_env`): its discovery range is its user's.
    """
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return profile_env(env)


def owner_alive(path: str) -> bool | None:
    """
    Return whether a live process owns the Fast DDS shared-memory file ``path``.

    The owner of a segment or port holds a lock on the file's ``_el`` companion for as long
    as it lives (``path`` may name that companion itself), so a free lock is an owner that
    died without closing it (SIGKILL, a crash). None: the file has no companion to ask.
    """
    lock = path if path.endswith('_el') else path + '_el'
    try:
        fd = os.open(lock, os.O_RDONLY)
    except OSError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    except BlockingIOError:
        return True
    finally:
        os.close(fd)


def mapped_files(maps: str = '/proc/self/maps') -> set:
    """Return the Fast DDS shared-memory files a process maps, from its ``maps`` file (paths)."""
    try:
        with open(maps, encoding='utf-8') as fh:
            return {line.split(None, 5)[5].strip() for line in fh
                    if '/dev/shm/fastrtps_' in line}
    except (OSError, IndexError):
        return set()
