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
