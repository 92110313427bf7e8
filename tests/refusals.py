"""
Many refusals in one process: each executable's ``main`` called as its console script is.

A process per bad input costs half a second of start-up (Python, rclpy, the package) for a
refusal that takes milliseconds. This runs a list of rows in one process instead, each with
the argv, working directory and output (file descriptors 1 and 2, so rcl's own logging too)
of its own, and writes each row's exit code and output. tests/test_bad_input.py also runs
each executable once as a process of its own, so the entry points themselves are tested.

    python tests/refusals.py ROWS.json RESULTS.json

ROWS.json: [{"entry": "adaptive_ros.tools.sim:main", "argv": [...], "cwd": "..."}, ...];
argv without the program's name. A node's ``main`` is given its name in front, as
``sys.argv`` has it.
"""

import ctypes
import importlib
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))


def call(entry: str, argv: list, cwd: str) -> tuple[int, str]:
    """Return the exit code and the output of ``entry(argv)`` run in ``cwd``."""
    module, _, function = entry.partition(':')
    main = getattr(importlib.import_module(module), function)
    if module.startswith('adaptive_ros.nodes.'):
        argv = [module.rsplit('.', 1)[1], *argv]
    libc = ctypes.CDLL(None)
    with tempfile.TemporaryFile() as out:
        sys.stdout.flush()
        sys.stderr.flush()
        saved = os.dup(1), os.dup(2)
        os.dup2(out.fileno(), 1)
        os.dup2(out.fileno(), 2)
        here = os.getcwd()
        os.chdir(cwd)
        try:
            code = main(argv)
        except SystemExit as exc:            # argparse's own errors
            code = exc.code
        finally:
            os.chdir(here)
            sys.stdout.flush()
            sys.stderr.flush()
            libc.fflush(None)                # rcutils' stream
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
        out.seek(0)
        return (code if isinstance(code, int) else 1), out.read().decode(errors='replace')


def main(rows_path: str, results_path: str) -> int:
    with open(rows_path, encoding='utf-8') as fh:
        rows = json.load(fh)
    results = [dict(zip(('code', 'output'), call(r['entry'], r['argv'], r['cwd'])))
               for r in rows]
    with open(results_path, 'w', encoding='utf-8') as fh:
        json.dump(results, fh)
    return 0


if __name__ == '__main__':
    sys.exit(main(*sys.argv[1:]))
