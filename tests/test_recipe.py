"""
The `ros2 run` recipe of the README: the installed executables, a shell each, the example's file.

The three nodes with the example's file alone run the experiment to its end, in any start
order. With the recorder, every node is given config/record.yaml too, and whatever order
they start in, the recording holds every sample from t = 0 on every topic and the
experiment file in its metadata (record.yaml declares which topics to record, and whom the
first sample waits for).
"""

import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from adaptive_ros import topics as T
from adaptive_ros.recording.mcap_io import CONFIG_METADATA
from adaptive_ros.recording.mcap_io import read_messages
from adaptive_ros.recording.mcap_io import read_metadata
from adaptive_ros.recording.mcap_io import stamp_ns
from adaptive_ros.tools.experiment import published_counts
from conftest import CONFIG
from ros_helpers import new_domain_id
from ros_helpers import Output
from ros_helpers import ros_env

BIN = os.path.dirname(sys.executable)
DURATION = 0.2
WATCHDOG = 0.5          # the controller's watchdog_timeout (its default)
#: what the controller logs (at INFO) once no state came for WATCHDOG after the run's end
ENDED = "joint_states ended after the run's duration (0.2 s)"
ORDERS = [
    ('mcap_recorder', 'adaptive_controller', 'reference_generator', 'plant_simulator'),
    ('plant_simulator', 'reference_generator', 'adaptive_controller', 'mcap_recorder'),
    ('adaptive_controller', 'plant_simulator', 'mcap_recorder', 'reference_generator'),
]


RECORD = os.path.join(CONFIG, 'record.yaml')
ALONE = [('adaptive_controller', 'reference_generator', 'plant_simulator'),
         ('plant_simulator', 'adaptive_controller', 'reference_generator')]


def recipe(node, config, output=None):
    """
    Return the recipe's line for ``node``, with the executable this environment installed.

    With an ``output``, the recording's: config/record.yaml after the example's file.
    """
    args = [os.path.join(BIN, node), '--ros-args', '--params-file', config]
    if output is not None:
        args += ['--params-file', RECORD]
    return args + (['-p', f'output:={output}'] if node == 'mcap_recorder' else [])


def short_run(tmp_path):
    """Return the one-link example's file, its duration cut to DURATION, and its tree."""
    with open(f'{CONFIG}/one_link.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    tree['/**']['ros__parameters']['duration'] = DURATION    # a short run of the same file
    config = tmp_path / 'one_link.yaml'
    config.write_text(yaml.safe_dump(tree, sort_keys=False))
    return config, tree


def run_recipe(order, config, output=None):
    """Start ``order`` a shell apart, let the simulator finish, stop the rest; their logs."""
    env = ros_env(new_domain_id())
    procs, outs = {}, {}
    try:
        for node in order:
            procs[node] = subprocess.Popen(recipe(node, str(config), output), env=env,
                                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                           stdin=subprocess.DEVNULL)
            outs[node] = Output(procs[node])
            time.sleep(0.5)                  # a person starting the next shell
        procs['plant_simulator'].wait(120)
        assert procs['plant_simulator'].returncode == 0, outs['plant_simulator'].text()
        # the others run on, as in four shells, past the controller's watchdog_timeout: until
        # it has said that the states ended with the run
        deadline = time.monotonic() + WATCHDOG + 10.0
        while not outs['adaptive_controller'].has(ENDED) and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        # the recorder last, as doc/recording.md says: it then holds all the others sent
        last = [n for n in procs if n == 'mcap_recorder']
        for group in ([n for n in procs if n not in last], last):
            for node in group:
                if procs[node].poll() is None:
                    procs[node].send_signal(signal.SIGINT)
            for node in group:
                procs[node].wait(30)
        logs = {node: out.text() for node, out in outs.items()}
    assert all(p.returncode == 0 for p in procs.values()), logs
    # the run's end is not a fault: the watchdog says so at INFO, nobody logs an error
    assert all('[ERROR]' not in log and 'Traceback' not in log for log in logs.values()), logs
    assert ENDED in logs['adaptive_controller']
    return logs


@pytest.mark.parametrize('order', ALONE, ids=['controller first', 'simulator first'])
def test_the_three_nodes_run_the_example_with_its_file_alone(tmp_path, order):
    config, _ = short_run(tmp_path)
    logs = run_recipe(order, config)
    steps = int(round(DURATION * 1e4))
    assert f'finished at t = {DURATION:.4f} s, {steps} steps' in logs['plant_simulator']
    published = published_counts(logs['adaptive_controller'])
    # every sample answered (a repeated stamp gets the same command again)
    assert published['/effort_command'] >= steps + 1


@pytest.mark.parametrize('order', ORDERS, ids=['recorder first', 'simulator first', 'mixed'])
def test_the_readme_recipe_records_every_sample_in_any_start_order(tmp_path, order):
    config, tree = short_run(tmp_path)
    output = tmp_path / 'run.mcap'
    logs = run_recipe(order, config, str(output))
    samples = set(range(0, int(round(DURATION * 1e4)) + 1))
    stamps = {topic: set() for topic in T.RUN_TOPICS}
    counts = dict.fromkeys(T.RUN_TOPICS, 0)
    for topic, _, msg in read_messages(str(output)):
        counts[topic] += 1
        if hasattr(msg, 'header'):
            stamps[topic].add(stamp_ns(msg.header.stamp) // 100_000)
    for topic, seen in stamps.items():
        # the reference may also carry its preview of the tick after the last
        extra = {max(samples) + 1} if topic == T.REFERENCE else set()
        if topic != T.FORWARD_COMMANDS:
            assert samples <= seen <= samples | extra, (topic, sorted(samples ^ seen)[:5])
    # and on every topic exactly what its node published (a sample sent again after
    # retry_period, the reference's preview of the tick after the last: the nodes count them)
    published = {}
    for node in ('plant_simulator', 'reference_generator', 'adaptive_controller'):
        published.update(published_counts(logs[node]))
    assert counts == {t: published[t] for t in T.RUN_TOPICS}, (counts, published)
    metadata = read_metadata(str(output))[CONFIG_METADATA]
    assert metadata['config_path'] == str(config)
    assert yaml.safe_load(metadata['config']) == tree
