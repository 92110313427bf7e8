"""The package as a ROS 2 user builds and tests it: colcon build, colcon test, colcon test-result.

A temporary workspace holds a copy of the package's tracked files; ``colcon test`` on a small
selection must run pytest (not unittest's "Ran 0 tests") and report what pytest collected.
"""

import os
import re
import shutil
import subprocess
import sys

from ros_helpers import ROOT, ros_env, new_domain_id

BIN = os.path.dirname(sys.executable)
SELECTION = 'tests/test_references.py'


def tracked_files() -> list[str]:
    done = subprocess.run(['git', 'ls-files', '-co', '--exclude-standard'], cwd=ROOT,
                          capture_output=True, text=True, check=True)
    return [f for f in done.stdout.splitlines() if os.path.isfile(os.path.join(ROOT, f))]


def colcon(*args, cwd, env):
    return subprocess.run([os.path.join(BIN, 'colcon'), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def test_colcon_test_runs_the_pytest_suite(tmp_path):
    package = tmp_path / 'src' / 'adaptive_ros'
    for name in tracked_files():
        (package / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(os.path.join(ROOT, name), package / name)
    env = ros_env(new_domain_id())
    env['PATH'] = BIN + os.pathsep + env['PATH']
    built = colcon('build', '--packages-select', 'adaptive_ros', cwd=tmp_path, env=env)
    assert built.returncode == 0, built.stdout + built.stderr
    assert (tmp_path / 'install/adaptive_ros/lib/adaptive_ros/adaptive_controller').is_file()

    tested = colcon('test', '--packages-select', 'adaptive_ros', '--return-code-on-test-failure',
                    '--pytest-args', SELECTION, cwd=tmp_path, env=env)
    assert tested.returncode == 0, tested.stdout + tested.stderr
    collected = subprocess.run([sys.executable, '-m', 'pytest', '--collect-only', '-q',
                                SELECTION], cwd=ROOT, capture_output=True, text=True)
    expected = int(re.search(r'(\d+) tests? collected', collected.stdout).group(1))
    result = colcon('test-result', '--all', cwd=tmp_path, env=env)
    assert f'Summary: {expected} tests, 0 errors, 0 failures, 0 skipped' in result.stdout, \
        result.stdout + result.stderr
    assert expected > 10
