"""
Every shipped set of tuned gains is what its tune file's command gives.

Each robot-rate configuration names the command that found its gains: ``adaptive-ros-tune
config/tuning/<name>.yaml --output DIR --apply config/<name>.yaml``. Run again on a copy of
the configuration, that command must write the very numbers the shipped file holds (a tune
file starts from its own ``start``, and the same seed gives the same study). A search takes
half a minute to six minutes here, so these are not in ``make test``: run them with
``.venv/bin/python -m pytest -m slow tests`` after a change to the laws, the plants, the
batch or a tune file, and before a release.
"""

import os
import shutil

import pytest
import yaml

from adaptive_ros.tools import tune as cli
from conftest import CONFIG

TUNE_FILES = sorted(f[:-5] for f in os.listdir(os.path.join(CONFIG, 'tuning'))
                    if f.endswith('.yaml'))
#: tune files whose configuration still holds their start (their headers say so): the
#: baselines not tuned yet (doc/baselines.md), and a search whose winner the tuner did not
#: apply because it is not certified (doc/certification.md)
NOT_RUN = [n for n in TUNE_FILES if any(mark in open(
    os.path.join(CONFIG, 'tuning', f'{n}.yaml'), encoding='utf-8').read()
    for mark in ('# Not run yet', '# Not applied'))]
TUNED = [n for n in TUNE_FILES if n not in NOT_RUN]


@pytest.mark.slow
@pytest.mark.timeout(3600)      # a baseline's tune takes up to some 22 minutes (doc/baselines.md)
@pytest.mark.parametrize('name', TUNED)
def test_the_tune_file_gives_the_shipped_gains(tmp_path, name):
    shipped = os.path.join(CONFIG, f'{name}.yaml')
    copy = tmp_path / f'{name}.yaml'
    shutil.copy(shipped, copy)
    tune = os.path.join(CONFIG, 'tuning', f'{name}.yaml')
    assert cli.main([tune, '--output', str(tmp_path / 'out'), '--apply', str(copy)]) == 0
    assert copy.read_text() == open(shipped, encoding='utf-8').read()
    # and the tune file's header names that command
    header = open(tune, encoding='utf-8').read()
    assert f'adaptive-ros-tune config/tuning/{name}.yaml' in header
    assert f'--apply config/{name}.yaml' in header
    assert yaml.safe_load(header)['experiment'] == f'../{name}.yaml'
