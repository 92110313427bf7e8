"""
The documentation builds, with every warning an error and no broken internal link.

doc/ is built with Sphinx as rosdoc2 builds a package's doc/ folder (MyST pages, the API
from the docstrings). A warning (an unknown page or reference, a broken toctree, a docstring
Sphinx cannot read) fails the build; the parameter tables are the package's own.
"""

import subprocess
import sys

from adaptive_ros.config import NODE_PARAMETERS
from adaptive_ros.config import RECORDER_PARAMETERS
from conftest import ROOT


def test_the_documentation_builds_without_a_warning(tmp_path):
    done = subprocess.run([sys.executable, '-m', 'sphinx', '-W', '--keep-going', '-n', '-q',
                           '-b', 'html', f'{ROOT}/doc', str(tmp_path / 'html')],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    nodes = (tmp_path / 'html' / 'nodes.html').read_text()
    for node, specs in (*NODE_PARAMETERS.items(), ('mcap_recorder', RECORDER_PARAMETERS)):
        for name in specs:
            assert f'<code class="docutils literal notranslate"><span class="pre">{name}'\
                in nodes, (node, name)
