"""
The checks a ROS 2 Python package carries: ament_flake8 and ament_pep257, clean.

ament_flake8 reads its configuration from setup.cfg's [flake8] section (ament's own
settings, with this package's modules named first-party); ament_pep257 runs with its ament
convention. Each test reports every finding it makes.
"""

import contextlib
import io
import os

from ament_flake8.main import main_with_errors as flake8_main
from ament_pep257.main import main as pep257_main
import pytest

from conftest import ROOT

PATHS = [os.path.join(ROOT, p) for p in ('adaptive_ros', 'tests', 'setup.py')]
#: Foxglove's npm packages (tests/foxglove/node_modules) are not this package's code.
EXCLUDE = ['--exclude', os.path.join(ROOT, 'tests', 'foxglove')]


@pytest.mark.linter
def test_flake8():
    # flake8 writes its report to sys.stdout.buffer: left to pytest's capture
    rc, errors = flake8_main(argv=['--config', os.path.join(ROOT, 'setup.cfg'), *PATHS, *EXCLUDE])
    assert rc == 0, f'{len(errors)} flake8 findings:\n' + '\n'.join(errors)


@pytest.mark.linter
def test_pep257():
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        rc = pep257_main(argv=[*PATHS, *EXCLUDE])
    findings = [line for line in out.getvalue().splitlines() if not line.startswith('checking')]
    assert rc == 0, f'{len(findings)} pep257 findings:\n' + '\n'.join(findings)
