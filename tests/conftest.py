import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config')
sys.path.insert(0, ROOT)

from adaptive_ros.tools.discovery import discovery_env  # noqa: E402 (the path above)

# loopback discovery and the quick first announcements, in this process (Fast DDS reads the
# profile at its first participant) and in every process a test starts
discovery_env(os.environ)


@pytest.fixture
def config_path():
    return lambda name: os.path.join(CONFIG, f'{name}.yaml')


#: Every test module's tier (README, Tests): ``core`` imports no ROS and starts nothing,
#: ``ros`` runs rclpy in this process, ``processes`` starts other processes (nodes, colcon,
#: node.js). ``pytest -m core`` runs the core alone; a new module must be listed here.
TIERS = {
    'core': ('test_adaptive_law', 'test_batch', 'test_bench', 'test_config', 'test_drift',
             'test_examples', 'test_fast_paths', 'test_general_law', 'test_linters',
             'test_lyapunov', 'test_mujoco', 'test_recording_offline', 'test_references',
             'test_robot_rates', 'test_standby',
             'test_structures', 'test_supervisor', 'test_two_link'),
    'ros': ('test_cdr', 'test_controller_inputs', 'test_lock_step_protocol',
            'test_readme_claims', 'test_real_time_inputs', 'test_reference_start',
            'test_sections',
            'test_two_joint_node'),
    'processes': ('test_bad_input', 'test_campaign', 'test_extension', 'test_faults',
                  'test_foxglove', 'test_lifecycle', 'test_wall_clock',
                  'test_live_parameters', 'test_namespaces', 'test_node_cli', 'test_nodes',
                  'test_recipe', 'test_recording_ros', 'test_robot_driver', 'test_stress',
                  'test_tune'),
}
TIER_OF = {module: tier for tier, modules in TIERS.items() for module in modules}


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.module.__name__.rsplit('.', 1)[-1]
        if module not in TIER_OF:
            raise pytest.UsageError(f'{module} has no tier: add it to TIERS in tests/conftest.py')
        item.add_marker(getattr(pytest.mark, TIER_OF[module]))
