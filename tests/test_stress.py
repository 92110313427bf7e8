"""
Start-up and shutdown five times in a row (the release check runs fifty: doc/testing.md).

Each cycle is a complete four-process experiment; the stress tool fails a cycle that needed
more than SIGINT to stop, left a child alive (by PID) or a Fast DDS shared-memory file behind.
A hang fails the run by the tool's own deadline, not by waiting for ever.
"""

import json
import signal
import subprocess
import sys
import time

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


def test_sigterm_stops_the_runs_with_a_summary_and_leaves_no_process_running(tmp_path):
    from adaptive_ros.tools.stress import alive
    from adaptive_ros.tools.stress import descendants
    proc = subprocess.Popen(
        [sys.executable, '-m', 'adaptive_ros.tools.stress', '--runs', '50', '--load', '1',
         '--duration', '5', '--config', f'{CONFIG}/one_link.yaml', '--output', str(tmp_path),
         '--domain-id', str(new_domain_id())],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env=ros_env(new_domain_id()))
    try:
        # killed in the middle of a run: its four nodes and the load are up
        deadline = time.monotonic() + 60
        while len(started := descendants(proc.pid)) < 5:
            assert time.monotonic() < deadline and proc.poll() is None, 'no run under way'
            time.sleep(0.05)
        time.sleep(1.0)
        started = descendants(proc.pid)
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert 'interrupted' in err
    assert json.loads(out.strip().splitlines()[-1])['runs'] == 0
    assert [p for p in started if alive(p)] == []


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


def test_a_file_left_beside_the_run_by_another_is_not_its_leak(tmp_path):
    # a Fast DDS file that appears during a run, its owner dead, but that none of the run's
    # processes mapped (another suite's SIGKILLed node, say): not the run's; one of its
    # processes maps is
    import mmap
    import os
    from adaptive_ros.tools.stress import base_name
    from adaptive_ros.tools.stress import MappedFiles
    name = f'fastrtps_adaptive_ros_test_{os.getpid()}'
    path = f'/dev/shm/{name}'
    with open(path, 'wb') as fh:
        fh.write(b'\0' * mmap.PAGESIZE)
    child = None
    try:
        with MappedFiles(period=0.05) as beside:
            time.sleep(0.2)
        assert name not in beside.seen
        child = subprocess.Popen([sys.executable, '-c', (
            'import mmap, sys, time\n'
            f'f = open({path!r}, "r+b"); m = mmap.mmap(f.fileno(), 0)\n'
            'print("mapped", flush=True); time.sleep(30)')], stdout=subprocess.PIPE, text=True)
        assert child.stdout.readline().strip() == 'mapped'
        with MappedFiles(period=0.05) as own:
            time.sleep(0.2)
        assert name in own.seen
        assert base_name(f'sem.{name}_mutex') == base_name(f'{name}_el') == name
    finally:
        if child is not None:
            child.kill()
            child.wait()
        os.unlink(path)
