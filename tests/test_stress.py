"""
Start-up and shutdown five times in a row (the release check runs fifty: doc/testing.md).

Each cycle is a complete four-process experiment; the stress tool fails a cycle that needed
more than SIGINT to stop, left a child alive (by PID) or a Fast DDS shared-memory file behind.
A hang fails the run by the tool's own deadline, not by waiting for ever.
"""

import json
import subprocess
import sys

from conftest import CONFIG
from ros_helpers import new_domain_id
from ros_helpers import ros_env

CYCLES = 5


def test_five_start_stop_cycles_without_a_failure_an_orphan_or_a_leak(tmp_path):
    done = subprocess.run(
        [sys.executable, '-m', 'adaptive_ros.tools.stress', '--cycles', str(CYCLES),
         '--duration', '0.2', '--config', f'{CONFIG}/one_link.yaml', '--output', str(tmp_path),
         '--domain-id', str(new_domain_id())],
        capture_output=True, text=True, timeout=60 * CYCLES, env=ros_env(new_domain_id()))
    assert done.returncode == 0, done.stdout + done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result['cycles'] == CYCLES and result['failed'] == 0
    assert done.stdout.count(', ok') == CYCLES


def test_a_leftover_shared_memory_file_is_one_nobody_holds():
    # a file another run beside this one still holds is not this run's leak
    import fcntl
    import os
    from adaptive_ros.tools.stress import owner_alive
    base = f'fastrtps_adaptive_ros_test_{os.getpid()}'
    paths = [f'/dev/shm/{base}{end}' for end in ('', '_el')]
    for path in paths:
        open(path, 'wb').close()
    fd = os.open(paths[1], os.O_RDONLY)
    try:
        assert not owner_alive(base) and not owner_alive(base + '_el')
        fcntl.flock(fd, fcntl.LOCK_EX)
        assert owner_alive(base) and owner_alive(base + '_el')
        assert not owner_alive('fastrtps_no_such_file')
    finally:
        os.close(fd)
        for path in paths:
            os.unlink(path)
