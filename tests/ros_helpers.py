"""Helpers for tests that start ROS 2 processes: own domain id, loopback discovery."""

import itertools
import os
import subprocess
import sys
import threading

import rclpy
from rclpy.executors import SingleThreadedExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '0')

_ids = itertools.count()


def new_domain_id() -> int:
    """Return a domain id for one test, different for each test and for concurrent runs."""
    return 1 + (os.getpid() * 7 + next(_ids)) % 100


def ros_env(domain_id: int) -> dict:
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    return env


def node_process(node: str, *ros_args: str, domain_id: int, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, '-m', f'adaptive_ros.nodes.{node}', '--ros-args',
                             *ros_args], env=ros_env(domain_id), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, **kw)


class InProcess:
    """An rclpy context of the test's own, spun in a thread."""

    def __init__(self, domain_id: int):
        os.environ['ROS_DOMAIN_ID'] = str(domain_id)
        self.context = rclpy.Context()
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


#: The experiment files' start-up waits less the recorder's (a lock-step loop of three nodes).
WITHOUT_RECORDER = ['--params-file', os.path.join(ROOT, 'config', 'without_recorder.yaml')]

#: A lock-step controller in the test's process, its publish replaced: no subscribers to wait
#: for before it answers (the experiment files wait for the simulator's and the recorder's).
ANSWER_AT_ONCE = node_parameters({'adaptive_controller': {'min_subscribers': {
    'effort_command': 0, 'effort_controller_commands': 0, 'state': 0}}})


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
