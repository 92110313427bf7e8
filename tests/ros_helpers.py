"""Helpers for tests that start ROS 2 processes: own domain id, loopback discovery."""

import fcntl
import os
import subprocess
import sys
import tempfile
import threading

import rclpy
from rclpy.executors import SingleThreadedExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '0')

#: The domain ids a test may take: ROS's 0-101 and 215-232 on Linux (the others' ports
#: reach the ephemeral range), less 0 (the id of anything started without one) and 232
#: (:func:`isolated_env`'s).
DOMAIN_IDS = (*range(1, 102), *range(215, 232))
ISOLATED_DOMAIN = 232
#: Where a run marks the ids it used (tests/run_suite.py sets it for the run's every phase;
#: a bare pytest makes its own in conftest).
RUN_DIRECTORY = 'ADAPTIVE_ROS_TEST_RUN'
#: Machine-wide locks: an id another run on this machine holds is not taken.
LOCKS = os.path.join(tempfile.gettempdir(), 'adaptive_ros_domains')
_held: list = []          # the lock files of the ids this process took, open until it exits


def new_domain_id() -> int:
    """
    Return a ROS domain id no other test of this run had, and no other run now holds.

    Each id is marked in the run's directory (never taken twice in a run, whatever the
    process) and locked on this machine while this process lives. A run that needs more
    ids than there are fails here rather than share one.
    """
    run = os.environ[RUN_DIRECTORY]
    os.makedirs(LOCKS, exist_ok=True)
    for domain in DOMAIN_IDS:
        try:
            os.close(os.open(os.path.join(run, f'domain_{domain}'),
                             os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            continue                                   # this run had it
        lock = open(os.path.join(LOCKS, f'{domain}.lock'), 'w')
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.close()                               # another run's: skipped, still marked
            continue
        _held.append(lock)
        return domain
    raise RuntimeError(f'every ROS domain id {DOMAIN_IDS[0]}-{DOMAIN_IDS[-1]} was taken in '
                       'this run: a test must not share one')


def isolated_env() -> dict:
    """
    Return an environment whose ROS processes discover nothing and send nothing.

    For a process that must refuse its input before it does anything: with the discovery
    range OFF it meets no other participant, so it needs no domain of its own.
    """
    env = dict(os.environ)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'OFF'
    env['ROS_DOMAIN_ID'] = str(ISOLATED_DOMAIN)
    return env


def refuse_in_one_process(rows: list, directory) -> list:
    """
    Run refusal ``rows`` ({'entry', 'argv', 'cwd'}) in one process (tests/refusals.py).

    Return each row's {'code', 'output'}, in order; ``directory`` holds the two JSON files.
    """
    import json
    rows_path, results_path = os.path.join(directory, 'rows.json'), os.path.join(
        directory, 'results.json')
    with open(rows_path, 'w', encoding='utf-8') as fh:
        json.dump(rows, fh)
    done = subprocess.run([sys.executable, os.path.join(os.path.dirname(__file__),
                                                        'refusals.py'), rows_path, results_path],
                          capture_output=True, text=True, timeout=600, env=isolated_env(),
                          stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stdout + done.stderr
    with open(results_path, encoding='utf-8') as fh:
        return json.load(fh)


def ros_env(domain_id: int) -> dict:
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    return env


def node_process(node: str, *ros_args: str, domain_id: int | None, **kw) -> subprocess.Popen:
    """Start ``node`` on ``domain_id``; None: :func:`isolated_env` (a node that must refuse)."""
    env = isolated_env() if domain_id is None else ros_env(domain_id)
    return subprocess.Popen([sys.executable, '-m', f'adaptive_ros.nodes.{node}', '--ros-args',
                             *ros_args], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, **kw)


def init_in_process(context, args=None) -> None:
    """
    ``rclpy.init`` of ``context`` for a test whose nodes all live in that one context.

    With the discovery range OFF a context's nodes meet each other and no other participant
    (not even another context of this process), so the test needs no domain id of its own:
    a run has only :data:`DOMAIN_IDS`, kept for the tests that start processes.
    """
    saved = os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'OFF'       # rcl reads it in rclpy.init
    try:
        rclpy.init(context=context, domain_id=ISOLATED_DOMAIN, args=args)
    finally:
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = saved


class InProcess:
    """
    An rclpy context of the test's own, spun in a thread.

    ``domain_id`` None: its nodes meet only each other (:func:`init_in_process`).
    """

    def __init__(self, domain_id: int | None):
        self.context = rclpy.Context()
        if domain_id is None:
            init_in_process(self.context)
        else:
            os.environ['ROS_DOMAIN_ID'] = str(domain_id)
            rclpy.init(context=self.context, domain_id=domain_id)
        self.executor = SingleThreadedExecutor(context=self.context)
        self._stop = threading.Event()
        self._thread = None

    def add(self, node):
        self.executor.add_node(node)
        return node

    def start(self):
        def spin():
            while not self._stop.is_set() and self.context.ok():
                self.executor.spin_once(timeout_sec=0.05)
        self._thread = threading.Thread(target=spin, daemon=True)
        self._thread.start()

    def close(self):
        self._stop.set()
        if self._thread:
            self._thread.join(5)
        for node in list(self.executor.get_nodes()):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)


def node_parameters(values: dict) -> list:
    """
    ``--params-file`` arguments for {node: {name: value}}, to follow the experiment file.

    A node's own section of the experiment file wins over a ``-p name:=value`` (rcl applies
    the file's '/**' entry, which -p joins, before the node's section); a second file's
    section of the same name does not.
    """
    import tempfile

    import yaml
    fd, path = tempfile.mkstemp(prefix='node_parameters_', suffix='.yaml')
    with os.fdopen(fd, 'w') as fh:
        yaml.safe_dump({f'/**/{node}': {'ros__parameters': v} for node, v in values.items()}, fh)
    return ['--params-file', path]


def call_service(client, request, limit: float = 10.0):
    """Return the response of ``client`` to ``request`` (an executor spins the client's node)."""
    import time
    future = client.call_async(request)
    deadline = time.monotonic() + limit
    while not future.done():
        assert time.monotonic() < deadline, f'no answer from {client.srv_name}'
        time.sleep(0.005)
    return future.result()


def one_link_sample(t_ns: int, q: float):
    """
    Return a sample the one-link controller answers, stamped ``t_ns``.

    Its reference (at rest) and a state at link angle ``q``.
    """
    from sensor_msgs.msg import JointState

    from adaptive_ros.nodes.common import to_stamp
    ref = JointState(name=['q_r', 'q_r_dot', 'r'], position=[0.0, 0.0, 0.0])
    js = JointState(name=['link'], position=[q], velocity=[0.0])
    ref.header.stamp = js.header.stamp = to_stamp(t_ns)
    return ref, js


def send_one_link_sample(pub_ref, pub_js, t_ns: int, q: float, answers: dict,
                         limit: float = 10.0):
    """
    Publish :func:`one_link_sample` at ``t_ns`` and return the answer.

    Waits until ``answers`` (filled by a subscription, keyed by stamp) holds it.
    """
    import time
    ref, js = one_link_sample(t_ns, q)
    pub_ref.publish(ref)
    pub_js.publish(js)
    deadline = time.monotonic() + limit
    while t_ns not in answers:
        assert time.monotonic() < deadline, f'no answer to the sample at {t_ns} ns'
        time.sleep(0.005)
    return answers[t_ns]


class Output:
    """A process's output as it comes: a thread reads it, so a quiet process blocks no one."""

    def __init__(self, proc):
        self.lines = []
        self.thread = threading.Thread(target=lambda: self.lines.extend(
            iter(lambda: proc.stdout.readline().decode(), '')), daemon=True)
        self.thread.start()

    def has(self, text: str) -> bool:
        return any(text in line for line in self.lines)

    def text(self) -> str:
        self.thread.join(10)
        return ''.join(self.lines)
