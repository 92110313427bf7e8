"""
Start-up, recording and shutdown, again and again, beside a CPU load if asked.

    python -m adaptive_ros.tools.stress [--scenario cycle|by-hand|fault|namespaces|all]
        [--runs 50] [--load 0] [--config config/one_link.yaml] [--duration 0.2] [--output DIR]

Run before a release (doc/testing.md). Each run of a scenario is:

- ``cycle``: a complete ``adaptive-ros-experiment`` (simulator, reference generator,
  controller, recorder) of ``--duration`` simulated seconds;
- ``by-hand``: the four nodes started as the README's recipe starts them (the example's file
  and config/record.yaml), the simulator ending the run, the others then stopped with SIGINT
  and the recorder last, as doc/recording.md says;
- ``fault``: the experiment of a fault that latches (fault_error_bound 0.05 on one_link);
- ``namespaces``: two experiments in two namespaces on one ROS domain at once (one_link and
  flexible_joint).

After each run it checks that every process exited with code 0 by itself (a crash is a
negative code, a signal), that none of the children is still alive (by PID), that the run
left no shared-memory segment of its own in /dev/shm (Fast DDS's files that appeared during
the run, that one of its processes mapped and that no live process holds: what a cleanly
stopped process did not remove; another Fast DDS user's files beside it are not its), and
counts the messages each node published that its recording lacks. ``--load N`` keeps N
busy processes beside it. Prints a line per run and a JSON summary (runs, failed, lost
messages, crashes); exit code 1 if any run failed. SIGINT or SIGTERM stops it with the
summary of the runs finished (exit code 130), and no process it started is left running.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

from adaptive_ros import dds
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import integer_in
from adaptive_ros.tools.cli import Parser
from adaptive_ros.tools.cli import positive
from adaptive_ros.tools.experiment import ExperimentFailed
from adaptive_ros.tools.experiment import lost_messages
from adaptive_ros.tools.experiment import node_command
from adaptive_ros.tools.experiment import ProcessGroup
from adaptive_ros.tools.experiment import RECORD_FILE
from adaptive_ros.tools.experiment import ros_env
from adaptive_ros.tools.experiment import run_experiment

SHM = '/dev/shm'


def shm_segments() -> set:
    """Fast DDS's shared-memory files now in /dev/shm."""
    try:
        return {f for f in os.listdir(SHM) if 'fastrtps' in f or 'fast_datasharing' in f}
    except OSError:
        return set()


def owner_alive(name: str) -> bool:
    """
    Return whether a live process owns the Fast DDS file ``name`` (of /dev/shm).

    Its owner holds the lock of its ``_el`` companion while it lives (a port's mutex,
    ``sem.fastrtps_portN_mutex``, goes with the port's): a file that appeared during a run
    is that run's leak only if nobody holds it, not if another run beside it does.
    """
    return bool(dds.owner_alive(os.path.join(SHM, base_name(name))))


def base_name(name: str) -> str:
    """Return the Fast DDS file a /dev/shm name belongs to (its lock, its port's mutex)."""
    if name.startswith('sem.') and name.endswith('_mutex'):
        name = name[len('sem.'):-len('_mutex')]
    return name[:-len('_el')] if name.endswith('_el') else name


class MappedFiles:
    """
    The Fast DDS files this process's descendants map, sampled while a run goes on.

    A file left behind is the run's leak only if one of its own processes had it mapped: one
    that another user of Fast DDS on the machine (a test suite beside it, a robot's nodes)
    created and left, its owner killed, is not.
    """

    def __init__(self, period: float = 0.2):
        self.period, self.seen = period, set()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._sample, daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def _sample(self) -> None:
        while True:
            for pid in descendants(os.getpid()):
                self.seen |= {base_name(os.path.basename(path))
                              for path in dds.mapped_files(f'/proc/{pid}/maps')}
            if self._stop.wait(self.period):
                return


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f'/proc/{pid}/stat', encoding='ascii') as fh:     # a zombie is not alive
        return fh.read().split(')')[-1].split()[0] != 'Z'


CONFIG_DIR = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
SCENARIOS = ('cycle', 'by-hand', 'fault', 'namespaces')


def experiment(config: str, output: str, duration: float, domain_id: int, **kw) -> dict:
    """One ``run_experiment``; returns its pids, exit codes, lost messages and problems."""
    problems, lost, codes, pids = [], {}, {}, {}
    try:
        summary = run_experiment(config, output, duration=duration, domain_id=domain_id,
                                 plot=False, **kw)
        pids, codes = summary['pids'], summary['exit_codes']
        if summary.get('warnings'):
            problems.append(f"warnings: {summary['warnings']}")
    except ExperimentFailed as exc:
        pids = exc.pids
        problems.append(str(exc).splitlines()[0])
        lost = getattr(exc, 'lost', {})
    return {'pids': pids, 'exit_codes': codes, 'lost': lost, 'problems': problems}


def by_hand(config: str, output: str, duration: float, domain_id: int) -> dict:
    """Run the README's recipe: four processes, the simulator ends it, the recorder last."""
    os.makedirs(output, exist_ok=True)
    mcap = os.path.join(output, 'run.mcap')
    group = ProcessGroup(ros_env(domain_id), os.path.join(output, 'logs'))
    args = ['--params-file', os.path.abspath(config), '--params-file', RECORD_FILE,
            '-p', f'duration:={float(duration)}']
    problems = []
    try:
        for node in ('mcap_recorder', 'adaptive_controller', 'reference_generator',
                     'plant_simulator'):
            extra = ['-p', f'output:={mcap}'] if node == 'mcap_recorder' else []
            group.start(node, node_command(node, *args, *extra))
        try:
            group.procs['plant_simulator'].wait(60.0 + duration * 1e3)
        except subprocess.TimeoutExpired:
            problems.append('the simulator did not finish')
    finally:
        codes = group.stop_recorder_last()
    lost = {}
    try:
        lost = lost_messages(mcap, group)
    except Exception as exc:                  # noqa: BLE001 - an unreadable file is a finding
        problems.append(f'recording unreadable: {exc!r}')
    return {'pids': group.pids, 'exit_codes': codes, 'lost': lost, 'problems': problems}


def namespaces(output: str, duration: float, domain_id: int) -> dict:
    """Two experiments in two namespaces on one domain, side by side."""
    robots = {'/robot1': 'one_link', '/robot2': 'flexible_joint'}
    results = {}

    def one(ns, name):
        results[ns] = experiment(os.path.join(CONFIG_DIR, f'{name}.yaml'),
                                 os.path.join(output, ns.strip('/')), duration, domain_id,
                                 namespace=ns)
    threads = [threading.Thread(target=one, args=item) for item in robots.items()]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    merged = {'pids': {}, 'exit_codes': {}, 'lost': {}, 'problems': []}
    for ns, r in results.items():
        merged['pids'].update({f'{ns}/{n}': p for n, p in r['pids'].items()})
        merged['exit_codes'].update({f'{ns}/{n}': c for n, c in r['exit_codes'].items()})
        merged['lost'].update(r['lost'])
        merged['problems'] += [f'{ns}: {p}' for p in r['problems']]
    return merged


def _run(config: str, output: str, duration: float, domain_id: int, scenario: str) -> dict:
    """Run one ``scenario``; return what its runner returns."""
    if scenario == 'by-hand':
        return by_hand(config, output, duration, domain_id)
    if scenario == 'fault':
        return experiment(os.path.join(CONFIG_DIR, 'one_link.yaml'), output, duration,
                          domain_id,
                          extra_args={'adaptive_controller': {'fault_error_bound': 0.05}})
    if scenario == 'namespaces':
        return namespaces(output, duration, domain_id)
    return experiment(config, output, duration, domain_id)


def cycle(config: str, output: str, duration: float, domain_id: int,
          scenario: str = 'cycle') -> dict:
    """One run of ``scenario``; returns what it found (``problems`` empty when all is well)."""
    before = shm_segments()
    started = time.monotonic()
    with MappedFiles() as mapped:
        r = _run(config, output, duration, domain_id, scenario)
    problems = list(r['problems'])
    crashes = {n: c for n, c in r['exit_codes'].items() if c is not None and c < 0}
    failed = {n: c for n, c in r['exit_codes'].items() if c != 0}
    if failed:
        problems.append(f'exit codes {failed}')
    if r['lost']:
        problems.append(f"lost messages {r['lost']}")
    wall = time.monotonic() - started
    orphans = [name for name, pid in r['pids'].items() if alive(pid)]
    if orphans:
        problems.append(f'left running: {orphans}')
    leaked = sorted(f for f in shm_segments() - before
                    if base_name(f) in mapped.seen and not owner_alive(f))
    if leaked:
        problems.append(f'{len(leaked)} shared-memory files left: {leaked[:4]}')
    return {'wall_s': wall, 'problems': problems, 'lost': sum(r['lost'].values()),
            'crashes': len(crashes)}


def descendants(pid: int) -> list:
    """Return the PIDs of every descendant of ``pid`` (from /proc), nearest first."""
    parent = {}
    for entry in os.listdir('/proc'):
        if entry.isdigit():
            try:
                with open(f'/proc/{entry}/stat', encoding='ascii') as fh:
                    parent[int(entry)] = int(fh.read().rsplit(')', 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                pass
    found, todo = [], [pid]
    while todo:
        kids = [c for c, p in parent.items() if p == todo[0]]
        found += kids
        todo = todo[1:] + kids
    return found


def stop_descendants(grace: float = 10.0) -> None:
    """SIGINT to every process this one started (as a run's own stop does), SIGKILL after."""
    for sig in (signal.SIGINT, signal.SIGKILL):
        pids = [p for p in descendants(os.getpid()) if alive(p)]
        for p in pids:
            try:
                os.kill(p, sig)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + grace
        while any(alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.05)


def _interrupt(signum, frame):
    raise KeyboardInterrupt      # SIGTERM stops the runs as Ctrl-C does


def busy(n: int) -> list:
    """Start N processes that keep a core busy each (the CPU load beside the runs)."""
    return [subprocess.Popen([sys.executable, '-c', 'while True: pass'],
                             stdin=subprocess.DEVNULL) for _ in range(n)]


def main(argv=None) -> int:
    ap = Parser(prog='python -m adaptive_ros.tools.stress', description=__doc__.splitlines()[1])
    ap.add_argument('--scenario', choices=(*SCENARIOS, 'all'), default='cycle')
    ap.add_argument('--runs', '--cycles', dest='runs', type=integer_in('--runs', 1, 100000),
                    default=50, help='runs of each scenario')
    ap.add_argument('--load', type=integer_in('--load', 0, 64), default=0,
                    help='busy processes beside the runs')
    ap.add_argument('--config', type=as_type('--config', input_file),
                    default=os.path.join(CONFIG_DIR, 'one_link.yaml'),
                    help='the experiment of the cycle and by-hand runs')
    ap.add_argument('--duration', type=positive('--duration'), default=0.2,
                    help='simulated seconds per run')
    ap.add_argument('--output', type=as_type('--output', output_dir),
                    help='where the runs go (default: a temporary directory)')
    ap.add_argument('--domain-id', type=integer_in('--domain-id', 0, 232),
                    default=1 + os.getpid() % 100)
    ap.add_argument('--keep-going', action='store_true',
                    help='run every run even after a failure (default: stop at the first)')
    args = ap.parse_args(argv)
    root = args.output or tempfile.mkdtemp(prefix='adaptive_ros_stress_')
    scenarios = SCENARIOS[1:] if args.scenario == 'all' else (args.scenario,)
    signal.signal(signal.SIGTERM, _interrupt)
    load = busy(args.load)
    results = {s: [] for s in scenarios}
    interrupted = False
    try:
        for scenario in scenarios:
            for k in range(args.runs):
                out = os.path.join(root, scenario, f'run_{k:03d}')
                try:
                    result = cycle(args.config, out, args.duration, args.domain_id, scenario)
                except BadInput as exc:
                    return ap.fail(exc)
                results[scenario].append(result)
                status = 'ok' if not result['problems'] else '; '.join(result['problems'])
                print(f"{scenario} {k + 1}/{args.runs}: {result['wall_s']:.2f} s, {status}",
                      flush=True)
                if result['problems']:
                    print(f'logs: {out}', file=sys.stderr)
                    if not args.keep_going:
                        break
            if any(r['problems'] for r in results[scenario]) and not args.keep_going:
                break
    except KeyboardInterrupt:
        interrupted = True
        print('interrupted: stopping the runs under way; the summary of those finished',
              file=sys.stderr)
    finally:
        for p in load:
            p.kill()
            p.wait()
        # a run's own stop goes first (its threads too, the namespaced pair), then whatever
        # of it is left: nothing this tool started outlives it
        stop_descendants()
    summary = {}
    for scenario, rs in results.items():
        if rs:
            walls = [r['wall_s'] for r in rs]
            summary[scenario] = {'runs': len(rs), 'failed': sum(bool(r['problems']) for r in rs),
                                 'lost_messages': sum(r['lost'] for r in rs),
                                 'crashes': sum(r['crashes'] for r in rs),
                                 'wall_s_min': min(walls), 'wall_s_max': max(walls)}
    runs = sum(v['runs'] for v in summary.values())
    failed = sum(v['failed'] for v in summary.values())
    print(json.dumps({'cycles': runs, 'runs': runs, 'failed': failed, 'load': args.load,
                      'scenarios': summary, 'output': root}))
    return 130 if interrupted else 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
