import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config')
sys.path.insert(0, ROOT)


@pytest.fixture
def config_path():
    return lambda name: os.path.join(CONFIG, f'{name}.yaml')
