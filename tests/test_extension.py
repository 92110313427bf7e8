"""
A structure of the user's own, named 'module:Class' in the experiment file.

Outside the package, it runs in the offline runner and in the nodes; anything but a
Structure is refused.
"""

import numpy as np
import yaml

from adaptive_ros.config import load_experiment
from adaptive_ros.recording.run_file import read_trajectory
from adaptive_ros.tools import sim
from adaptive_ros.tools.experiment import run_experiment
from conftest import CONFIG
from ros_helpers import new_domain_id

MODULE = '''
import math
import numpy as np
from adaptive_ros.structures import Structure


class GravityRow(Structure):
    """One-link error structure with the gravity terms only: w_bar = [[cos q, sin q]]."""

    joint_names = command_joints = ('link',)
    reference_signals = ('q_r', 'q_r_dot', 'r')
    n, s, d, p = 2, 2, 1, 2

    def evaluate(self, t, positions, velocities, reference):
        q, qd = positions[0], velocities[0]
        e = np.array([q - reference[0], qd - reference[1]])
        return e, e.copy(), np.array([[math.cos(q), math.sin(q)]])
'''


def user_experiment(tmp_path):
    (tmp_path / 'extension_structures.py').write_text(MODULE)
    with open(f'{CONFIG}/one_link.yaml', encoding='utf-8') as fh:
        tree = yaml.safe_load(fh)
    section = tree['/**/adaptive_controller']['ros__parameters']
    section['structure'] = 'extension_structures:GravityRow'
    section['P1'] = [10.0, 0.05]
    path = tmp_path / 'mine.yaml'
    path.write_text(yaml.safe_dump(tree, sort_keys=False))
    return str(path)


def test_a_user_structure_runs_offline_and_in_the_nodes(tmp_path, monkeypatch):
    config = user_experiment(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv('PYTHONPATH', str(tmp_path))           # for the node processes
    exp = load_experiment(config)
    assert type(exp.build()[2].structure).__name__ == 'GravityRow'
    offline = sim.simulate(config, duration=0.2, output=str(tmp_path / 'offline'))
    assert offline['all_finite'] and offline['max_position_error'] < 0.01
    summary = run_experiment(config, str(tmp_path / 'nodes'), duration=0.2,
                             domain_id=new_domain_id(), plot=False)
    a = read_trajectory(summary['mcap'])
    b = read_trajectory(offline['mcap'])
    assert np.array_equal(a.u, b.u) and np.array_equal(a.adaptive, b.adaptive)
    assert a.state_names == b.state_names and len(a.state_names) == 2 + 1 + 2 + 1
