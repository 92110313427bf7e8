"""
Start-up and shutdown, again and again: short four-process experiments back to back.

    python -m adaptive_ros.tools.stress [--cycles 50] [--config config/one_link.yaml]
        [--duration 0.2] [--output DIR]

Run before a release (doc/testing.md). Each cycle is a complete ``adaptive-ros-experiment``
(simulator, reference generator, controller, recorder) of ``--duration`` simulated seconds;
after each it checks that every process exited with code 0 by itself on SIGINT (no SIGTERM or
SIGKILL needed, no warning in the summary), that none of the children is still alive (by
PID), and that the run left no shared-memory segment of its own in /dev/shm (Fast DDS's
``fastrtps_*`` files: one that a cleanly stopped process did not remove is a leak). Prints a
line per cycle and a JSON summary; exit code 1 on the first failure.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time

from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import integer_in
from adaptive_ros.tools.cli import Parser
from adaptive_ros.tools.cli import positive
from adaptive_ros.tools.experiment import ExperimentFailed
from adaptive_ros.tools.experiment import run_experiment

SHM = '/dev/shm'


def shm_segments() -> set:
    """Fast DDS's shared-memory files now in /dev/shm."""
    try:
        return {f for f in os.listdir(SHM) if 'fastrtps' in f or 'fast_datasharing' in f}
    except OSError:
        return set()


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f'/proc/{pid}/stat', encoding='ascii') as fh:     # a zombie is not alive
        return fh.read().split(')')[-1].split()[0] != 'Z'


def cycle(config: str, output: str, duration: float, domain_id: int) -> dict:
    """One experiment; returns what it found (``problems`` empty when all is well)."""
    before = shm_segments()
    started = time.monotonic()
    problems = []
    pids = {}
    try:
        summary = run_experiment(config, output, duration=duration, domain_id=domain_id,
                                 plot=False)
        pids = summary['pids']
        if summary.get('warnings'):
            problems.append(f"warnings: {summary['warnings']}")
        if any(code != 0 for code in summary['exit_codes'].values()):
            problems.append(f"exit codes {summary['exit_codes']}")
    except ExperimentFailed as exc:
        pids = exc.pids
        problems.append(str(exc).splitlines()[0])
    wall = time.monotonic() - started
    orphans = [name for name, pid in pids.items() if alive(pid)]
    if orphans:
        problems.append(f'left running: {orphans}')
    leaked = sorted(shm_segments() - before)
    if leaked:
        problems.append(f'{len(leaked)} shared-memory files left: {leaked[:4]}')
    return {'wall_s': wall, 'problems': problems}


def main(argv=None) -> int:
    ap = Parser(prog='python -m adaptive_ros.tools.stress', description=__doc__.splitlines()[0])
    ap.add_argument('--cycles', type=integer_in('--cycles', 1, 100000), default=50)
    ap.add_argument('--config', type=as_type('--config', input_file),
                    default=os.path.join(os.path.dirname(__file__), '..', '..', 'config',
                                         'one_link.yaml'))
    ap.add_argument('--duration', type=positive('--duration'), default=0.2,
                    help='simulated seconds per cycle')
    ap.add_argument('--output', type=as_type('--output', output_dir),
                    help='where the runs go (default: a temporary directory)')
    ap.add_argument('--domain-id', type=integer_in('--domain-id', 0, 232),
                    default=1 + os.getpid() % 100)
    args = ap.parse_args(argv)
    root = args.output or tempfile.mkdtemp(prefix='adaptive_ros_stress_')
    results = []
    for k in range(args.cycles):
        out = os.path.join(root, f'cycle_{k:03d}')
        try:
            result = cycle(args.config, out, args.duration, args.domain_id)
        except BadInput as exc:
            return ap.fail(exc)
        results.append(result)
        status = 'ok' if not result['problems'] else '; '.join(result['problems'])
        print(f"cycle {k + 1}/{args.cycles}: {result['wall_s']:.2f} s, {status}", flush=True)
        if result['problems']:
            print(f'logs: {os.path.join(out, "logs")}', file=sys.stderr)
            break
    walls = [r['wall_s'] for r in results]
    failed = sum(bool(r['problems']) for r in results)
    print(json.dumps({'cycles': len(results), 'failed': failed, 'wall_s_min': min(walls),
                      'wall_s_max': max(walls), 'output': root}))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
