"""
What every command of the package shares: bad input answered with one line and exit code 2.

Each tool parses with :class:`Parser` and checks its paths and numbers with the ``type=``
helpers below (the checks of :mod:`adaptive_ros.inputs`) before doing any work: a bad argument
prints one line naming the argument, what was expected and what was received, and exits 2.
"""

from __future__ import annotations

import argparse
import os
import sys

from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import number


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block), exit code 2."""

    def error(self, message: str):
        self.exit(2, f'{self.prog}: {message}\n')

    def add_namespace(self, text: str = "the nodes' namespace, for a recording of a "
                      'namespaced run') -> None:
        """Add ``--namespace NS`` ('/robot1'; the root if not given)."""
        self.add_argument('--namespace', default='', metavar='NS', help=text)

    def add_cluster(self) -> None:
        """Add ``--scheduler ADDRESS`` (a Dask scheduler) and ``--workers N`` (local)."""
        self.add_argument('--scheduler', default=os.environ.get('DASK_SCHEDULER_ADDRESS'),
                          help='Dask scheduler (tcp://HOST:PORT; DASK_SCHEDULER_ADDRESS if not '
                               'given); local processes if neither')
        self.add_argument('--workers', type=integer_in('--workers', 1, 1024),
                          default=os.cpu_count() or 1,
                          help='local worker processes (default: one per core)')

    def fail(self, exc: Exception) -> int:
        """Print ``exc`` as the command's one error line; returns 2 (for ``return``)."""
        print(f'{self.prog}: {exc}', file=sys.stderr)
        return 2


def _checked(argument: str, check):
    """Return an argparse ``type`` that runs ``check(text)`` and turns BadInput into its line."""
    def convert(text: str):
        try:
            return check(text)
        except BadInput as exc:
            raise argparse.ArgumentTypeError(f'expected {exc.expected}, received '
                                             f'{exc.received!r}') from None
    convert.__name__ = argument       # argparse names the type in its message
    return convert


def nonnegative(argument: str):
    return _checked(argument, lambda text: number(text, 0.0))


def positive(argument: str):
    return _checked(argument, lambda text: number(text, 0.0, strict=True))


def integer_in(argument: str, low: int, high: int):
    def check(text):
        try:
            value = int(text)
        except ValueError:
            raise BadInput(argument, f'an integer {low}-{high}', text) from None
        if not low <= value <= high:
            raise BadInput(argument, f'an integer {low}-{high}', text)
        return value
    return _checked(argument, check)


def as_type(argument: str, check, **kw):
    """``check`` (a path check of adaptive_ros.inputs) as an argparse ``type``."""
    return _checked(argument, lambda text: check(text, argument, **kw))
