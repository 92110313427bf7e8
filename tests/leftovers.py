"""
The processes a test started and left alive: found from /proc, killed, and reported.

conftest.py scans this process's descendants around each test. A process first seen during
a test's call must be gone when the test's teardown ends; one first seen during its setup (a
module fixture's, say) when its module ends. Python's own helpers, which live as long as the
interpreter that started them (multiprocessing's resource tracker and fork server), are
not a test's.
"""

from __future__ import annotations

import os
import signal
import time

#: Children of the interpreter's own that outlive any test by design.
INTERPRETER_HELPERS = ('multiprocessing.resource_tracker', 'multiprocessing.forkserver')
#: How long a process on its way out may take to go before it counts as left.
GRACE_S = 5.0


def _stat(pid: int) -> tuple[int, str] | None:
    """Return (parent pid, state) of ``pid``, or None if it is gone."""
    try:
        with open(f'/proc/{pid}/stat', encoding='ascii', errors='replace') as fh:
            fields = fh.read().rsplit(')', 1)[1].split()
    except (OSError, IndexError):
        return None
    return int(fields[1]), fields[0]


def command_line(pid: int) -> str:
    try:
        with open(f'/proc/{pid}/cmdline', 'rb') as fh:
            return fh.read().replace(b'\0', b' ').decode(errors='replace').strip()
    except OSError:
        return '?'


def descendants(root: int | None = None) -> set[int]:
    """Return the live (not zombie) descendants of ``root`` (this process by default)."""
    root = os.getpid() if root is None else root
    children: dict[int, list[int]] = {}
    for entry in os.listdir('/proc'):
        if entry.isdigit():
            st = _stat(int(entry))
            if st is not None and st[1] != 'Z':
                children.setdefault(st[0], []).append(int(entry))
    out, todo = set(), [root]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in out:
                out.add(child)
                todo.append(child)
    return {pid for pid in out
            if not any(h in command_line(pid) for h in INTERPRETER_HELPERS)}


def left_alive(pids, grace: float = GRACE_S) -> dict[int, str]:
    """
    Return {pid: command line} of ``pids`` still alive after ``grace`` seconds; kill them.

    SIGKILL to each one found, so that it cannot disturb the tests that follow.
    """
    deadline = time.monotonic() + grace
    alive = set(pids) & descendants()
    while alive and time.monotonic() < deadline:
        time.sleep(0.05)
        alive &= descendants()
    found = {pid: command_line(pid) for pid in alive}
    for pid in found:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return found
