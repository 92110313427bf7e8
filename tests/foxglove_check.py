"""Read an MCAP file with Foxglove's own TypeScript packages (tests/foxglove, npm ci'd by make)."""

import json
import os
import shutil
import subprocess

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'foxglove')


def foxglove_decode(path) -> dict:
    """Return what Foxglove's parser makes of every message of ``path`` (foxglove/check.mjs)."""
    node = shutil.which('node')
    assert node, 'node is not on PATH (make test needs Node.js for the Foxglove check)'
    assert os.path.isdir(os.path.join(HERE, 'node_modules')), \
        'tests/foxglove/node_modules is missing: run make test (it runs npm ci there)'
    done = subprocess.run([node, os.path.join(HERE, 'check.mjs'), str(path)],
                          capture_output=True, text=True, timeout=300)
    assert done.stdout, done.stderr
    return json.loads(done.stdout)


def assert_foxglove_decodes_everything(path, topics=None) -> dict:
    """Every message decodes, and the counts equal the file's Statistics record."""
    out = foxglove_decode(path)
    assert out['errors'] == {}
    assert out['decoded'] == out['statistics']
    if topics is not None:
        assert set(out['decoded']) == set(topics)
    assert all(n > 0 for n in out['decoded'].values())
    return out
