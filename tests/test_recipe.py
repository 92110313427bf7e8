"""
The README's `ros2 run` recipe: four executables, four shells, only the experiment file.

Whatever order they start in, the recording holds every sample from t = 0 on every topic
and the experiment file in its metadata (the recorder and the simulator read what the file
declares: which topics to record, and whom the first sample waits for).
"""

import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest
import yaml

from adaptive_ros.recording import topics as T
from adaptive_ros.recording.mcap_io import CONFIG_METADATA
from adaptive_ros.recording.mcap_io import read_messages
from adaptive_ros.recording.mcap_io import read_metadata
from adaptive_ros.recording.mcap_io import stamp_ns
from conftest import CONFIG
from ros_helpers import new_domain_id
from ros_helpers import ros_env

BIN = os.path.dirname(sys.executable)
DURATION = 0.2
WATCHDOG = 0.5          # the controller's watchdog_timeout (its default)
ORDERS = [
    ('mcap_recorder', 'adaptive_controller', 'reference_generator', 'plant_simulator'),
    ('plant_simulator', 'reference_generator', 'adaptive_controller', 'mcap_recorder'),
    ('adaptive_controller', 'plant_simulator', 'mcap_recorder', 'reference_generator'),
]


def recipe(node, config, output):
    """Return the README's line for ``node``, with the executable this environment installed."""
    args = [os.path.join(BIN, node), '--ros-args', '--params-file', config]
    return args + (['-p', f'output:={output}'] if node == 'mcap_recorder' else [])


@pytest.mark.parametrize('order', ORDERS, ids=['recorder first', 'simulator first', 'mixed'])
def test_the_readme_recipe_records_every_sample_in_any_start_order(tmp_path, order):
    with open(f'{CONFIG}/one_link.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    tree['/**']['ros__parameters']['duration'] = DURATION    # a short run of the same file
    config = tmp_path / 'one_link.yaml'
    config.write_text(yaml.safe_dump(tree, sort_keys=False))
    output = tmp_path / 'run.mcap'
    env = ros_env(new_domain_id())
    procs = {}
    try:
        for node in order:
            procs[node] = subprocess.Popen(recipe(node, str(config), str(output)), env=env,
                                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                           stdin=subprocess.DEVNULL)
            time.sleep(0.5)                  # a person starting the next shell
        out = procs['plant_simulator'].communicate(timeout=120)[0].decode()
        assert procs['plant_simulator'].returncode == 0, out
        # the others run on, as in four shells, past the controller's watchdog_timeout
        time.sleep(WATCHDOG + 1.5)
    finally:
        for node, proc in procs.items():
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        logs = {node: proc.communicate(timeout=30)[0].decode() for node, proc in procs.items()}
    assert all(p.returncode == 0 for p in procs.values()), logs
    # the run's end is not a fault: the watchdog says so at INFO, nobody logs an error
    assert all('[ERROR]' not in log and 'Traceback' not in log for log in logs.values()), logs
    assert "joint_states ended after the run's duration (0.2 s)" in logs['adaptive_controller']
    samples = set(range(0, int(round(DURATION * 1e4)) + 1))
    stamps = {topic: set() for topic in T.RUN_TOPICS}
    counts = dict.fromkeys(T.RUN_TOPICS, 0)
    for topic, _, msg in read_messages(str(output)):
        counts[topic] += 1
        if hasattr(msg, 'header'):
            stamps[topic].add(stamp_ns(msg.header.stamp) // 100_000)
    for topic, seen in stamps.items():
        if topic != T.FORWARD_COMMANDS:
            assert samples <= seen, (topic, sorted(samples - seen)[:5])
    # the forward command has no stamp: one per sample at least, and no more than the
    # controller published (after the run it repeats the zero effort, while both stop)
    published = json.loads(re.search(r'^published counts: (\{.*\})$',
                                     logs['adaptive_controller'], re.M).group(1))
    assert len(samples) <= counts[T.FORWARD_COMMANDS] <= published[T.FORWARD_COMMANDS]
    metadata = read_metadata(str(output))[CONFIG_METADATA]
    assert metadata['config_path'] == str(config)
    assert yaml.safe_load(metadata['config']) == tree
