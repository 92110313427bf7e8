"""
Recordings open in Foxglove: every message decodes with Foxglove's own parser.

The offline runner's file of every example here; the recorded runs in test_nodes.py and
test_recording_ros.py go through the same check.
"""

import pytest

from adaptive_ros import topics as T
from adaptive_ros.tools import sim
from conftest import CONFIG
from foxglove_check import assert_foxglove_decodes_everything

EXAMPLES = ('van_der_pol', 'one_link', 'flexible_joint', 'flexible_joint_paper')


@pytest.mark.parametrize('name', EXAMPLES)
def test_every_message_of_an_offline_run_decodes_in_foxglove(name, tmp_path):
    args = [f'{CONFIG}/{name}.yaml', '--output', str(tmp_path), '--duration', '0.02']
    assert sim.main(args) == 0
    out = assert_foxglove_decodes_everything(tmp_path / 'run.mcap', T.RUN_TOPICS)
    joint_states = out['sample'][T.JOINT_STATES]
    assert joint_states['header']['stamp'] == {'sec': 0, 'nanosec': 0}
    assert joint_states['name'][0] in ('oscillator', 'link')
    for topic, metadata in out['metadata'].items():
        assert metadata['topic_type_hash'].startswith('RIHS01_'), topic
