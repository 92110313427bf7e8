"""
adaptive-ros-experiment: one experiment in separate processes, recorded, without launch.

Starts mcap_recorder, adaptive_controller, reference_generator and
plant_simulator at once. The recorder subscribes to joint_states only once it
has matched the controller's and reference's publishers (its gate_topics), and
the simulator waits for its joint_states subscribers (discovery, not a sleep),
so the lock-step loop begins with the recording and runs to the configured
duration. Then the controller and the reference generator get SIGINT (then
SIGTERM, then SIGKILL if they will not stop; each waits for its samples to be
acknowledged as it stops), then the recorder. The recording must hold exactly
what each node says it published; it is then summarised and its figures drawn.
If any process fails, or a message is missing, all are stopped and the exit
code is non-zero, naming it.

Discovery stays on loopback (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) unless
the caller set it; ``--domain-id`` gives the run its own ROS_DOMAIN_ID.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import yaml

from adaptive_ros import topics as T
from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import load_experiment
from adaptive_ros.dds import discovery_env
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import mcap_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.inputs import package_file
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import integer_in
from adaptive_ros.tools.cli import nonnegative
from adaptive_ros.tools.cli import Parser
from adaptive_ros.tools.cli import positive
from adaptive_ros.tools.sim import print_summary

#: The recording's settings: the recorder's section and the nodes' start-up waits for it.
RECORD_FILE = package_file(os.path.join('config', 'record.yaml'))


def ros_env(domain_id: int | None = None) -> dict:
    env = discovery_env(dict(os.environ))
    if domain_id is not None:
        env['ROS_DOMAIN_ID'] = str(domain_id)
    env.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '0')
    return env


def node_command(node: str, *ros_args: str) -> list[str]:
    return [sys.executable, '-m', f'adaptive_ros.nodes.{node}', '--ros-args', *ros_args]


class ExperimentFailed(RuntimeError):
    """A run that produced no usable result; ``pids`` names every child it started."""

    def __init__(self, message: str, pids: dict, lost: dict | None = None):
        super().__init__(message)
        self.pids = dict(pids)
        self.lost = dict(lost or {})         # {topic: messages the recording lacks}


class ProcessGroup:
    """Named child processes, each logging to its own file, stopped together."""

    def __init__(self, env: dict, log_dir: str):
        self.env, self.log_dir = env, log_dir
        self.procs: dict[str, subprocess.Popen] = {}
        self.forced: dict[str, str] = {}     # name -> the signal that finally stopped it
        os.makedirs(log_dir, exist_ok=True)

    @property
    def pids(self) -> dict:
        return {n: p.pid for n, p in self.procs.items()}

    def start(self, name: str, cmd: list[str]) -> None:
        log = open(os.path.join(self.log_dir, f'{name}.log'), 'wb')
        self.procs[name] = subprocess.Popen(cmd, env=self.env, stdout=log,
                                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        log.close()

    def failed(self) -> dict:
        """Return processes that already exited with a non-zero code."""
        return {n: p.returncode for n, p in self.procs.items()
                if p.poll() is not None and p.returncode != 0}

    def stop(self, names=None, grace: float = 10.0) -> dict:
        """
        SIGINT, then SIGTERM, then SIGKILL; returns each exit code.

        A process still there after SIGINT's grace gets SIGTERM, on which the nodes write
        every thread's stack to their log (faulthandler) before they stop: where it hung.
        """
        names = list(self.procs) if names is None else names
        codes = {}
        for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
            alive = [n for n in names if self.procs[n].poll() is None]
            for n in alive:
                if sig != signal.SIGINT:
                    self.forced[n] = sig.name
                self.procs[n].send_signal(sig)
            deadline = time.monotonic() + wait
            for n in alive:
                try:
                    self.procs[n].wait(max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
        for n in names:
            codes[n] = self.procs[n].poll()
        return codes

    def stop_recorder_last(self, recorder: str = 'mcap_recorder') -> dict:
        """
        Stop every process but the recorder, then the recorder; returns each exit code.

        Each publisher waits for its samples' acknowledgments as it stops, so the recorder,
        stopped after them, holds every message they sent.
        """
        codes = self.stop([n for n in self.procs if n != recorder])
        if recorder in self.procs:
            codes.update(self.stop([recorder]))
        return codes

    def tail(self, name: str, lines: int = 15) -> str:
        with open(os.path.join(self.log_dir, f'{name}.log'), 'rb') as fh:
            return b''.join(fh.readlines()[-lines:]).decode(errors='replace')


def run_experiment(config: str, output: str, duration: float | None = None,
                   domain_id: int | None = None, timeout: float | None = None,
                   plot: bool = True, extra_args: dict | None = None,
                   record: bool = True, thread_priority: int = 0,
                   namespace: str | None = None) -> dict:
    """
    Run ``config`` in four processes; returns the summary (ExperimentFailed on failure).

    ``record=False`` runs the three loop processes only (no recording, no summary of the
    trajectory; for benchmarks). ``thread_priority`` > 0 runs every process under
    SCHED_FIFO at that priority (the nodes' ``thread_priority``). ``namespace`` ('/robot1')
    runs every node in it, with the simulated clock on ``<namespace>/clock`` (remapped from
    /clock), so that two experiments share a ROS domain without meeting.
    """
    ns = T.namespace_prefix(namespace)
    exp = load_experiment(config, namespace=ns or '/')
    duration = exp.duration if duration is None else duration
    steps = int(round(duration * 1e9 / exp.sample_period_ns))
    os.makedirs(output, exist_ok=True)
    mcap_path = os.path.join(output, 'run.mcap')
    if os.path.exists(mcap_path):
        os.remove(mcap_path)
    group = ProcessGroup(ros_env(domain_id), os.path.join(output, 'logs'))
    # What the runner sets goes in a parameter file of its own after the experiment's (and
    # the recording's): a '-p name:=value' loses to a node's own section of the file when the
    # file also has a '/**' section (rcl applies them in that order), a second file's section
    # does not. The recording's start-up waits are config/record.yaml's, as by hand.
    values = {'/**': {'duration': float(duration)},
              'plant_simulator': {'autostart': False},
              'mcap_recorder': {'output': mcap_path, 'config_file': os.path.abspath(config)},
              'adaptive_controller': {'autostart': False},
              'reference_generator': {}}
    for node, extra in (extra_args or {}).items():
        values[node].update(extra)
    if thread_priority:
        for node in values:
            if node != '/**':
                values[node]['thread_priority'] = int(thread_priority)
    runner_params = os.path.join(output, 'logs', 'runner_parameters.yaml')
    with open(runner_params, 'w', encoding='utf-8') as fh:
        yaml.safe_dump({(node if node == '/**' else f'/**/{node}'): {'ros__parameters': v}
                        for node, v in values.items() if v}, fh, sort_keys=False)
    recording = ['--params-file', RECORD_FILE] if record else []
    place = ['-r', f'__ns:={ns}', '-r', f'/clock:={ns}/clock'] if ns else []
    args = ['--params-file', os.path.abspath(config), *recording, '--params-file',
            runner_params, *place]

    started = time.monotonic()
    started_wall = time.time()
    # All four start at once. The recorder subscribes to joint_states only once it has
    # matched the controller's and the reference's publishers (gate_topics), and the
    # simulator starts the loop only once joint_states has every subscriber it waits
    # for: so the first sample is published when the recording is ready.
    try:
        nodes = (['mcap_recorder'] if record else []) + [
            'adaptive_controller', 'reference_generator', 'plant_simulator']
        for node in nodes:
            group.start(node, node_command(node, *args))
        # a managed bring-up: the controller configured and active before the simulator,
        # through their ~/change_state services
        _bring_up(group, domain_id, [f'{ns}/adaptive_controller', f'{ns}/plant_simulator'])
        limit = timeout if timeout is not None else 60.0 + steps / 100.0
        _wait(lambda: group.procs['plant_simulator'].poll() is not None, group, limit,
              'the simulator to finish')
        wall = time.monotonic() - started
        codes = group.stop_recorder_last()
    except ExperimentFailed as exc:
        group.stop()
        raise ExperimentFailed(str(exc), group.pids) from None
    except BaseException:
        group.stop()
        raise
    warnings = _judge(codes, group, mcap_path if record else None)
    if record:
        lost = lost_messages(mcap_path, group)
        if lost:
            raise ExperimentFailed(f'the recording lacks messages its publishers sent '
                                   f'(topic: missing): {lost}; {mcap_path}', group.pids, lost)
    first = _first_command_wall(group.tail('plant_simulator', 10_000))
    timing = {'wall_time_s': wall, 'steps_per_s': steps / wall, 'exit_codes': codes,
              'startup_to_first_command_s': None if first is None else first - started_wall,
              'pids': group.pids, 'warnings': warnings}
    if not record:
        return {'config': os.path.abspath(config), 'steps': steps, **timing}
    tr = read_trajectory(mcap_path, ns)
    summary = {'config': os.path.abspath(config), **tr.summary(), 'mcap': mcap_path, **timing}
    if plot:
        from adaptive_ros.tools.plot import plot_run
        summary['figures'] = plot_run(mcap_path, output, ns)
    with open(os.path.join(output, 'summary.json'), 'w', encoding='utf-8') as fh:
        json.dump(summary, fh, indent=2)
    return summary


def _bring_up(group: ProcessGroup, domain_id: int | None, nodes: list) -> None:
    from adaptive_ros.tools.lifecycle import LifecycleClient
    from adaptive_ros.tools.lifecycle import LifecycleError
    client = LifecycleClient(domain_id, 'experiment_lifecycle')
    try:
        client.bring_up(nodes)
    except LifecycleError as exc:
        raise ExperimentFailed(f'bring-up: {exc}\n' + '\n'.join(
            f'--- {n} ---\n{group.tail(n)}' for n in group.procs), group.pids) from None
    finally:
        client.close()


def _judge(codes: dict, group: ProcessGroup, mcap_path: str | None) -> list:
    """
    Judge the run by its results; returns warnings, raises ExperimentFailed.

    The simulator must have finished by itself with 0, the others must not have failed by
    themselves (a positive exit code). One that wrote all it had to and then had to be
    killed (SIGTERM or SIGKILL after SIGINT's grace) is a warning, with the stacks it wrote,
    as long as the recording is complete and readable; an incomplete one fails the run.
    """
    failed = {n: c for n, c in codes.items()
              if c is None or c > 0 or (n == 'plant_simulator' and c != 0)}
    if failed:
        raise ExperimentFailed(f'processes failed: {failed}\n' + '\n'.join(
            f'--- {n} ---\n{group.tail(n)}' for n in failed), group.pids)
    warnings = []
    for name, code in codes.items():
        if code == 0 and name not in group.forced:
            continue
        if mcap_path is not None and not _complete(mcap_path):
            raise ExperimentFailed(
                f'{name} stopped by {group.forced.get(name, code)} and the recording '
                f'is not complete: {mcap_path}\n{group.tail(name, 60)}', group.pids)
        warnings.append({'process': name, 'exit_code': code,
                         'stopped_by': group.forced.get(name, 'SIGINT'),
                         'log_tail': group.tail(name, 60)})
    return warnings


def published_counts(log: str) -> dict:
    """Return the ``published counts`` a node's log ends with (nodes.common.teardown)."""
    counts = {}
    for line in log.splitlines():
        if line.startswith('published counts: '):
            counts.update(json.loads(line[len('published counts: '):]))
    return counts


def lost_messages(mcap_path: str, group: ProcessGroup) -> dict:
    """
    Return {topic: messages published but not recorded} over the recorded topics.

    What each node says it published against the recording's Statistics record; exact,
    since the recorder is stopped after the publishers (doc/recording.md, the stop).
    """
    from mcap.reader import make_reader
    with open(mcap_path, 'rb') as fh:
        summary = make_reader(fh).get_summary()
    recorded = {c.topic: summary.statistics.channel_message_counts.get(c.id, 0)
                for c in summary.channels.values()}
    published = {}
    for name in group.procs:
        if name != 'mcap_recorder':
            published.update(published_counts(group.tail(name, 100_000)))
    return {topic: published[topic] - recorded[topic] for topic in sorted(recorded)
            if topic in published and published[topic] != recorded[topic]}


def _complete(path: str) -> bool:
    """Return a finished MCAP file whose summary reads back."""
    try:
        mcap_file(path)
        from mcap.reader import make_reader
        with open(path, 'rb') as fh:
            return make_reader(fh).get_summary() is not None
    except Exception:                     # noqa: BLE001 - any failure means "not complete"
        return False


def _first_command_wall(log: str) -> float | None:
    for line in log.splitlines():
        if line.startswith('first command: '):
            return json.loads(line[len('first command: '):])['wall_time']
    return None


def _wait(condition, group: ProcessGroup, limit: float, what: str) -> None:
    deadline = time.monotonic() + limit
    while not condition():
        failed = group.failed()
        if failed:
            raise ExperimentFailed(f'while waiting for {what}: processes failed {failed}\n' +
                                   '\n'.join(f'--- {n} ---\n{group.tail(n)}' for n in failed),
                                   group.pids)
        if time.monotonic() > deadline:
            raise ExperimentFailed(f'timed out after {limit:.0f} s waiting for {what}',
                                   group.pids)
        time.sleep(0.02)


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-experiment', description=__doc__.splitlines()[0])
    ap.add_argument('config', type=as_type('config', input_file),
                    help='experiment YAML (config/*.yaml)')
    ap.add_argument('--output', type=as_type('--output', output_dir),
                    help='run directory (default runs/<config name>)')
    ap.add_argument('--duration', type=nonnegative('--duration'), help='override the duration, s')
    ap.add_argument('--domain-id', type=integer_in('--domain-id', 0, 232),
                    help='ROS_DOMAIN_ID for this run')
    ap.add_namespace('run every node in this namespace (its clock on NS/clock), e.g. '
                     "'/robot1': two experiments then share a domain without meeting")
    ap.add_argument('--timeout', type=positive('--timeout'), help='wall-time limit of the run, s')
    ap.add_argument('--no-plot', action='store_true', help='do not draw the figures')
    ap.add_argument('--thread-priority', type=integer_in('--thread-priority', 0, 99), default=0,
                    metavar='N',
                    help='SCHED_FIFO priority 1-99 for every process (needs the right to)')
    args = ap.parse_args(argv)
    output = args.output or os.path.join(
        'runs', os.path.splitext(os.path.basename(args.config))[0])
    try:
        summary = run_experiment(args.config, output, args.duration, args.domain_id,
                                 args.timeout, not args.no_plot,
                                 thread_priority=args.thread_priority,
                                 namespace=args.namespace)
    except (ConfigurationError, BadInput) as exc:
        return ap.fail(exc)
    except (RuntimeError, OSError) as exc:
        print(f'adaptive-ros-experiment: {exc}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    print_summary(summary)
    for warning in summary.get('warnings', []):
        print(f"  warning: {warning['process']} stopped by {warning['stopped_by']} "
              f"(exit code {warning['exit_code']}); its log: {output}/logs")
    for path in summary.get('figures', []):
        print(f'  figure {path}')
    return 0 if summary['all_finite'] else 1


if __name__ == '__main__':
    sys.exit(main())
