import ctypes
import json
import os
import signal
import sys
import tempfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config')
sys.path.insert(0, ROOT)

from adaptive_ros.dds import discovery_env  # noqa: E402 (the path above)
import leftovers  # noqa: E402
from ros_helpers import RUN_DIRECTORY  # noqa: E402

# loopback discovery and the quick first announcements, in this process (Fast DDS reads the
# profile at its first participant) and in every process a test starts
discovery_env(os.environ)

# a bare pytest is a run of its own (tests/run_suite.py gives its phases one directory)
os.environ.setdefault(RUN_DIRECTORY, tempfile.mkdtemp(prefix='adaptive_ros_run_'))
# an orphan of a test's process stays this process's descendant, so it is still found
ctypes.CDLL(None).prctl(36, 1, 0, 0, 0)            # PR_SET_CHILD_SUBREAPER
# started from a shell that ignores SIGINT (a background job, nohup), every process a test
# starts would inherit the ignored signal: a SIGINT the tests send to stop one then did
# nothing, and each wall-clock run waited 20 s to kill its two awake loops (the real-time
# phase took 365 s instead of 90). With a handler here, exec gives the children the default.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture
def config_path():
    return lambda name: os.path.join(CONFIG, f'{name}.yaml')


#: Every test module's tier (doc/testing.md): ``core`` imports no ROS and starts nothing,
#: ``ros`` runs rclpy in this process, ``processes`` starts other processes (nodes, colcon,
#: node.js). ``pytest -m core`` runs the core alone; a new module must be listed here.
TIERS = {
    'core': ('test_adaptive_law', 'test_architecture', 'test_batch', 'test_batch_mujoco',
             'test_bench',
             'test_config', 'test_drift', 'test_examples', 'test_fast_paths',
             'test_general_law', 'test_linters',
             'test_lyapunov', 'test_mujoco', 'test_net', 'test_outcomes', 'test_packaging',
             'test_recording_offline',
             'test_references', 'test_robot_rates', 'test_shipped_gains', 'test_standby',
             'test_arm',
             'test_structures', 'test_supervisor', 'test_two_link'),
    'ros': ('test_cdr', 'test_controller_inputs', 'test_lock_step_protocol',
            'test_readme_claims', 'test_real_time_inputs', 'test_reference_start',
            'test_sections',
            'test_two_joint_node'),
    'processes': ('test_bad_input', 'test_campaign', 'test_certify', 'test_docs',
                  'test_extension',
                  'test_faults',
                  'test_foxglove', 'test_lifecycle', 'test_wall_clock',
                  'test_live_parameters', 'test_namespaces', 'test_node_cli', 'test_nodes',
                  'test_robot_recipe',
                  'test_recipe', 'test_recording_ros', 'test_robot_driver', 'test_stress',
                  'test_tune', 'test_baselines'),
}
TIER_OF = {module: tier for tier, modules in TIERS.items() for module in modules}
#: Modules beyond the core tier that start no DDS participant (worker processes, Dask, Sphinx,
#: node.js): tests/run_suite.py runs them beside the ones that do. The rest of the ros and
#: processes tiers are marked ``dds``.
WITHOUT_DDS = ('test_baselines', 'test_campaign', 'test_certify', 'test_docs', 'test_foxglove',
               'test_tune')


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.module.__name__.rsplit('.', 1)[-1]
        if module not in TIER_OF:
            raise pytest.UsageError(f'{module} has no tier: add it to TIERS in tests/conftest.py')
        item.add_marker(getattr(pytest.mark, TIER_OF[module]))
        if module in REALTIME_MODULES:
            item.add_marker(pytest.mark.realtime)
        if TIER_OF[module] != 'core' and module not in WITHOUT_DDS:
            item.add_marker(pytest.mark.dds)


#: The processes first seen during a setup, waited for at their module's end (a module
#: fixture's live that long): {pid: test id}.
_from_setup: dict = {}


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_setup(item):
    item.stash[_BEFORE] = leftovers.descendants()
    yield
    for pid in leftovers.descendants() - item.stash[_BEFORE]:
        _from_setup.setdefault(pid, item.nodeid)
    item.stash[_AFTER_SETUP] = leftovers.descendants()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_teardown(item, nextitem):
    yield
    started = leftovers.descendants() - item.stash.get(_AFTER_SETUP, set()) - set(_from_setup)
    left = leftovers.left_alive(started)
    if nextitem is None or nextitem.module is not item.module:
        mine = {pid: test for pid, test in _from_setup.items() if test.split('::')[0] ==
                item.nodeid.split('::')[0]}
        for pid in mine:
            del _from_setup[pid]
        left.update(leftovers.left_alive(mine))
    if left:
        raise AssertionError('processes left alive (killed now): ' + '; '.join(
            f'{pid} {cmd}' for pid, cmd in sorted(left.items())))


_BEFORE = pytest.StashKey[set]()
_AFTER_SETUP = pytest.StashKey[set]()


# ------------------------------------------------------------------- real-time verdicts
#: The tests that judge a loop on the wall clock. tests/run_suite.py runs them first, alone on
#: a quiet machine (``-m realtime``), and the rest after them.
REALTIME_MODULES = ('test_wall_clock', 'test_robot_recipe')
_verdicts: dict = {}


def pytest_runtest_logreport(report):
    if 'realtime' not in report.keywords:
        return
    if report.when == 'call' or report.outcome != 'passed':
        _verdicts[report.nodeid] = ('no verdict' if report.skipped else report.outcome,
                                    report.longreprtext.splitlines()[-1:]
                                    if report.skipped else [])


def pytest_terminal_summary(terminalreporter):
    if not _verdicts:
        return
    outcomes = [v[0] for v in _verdicts.values()]
    given = sum(o in ('passed', 'failed') for o in outcomes)
    line = (f'real-time verdicts: {given} of {len(outcomes)} '
            f"({outcomes.count('passed')} passed, {outcomes.count('failed')} failed, "
            f"{outcomes.count('no verdict')} without a verdict)")
    terminalreporter.write_line(line)
    for nodeid, (outcome, why) in sorted(_verdicts.items()):
        if outcome == 'no verdict':
            terminalreporter.write_line(f'  no verdict: {nodeid}: {" ".join(why)}')
    with open(os.path.join(os.environ[RUN_DIRECTORY], 'verdicts.json'), 'w',
              encoding='utf-8') as fh:
        json.dump({'line': line, 'verdicts': _verdicts}, fh, indent=1)
