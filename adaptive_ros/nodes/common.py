"""What the three nodes share: QoS, parameter declaration from config.py, stamps, main()."""

from __future__ import annotations

import faulthandler
import gc
import json
import math
import os
import signal
import sys
import time

from builtin_interfaces.msg import Time
from rcl_interfaces.msg import ParameterDescriptor
from rcl_interfaces.msg import ParameterType
import rclpy
from rclpy._rclpy_pybind11 import RCLError
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.executors import SingleThreadedExecutor
from rclpy.lifecycle import LifecycleNode
from rclpy.lifecycle import LifecycleState
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.time import Time as RclTime
from rclpy.time_source import TimeSource
import yaml

from adaptive_ros.config import ConfigurationError
from adaptive_ros.config import file_sections
from adaptive_ros.config import NODE_PARAMETERS
from adaptive_ros.config import parameter_specs
from adaptive_ros.config import SELECTORS
from adaptive_ros.dds import mapped_files
from adaptive_ros.dds import owner_alive
from adaptive_ros.dds import profile_env
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.loop import index_map

#: Every topic of the loop: reliable, and deep enough that a slow subscriber (a recorder,
#: a monitor) is not overrun by a publisher that keeps only unacknowledged samples.
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                 reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
#: A real-time loop's inputs (states, references, commands): the newest sample only, as
#: ros2_control's realtime buffers hold. With QOS, a subscriber that fell behind worked through
#: its queue in order and answered states up to 170 ms old (seen) while it seemed to answer
#: every period.
LATEST = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


#: A lock-step loop's outputs: keep-all, so that the writer holds each sample until every
#: reliable reader (a recorder among them) has acknowledged it, and a publish waits while its
#: history is full (adaptive_ros/fastdds_profile.xml: up to 30 s). A lock-step loop has no
#: deadline to miss; with KEEP_LAST 1000 a recorder held off the CPU for 2 s lost 3 140 of
#: every topic's samples (the writer dropped what was not yet acknowledged).
LOSSLESS = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def input_qos(lock_step: bool) -> QoSProfile:
    """Return the QoS of a loop's input: every sample in lock-step, the newest in real time."""
    return QOS if lock_step else LATEST


def output_qos(lock_step: bool) -> QoSProfile:
    """
    Return the QoS of a loop's output: keep-all in lock-step, QOS in real time.

    In real time a publish must never wait for a slow subscriber: a robot's loop goes on, and
    a recorder more than QOS's depth behind loses samples (doc/recording.md says which).
    """
    return LOSSLESS if lock_step else QOS


_TYPES = {
    'integer': (ParameterType.PARAMETER_INTEGER, Parameter.Type.INTEGER),
    'double': (ParameterType.PARAMETER_DOUBLE, Parameter.Type.DOUBLE),
    'bool': (ParameterType.PARAMETER_BOOL, Parameter.Type.BOOL),
    'string': (ParameterType.PARAMETER_STRING, Parameter.Type.STRING),
    'double_array': (ParameterType.PARAMETER_DOUBLE_ARRAY, Parameter.Type.DOUBLE_ARRAY),
    'string_array': (ParameterType.PARAMETER_STRING_ARRAY, Parameter.Type.STRING_ARRAY),
}
#: the arguments this process gave rclpy.init (run() sets them), for the --params-file names
_ARGV: list = []


def declare_spec(node: Node, name: str, spec) -> object:
    """
    Declare parameter ``name`` by its config.Spec and return its value.

    Declared once (a managed node configured again reads it); None if optional and not set.
    """
    # use_sim_time is rclpy's own
    if name != 'use_sim_time' and not node.has_parameter(name):
        ptype, rtype = _TYPES[spec.ros_type]
        descriptor = ParameterDescriptor(description=spec.description,
                                         read_only=spec.read_only, type=ptype)
        try:
            node.declare_parameter(name, rtype if spec.default is None else spec.default,
                                   descriptor)
        except rclpy.exceptions.InvalidParameterTypeException as exc:
            raise ConfigurationError(
                f'{node.get_name()}.{name}', f'a {spec.ros_type.replace("_", " ")}'
                + (' (write 2.0, not 2)' if 'double' in spec.ros_type else ''),
                exc.parameter.value if hasattr(exc, 'parameter') else str(exc)) from None
    try:
        value = node.get_parameter(name).value
    except rclpy.exceptions.ParameterUninitializedException:
        return None                       # optional and not set
    if spec.ros_type.endswith('_array') and value is not None:
        value = list(value)
    return value


def ros_parameters(node: Node, kind: str) -> dict:
    """
    Declare every parameter of ``kind`` (config.NODE_PARAMETERS) on ``node`` and read them.

    The class selector (plant/structure/reference) is read first, since it decides which
    ``parameters.*`` exist. A name in the parameter file that is not declared is an error.
    """
    selector = SELECTORS[kind]
    values = {selector: declare_spec(node, selector, NODE_PARAMETERS[kind][selector])}
    if values[selector] is None:
        raise ConfigurationError(f'{node.get_fully_qualified_name()}.{selector}',
                                 'a value (it has no default)', sections_seen(node))
    # twice: a class whose parameters its model decides (a MuJoCo plant's bodies) is told
    # its own first (the model's file)
    for _ in range(2):
        specs = parameter_specs(kind, {k: v for k, v in values.items() if v is not None})
        for name, spec in specs.items():
            if name not in values:
                values[name] = declare_spec(node, name, spec)
    # rclpy keeps the overrides of the parameter file here; it has no public accessor.
    overrides = getattr(node, '_parameter_overrides', {})
    unknown = sorted(set(overrides) - set(specs) - {'qos_overrides'})
    unknown = [u for u in unknown if not u.startswith('qos_overrides.')]
    if unknown:
        raise ConfigurationError(f'{kind}.{unknown[0]}', f'one of {sorted(specs)}', unknown[0])
    warn_shadowed_overrides(node, values)
    return {k: v for k, v in values.items() if v is not None}


def command_line_values(argv=None) -> dict:
    """
    Return the ``-p name:=value`` (``--param``) values among the ROS arguments.

    Parsed as rcl does (YAML).
    """
    argv = _ARGV if argv is None else argv
    out = {}
    for flag, arg in zip(argv, argv[1:]):
        if flag in ('-p', '--param') and ':=' in arg:
            name, _, text = arg.partition(':=')
            try:
                out[name] = yaml.safe_load(text)
            except yaml.YAMLError:
                pass
    return out


def warn_shadowed_overrides(node: Node, values: dict) -> None:
    """
    Warn of a ``-p`` that did not take effect.

    rcl applies a parameter file's ``/**`` section, which ``-p`` joins, before the node's own
    section: a value that section sets wins over the command line. Silently, unless told.
    """
    for name, wanted in command_line_values().items():
        if name not in values or values[name] is None:
            continue
        got = values[name]
        same = (list(got) == list(wanted)) if isinstance(wanted, list) else got == wanted
        if not same:
            node.get_logger().warning(
                f'-p {name}:={wanted!r} did not take effect ({name} = {got!r}): the parameter '
                f"file's section for this node sets it, and rcl applies that after -p; give "
                f'it in a second --params-file under /**/{node.get_name()} instead')


def params_files(argv=None) -> list[str]:
    """Return the --params-file paths among this process's ROS arguments."""
    argv = _ARGV if argv is None else argv
    return [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == '--params-file']


def sections_seen(node: Node) -> str:
    """Why a node found no parameters of its own: what its parameter files hold."""
    files = params_files()
    if not files:
        return 'nothing (no --params-file given)'
    found = []
    for path in files:
        try:
            with open(path, encoding='utf-8') as fh:
                found += [name for name, _ in file_sections(yaml.safe_load(fh) or {}, path)]
        except (OSError, yaml.YAMLError, ConfigurationError, AttributeError):
            pass
    return (f'nothing: no section of {files} matches {node.get_fully_qualified_name()} '
            f"(the file's sections: {found}; '/**/{node.get_name()}' matches it in any "
            'namespace)')


SUCCESS, FAILURE = TransitionCallbackReturn.SUCCESS, TransitionCallbackReturn.FAILURE


class ManagedNode(LifecycleNode):
    """
    A lifecycle (managed) node that brings itself up when ``autostart`` is true.

    Subclasses give ``configure()`` (build from the parameters, create the node's
    publishers, subscriptions, services; raise ConfigurationError on a bad one),
    ``activate()`` and ``deactivate()``. What ``configure()`` created is destroyed on
    cleanup and shutdown, so a node can be configured again. With ``autostart`` (the
    default, so that ``ros2 run`` works alone) the node configures and activates itself
    as it is created, and a bad configuration is raised (run() logs one line, exit 2);
    otherwise it waits for ``~/change_state`` and a refused configuration leaves it
    unconfigured, with the reason logged.
    """

    NODE_NAME = ''

    def __init__(self, **kwargs):
        super().__init__(self.NODE_NAME, **kwargs)
        self.active = False
        self.configure_error: Exception | None = None
        self._owned: list = []
        self.autostart = declare_spec(self, 'autostart', NODE_PARAMETERS[self.NODE_NAME][
            'autostart'])
        if self.autostart:
            if self.trigger_configure() != SUCCESS:
                raise self.configure_error
            self.trigger_activate()

    def configure(self) -> None:
        raise NotImplementedError

    def activate(self) -> None:
        """Start the node's work (on ``activate``)."""

    def deactivate(self) -> None:
        """Stop it (on ``deactivate``, and on ``shutdown`` while active)."""

    def _entities(self) -> list:
        return [*self.publishers, *self.subscriptions, *self.services, *self.clients,
                *self.timers]

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        before = {id(e) for e in self._entities()}
        self.configure_error = None
        try:
            self.configure()
        except Exception as exc:               # noqa: BLE001 - rclpy would swallow it
            self.configure_error = exc
        self._owned = [e for e in self._entities() if id(e) not in before]
        exc = self.configure_error
        if exc is None:
            self.get_logger().info('configured')
            return SUCCESS
        self.release()
        if not self.autostart:
            if isinstance(exc, (ConfigurationError, BadInput)):
                reason = f'bad configuration: {exc}'
            else:
                reason = f'configure failed: {exc!r}'
            self.get_logger().error(f'{reason}; still unconfigured')
        return FAILURE

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.active = True
        self.activate()
        self.get_logger().info('active')
        return SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.active = False
        self.deactivate()
        self.get_logger().info('inactive')
        return SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.release()
        self.get_logger().info('cleaned up: unconfigured')
        return SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self.active:
            self.active = False
            self.deactivate()
        self.release()
        return SUCCESS

    def release(self) -> None:
        """Destroy what configure() created."""
        kinds = ((list(self.publishers), self.destroy_publisher),
                 (list(self.subscriptions), self.destroy_subscription),
                 (list(self.services), self.destroy_service),
                 (list(self.clients), self.destroy_client),
                 (list(self.timers), self.destroy_timer))
        for entity in self._owned:
            for existing, destroy in kinds:
                if any(e is entity for e in existing):
                    destroy(entity)
        self._owned = []


class CountingPublisher:
    """A publisher that counts its messages; run() logs the counts when the node ends."""

    def __init__(self, node: Node, msg_type, topic: str, qos=QOS):
        self.publisher = node.create_publisher(msg_type, topic, qos)
        self.count = 0
        # kept: a managed node's cleanup destroys the publisher, its count still counts
        self._topic_name = self.publisher.topic_name
        if not hasattr(node, 'counting_publishers'):
            node.counting_publishers = []
        node.counting_publishers.append(self)

    def publish(self, msg) -> None:
        self.publisher.publish(msg)
        self.count += 1

    def get_subscription_count(self) -> int:
        return self.publisher.get_subscription_count()

    @property
    def topic_name(self) -> str:
        return self._topic_name


def published_counts(node: Node) -> dict:
    """Return {topic: messages published}, summed over every configure of a managed node."""
    counts: dict = {}
    for p in getattr(node, 'counting_publishers', []):
        counts[p.topic_name] = counts.get(p.topic_name, 0) + p.count
    return counts


class Ages:
    """
    How old the states a real-time controller answered were, at its answer: a histogram.

    The age is this host's clock (``time.time_ns()``) at the answer minus the state's stamp,
    so it means the latency where the driver stamps with the same clock (a robot's ROS time,
    the package's simulator). 0.05 ms bins up to 100 ms, older ones counted in the last;
    bounded whatever the run's length. A queue the controller works through shows as ages
    of many periods.
    """

    BIN_NS = 50_000
    BINS = 2000

    def __init__(self):
        self.counts = [0] * (self.BINS + 1)
        self.n = 0
        self.max_ns = None

    def add(self, age_ns: int) -> None:
        self.counts[min(self.BINS, max(0, age_ns // self.BIN_NS))] += 1
        self.n += 1
        if self.max_ns is None or age_ns > self.max_ns:
            self.max_ns = age_ns

    def percentile(self, q: float) -> float:
        """Return the upper edge (ms) of the bin that holds the q-th percentile, q in 0-100."""
        need, seen = q / 100.0 * self.n, 0
        for i, count in enumerate(self.counts):
            seen += count
            if count and seen >= need:
                return (i + 1) * self.BIN_NS / 1e6
        return math.nan

    def summary(self) -> dict:
        return {'answered': self.n, 'p50_ms': self.percentile(50), 'p99_ms': self.percentile(99),
                'max_ms': self.max_ns / 1e6 if self.n else None}


def to_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def to_stamp(t_ns: int) -> Time:
    return Time(sec=int(t_ns // 1_000_000_000), nanosec=int(t_ns % 1_000_000_000))


class StampClock:
    """
    A node's clock on simulated time, set from stamps the node receives anyway.

    What use_sim_time gives, without rclpy's own best-effort /clock subscription: in
    lock-step that is a second delivery of every tick to the process, ahead of the
    message the loop waits for (10-18 % of the loop rate here). rclpy's public
    TimeSource, attached to the clock and to no node, so it subscribes to nothing.
    """

    def __init__(self, node: Node):
        self.clock = node.get_clock()
        self._source = TimeSource()
        self._source.attach_clock(self.clock)
        self._source.ros_time_is_active = True

    def set_time(self, t_ns: int) -> None:
        """Set the clock to ``t_ns``; a stamp before 0 (a negative ``sec``) leaves it."""
        if t_ns >= 0:            # rclpy's Time refuses negative values: not for a bad stamp
            self.clock.set_ros_time_override(RclTime(nanoseconds=t_ns,
                                                     clock_type=self.clock.clock_type))


class NameIndex:
    """
    Map the ``wanted`` names to their indices in a message's ``name`` list.

    :func:`adaptive_ros.loop.index_map`, cached per distinct list; KeyError naming the
    missing ones.
    """

    def __init__(self, wanted, what: str):
        self.wanted, self.what = tuple(wanted), what
        self._cache: dict[tuple, list] = {}

    def __call__(self, names) -> list:
        key = tuple(names)
        found = self._cache.get(key)
        if found is None:
            found = index_map(self.wanted, key, self.what).tolist()
            if len(self._cache) < 64:          # a few distinct layouts in practice
                self._cache[key] = found
        return found


def make_executor():
    """
    Return rclpy's EventsExecutor (about twice the loop rate of the single-threaded one here).

    ADAPTIVE_ROS_EXECUTOR=single selects the SingleThreadedExecutor. Either is spun in
    short slices by run(): EventsExecutor.spin() does not return on SIGINT.
    """
    if os.environ.get('ADAPTIVE_ROS_EXECUTOR', 'events') == 'single':
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def set_thread_priority(node: Node, priority: int) -> bool:
    """
    SCHED_FIFO ``priority`` for every thread of this process (0: leave as is).

    Threads inherit the policy of their creator, but rclpy and the DDS layer have
    made theirs by now, so each is set by its id. Without the right to, a warning.
    """
    if priority <= 0:
        return False
    try:
        for tid in os.listdir('/proc/self/task'):
            os.sched_setscheduler(int(tid), os.SCHED_FIFO, os.sched_param(priority))
    except (OSError, AttributeError) as exc:
        node.get_logger().warning(f'thread_priority {priority} not applied: {exc}')
        return False
    node.get_logger().info(f'SCHED_FIFO priority {priority} on every thread')
    return True


def wants_help(argv, name: str, doc: str) -> bool:
    user_args = argv[1:argv.index('--ros-args')] if '--ros-args' in argv else argv[1:]
    if '-h' in user_args or '--help' in user_args:
        print(f'usage: {name} [--ros-args --params-file CONFIG.yaml [-p name:=value] '
              f'[-r from:=to]]\n\n{doc.strip()}')
        return True
    return False


#: Seconds of teardown after which every thread's stack is written to stderr and the process
#: exits with code 1. A node's work is done by then (its counts printed, a recording
#: finished); what is left is rclpy's and the DDS layer's. Seen on a loaded machine: a node
#: that spun in rclpy's destroy_node for good (80 % of a core, GIL held, so that only
#: faulthandler's own thread could still act).
TEARDOWN_DEADLINE = 5.0


#: How long a node that stops waits for its reliable subscribers' acknowledgments.
ACK_LIMIT = 2.0


def wait_acknowledged(node, limit: float = ACK_LIMIT) -> list:
    """
    Wait until every reliable subscriber has acknowledged what the node published.

    A sample a reader missed (its shared-memory port full while it was descheduled) is sent
    again only while its writer lives: a node destroyed first loses it for good (seen: a
    recording short of the last 3 of 3 001 samples). With the package's profile a writer asks
    for acknowledgments every 20 ms, so this is quick; ``limit`` bounds it for a subscriber
    that no longer answers. Returns the topics not acknowledged in time (logged).
    """
    deadline = time.monotonic() + limit
    late = []
    for pub in list(getattr(node, 'publishers', [])):
        left = max(0.0, deadline - time.monotonic())
        try:
            if not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
                late.append(pub.topic_name)
        except Exception:                    # noqa: BLE001 - teardown goes on regardless
            pass
    if late:
        node.get_logger().warning(f'not acknowledged within {limit} s by every subscriber '
                                  f'(their last samples may be lost): {sorted(late)}')
    return late


def dead_peers_mapped(maps: str = '/proc/self/maps') -> list:
    """
    Return the Fast DDS shared-memory files this process has mapped whose owner has died.

    Every process that shares memory with a peer (its data segment, its port) maps the
    peer's file; the owner holds a lock on the file's ``_el`` companion for as long as it
    lives, so a free lock is an owner that died without closing it (SIGKILL, a crash).
    """
    dead = []
    for path in sorted(mapped_files(maps)):
        # ' (deleted)': removed by its owner as it closed
        if not path.endswith(' (deleted)') and owner_alive(path) is False:
            dead.append(path)
    return dead


def teardown(node, executor) -> None:
    """
    Stop the node's timers, take it out of the executor, then destroy both and the context.

    In this order because a node still held by the EventsExecutor (a timer callback under
    way, or not yet released) is "in use", and rclpy's destroy_node then waits for it for
    ever: seen here as a controller that never exited after SIGINT while its watchdog timer
    was publishing (about one stop in a dozen).
    """
    if node is not None:
        for timer in list(getattr(node, 'timers', [])):
            timer.cancel()
    if executor is not None:
        if node is not None:
            try:
                executor.remove_node(node)
            except Exception:                    # noqa: BLE001 - teardown goes on regardless
                pass
        executor.shutdown(timeout_sec=1.0)
    if node is not None:
        wait_acknowledged(node)
        counts = published_counts(node)
        if counts:
            # one JSON line: the recorder's completeness is checked against it
            print(f'published counts: {json.dumps(counts, sort_keys=True)}', flush=True)
        ages = getattr(node, 'ages', None)
        if ages is not None and ages.n:
            print(f'ages of the states answered: {json.dumps(ages.summary())}', flush=True)
        dead = dead_peers_mapped()
        if dead:
            # Fast DDS 2.14 can crash (SIGSEGV) closing this process's shared-memory port
            # once a peer that wrote into it was killed: seen in 2 of 12 stops under load
            # (core: rcl_node_fini ... SharedMemChannelResource::release), never in 40 with
            # the peer stopped cleanly. The node's entities go (peers see them leave), the
            # participant is left to the operating system: os._exit in run().
            node.get_logger().warning(
                f'a peer died without closing its shared memory ({len(dead)} files): '
                'leaving the DDS participant to the operating system')
            # what its destroy_node would have done (the recorder: finish its file)
            close_file = getattr(node, 'close_file', None)
            if close_file is not None:
                close_file()
            destroy_entities(node)
            remove_own_segments()
            raise _LeaveParticipant()
        node.destroy_node()
    rclpy.try_shutdown()


def remove_own_segments(fds: str = '/proc/self/fd') -> list:
    """
    Remove this process's own Fast DDS data segments (not its ports) from /dev/shm.

    What Fast DDS does as it closes a participant, for a process that leaves its
    participant to the operating system: a segment is its own where it holds the lock file
    open (``_el``). A peer that still reads one keeps its mapping; ports are shared, and
    Fast DDS reclaims a dead one as it opens it again.
    """
    removed = []
    try:
        links = [os.readlink(os.path.join(fds, fd)) for fd in os.listdir(fds)]
    except OSError:
        return removed
    for target in links:
        name = os.path.basename(target)
        if target.startswith('/dev/shm/fastrtps_') and name.endswith('_el') \
                and not name.startswith('fastrtps_port'):
            for path in (target[:-len('_el')], target):
                try:
                    os.unlink(path)
                    removed.append(path)
                except OSError:
                    pass
    return removed


class _LeaveParticipant(Exception):
    """Teardown's word to run(): exit without closing the DDS participant."""


def destroy_entities(node) -> None:
    """Destroy the node's publishers, subscriptions, services, clients and timers."""
    for entities, destroy in ((node.publishers, node.destroy_publisher),
                              (node.subscriptions, node.destroy_subscription),
                              (node.services, node.destroy_service),
                              (node.clients, node.destroy_client),
                              (node.timers, node.destroy_timer)):
        for entity in list(entities):
            try:
                destroy(entity)
            except Exception:                    # noqa: BLE001 - teardown goes on regardless
                pass


def check_params_files(paths) -> None:
    """Each --params-file exists and is a readable file (rcl's own message is a traceback)."""
    for path in paths:
        input_file(path, '--params-file')


def run(node_class, argv=None) -> int:
    """
    Create ``node_class()``, spin until it finishes or is shut down, return the exit code.

    A bad configuration is logged as one error line and exits 2 before anything moves.
    A node that ends by itself sets ``node.done`` (a Future) to its exit code.
    """
    argv = sys.argv if argv is None else argv
    name = node_class.NODE_NAME
    if wants_help(argv, name, sys.modules[node_class.__module__].__doc__ or ''):
        return 0
    # Our own SIGINT/SIGTERM handlers only raise a flag: the loop below then stops spinning
    # and tears down in order (executor, node, context). Letting rclpy shut the context down
    # from its signal handler while the EventsExecutor's timer thread still fires callbacks
    # crashed the process now and then (SIGSEGV at exit, seen here).
    _ARGV[:] = argv
    profile_env(os.environ)             # read by Fast DDS at this process's first participant
    try:
        check_params_files(params_files(argv))
        rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    except (BadInput, RCLError) as exc:
        reason = str(exc).splitlines()[0] if isinstance(exc, BadInput) else (
            f'--params-file: expected a parameter file rcl can parse, received '
            f"{params_files(argv)} ({str(exc).split('Error: ')[-1].split(', at ')[0]})")
        print(f'[ERROR] [{name}]: bad configuration: {reason}', file=sys.stderr, flush=True)
        return 2
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, frame: stop.append(signum))
    # A process that hangs shows where: every thread's stack on SIGTERM (which a runner
    # sends only after SIGINT did not stop it) and on SIGUSR1, and after TEARDOWN_DEADLINE
    # of teardown (faulthandler writes from its own C handler, whatever holds the GIL).
    faulthandler.enable(all_threads=True)            # and on a crash (SIGSEGV, SIGABRT)
    faulthandler.register(signal.SIGTERM, all_threads=True, chain=True)
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    node = None
    executor = None
    code = 0
    ended = False                     # no exception on its way out of the loop below
    try:
        node = node_class()
        executor = make_executor()
        executor.add_node(node)
        set_thread_priority(node, getattr(node, 'thread_priority', 0))
        # What start-up allocated stays: out of the collector's sight, so that a full
        # collection in the loop does not walk it (pauses of milliseconds otherwise).
        gc.collect()
        gc.freeze()
        done = getattr(node, 'done', None)
        # Short spins, so that the stop flag is seen within 0.1 s whatever the executor.
        while not stop and rclpy.ok() and not (done is not None and done.done()):
            if done is None:
                executor.spin_once(timeout_sec=0.1)
            else:
                executor.spin_until_future_complete(done, timeout_sec=0.1)
        code = int(done.result()) if done is not None and done.done() else 0
        drain = getattr(node, 'drain', None)
        if stop and drain is not None:      # stopped: take what is queued (the recorder)
            drain(executor)
    except (ConfigurationError, BadInput) as exc:
        rclpy.logging.get_logger(name).error(f'bad configuration: {exc}')
        code = 2
        ended = True
    except (KeyboardInterrupt, ExternalShutdownException):
        ended = True
    else:
        ended = True
    finally:
        faulthandler.dump_traceback_later(TEARDOWN_DEADLINE, exit=True)
        try:
            teardown(node, executor)
        except _LeaveParticipant:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code if ended else 1)      # an error on its way out is not a success
        faulthandler.cancel_dump_traceback_later()
    return code
