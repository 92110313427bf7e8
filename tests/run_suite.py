"""
The test suite as ``make test`` runs it: the real-time tests first and alone, then the rest.

1. The wall-clock tests (``-m realtime``) judge a 1 kHz loop; beside the rest of the suite the
   machine is too busy for that, and they would only say so (skip). So they run first, on a
   quiet machine, in a pytest of their own.
2. Then the tests that start no DDS participant (the core tier, campaigns, the tuner, the
   documentation: NumPy on a core) and the ones that do (rclpy here, nodes as processes:
   latency-bound, a core and a bit) run side by side, each in a pytest of its own, so that
   the machine's two cores are both at work; the first cannot meet the second's nodes, nor
   leave shared-memory files among theirs.

Every phase shares one run directory (tests/ros_helpers.RUN_DIRECTORY), so that no ROS domain
id is used twice in the run. Each phase's output is printed whole once it has ended; the
last lines give each phase's outcome and the real-time verdicts; the exit code is the worst
phase's.

    python tests/run_suite.py [pytest arguments for every phase]
"""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REALTIME = ('real time', ['-m', 'realtime'])
#: run side by side once the real-time phase has ended
SIDE_BY_SIDE = (('without DDS', ['-m', 'not dds and not realtime and not slow']),
                ('DDS', ['-m', 'dds and not realtime and not slow']))


def start(selection, argv, env, log):
    return subprocess.Popen([sys.executable, '-m', 'pytest', '-q', *selection, *argv, HERE],
                            env=env, stdout=log, stderr=subprocess.STDOUT)


def main(argv) -> int:
    # the phases' processes inherit what this one ignores: SIGINT stops them (conftest.py)
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    run = tempfile.mkdtemp(prefix='adaptive_ros_run_')
    env = dict(os.environ, ADAPTIVE_ROS_TEST_RUN=run)
    codes, lines = [], []

    def ended(name, code, seconds):
        codes.append(0 if code == 5 else code)       # 5: nothing selected, not a failure
        lines.append(f'{name}: exit code {code}, {seconds:.0f} s')

    started = time.monotonic()
    code = subprocess.call([sys.executable, '-m', 'pytest', '-q', *REALTIME[1], *argv, HERE],
                           env=env)
    ended(REALTIME[0], code, time.monotonic() - started)
    started = time.monotonic()
    logs = [tempfile.TemporaryFile() for _ in SIDE_BY_SIDE]
    procs = [start(selection, argv, env, log) for (_, selection), log in zip(SIDE_BY_SIDE, logs)]
    for (name, _), proc, log in zip(SIDE_BY_SIDE, procs, logs):
        code = proc.wait()
        log.seek(0)
        sys.stdout.write(f'\n===== {name} =====\n')
        sys.stdout.flush()
        sys.stdout.buffer.write(log.read())
        ended(name, code, time.monotonic() - started)
    verdicts = os.path.join(run, 'verdicts.json')
    if os.path.exists(verdicts):
        with open(verdicts, encoding='utf-8') as fh:
            lines.append(json.load(fh)['line'])
    used = [name for name in os.listdir(run) if name.startswith('domain_')]
    lines.append(f'ROS domain ids: {len(used)} taken, each by one test (tests/ros_helpers.py)')
    print('\n' + '\n'.join(lines), flush=True)
    return max(codes)


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
