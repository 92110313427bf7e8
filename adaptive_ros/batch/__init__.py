"""
Many closed loops at once: N trials advanced together as arrays, the trial axis first.

Built on core, models, structures and references (never on nodes): :func:`run_batch` has the
step semantics of :func:`adaptive_ros.loop.run_closed_loop` for every trial.
"""

from adaptive_ros.batch.loop import BatchResult
from adaptive_ros.batch.loop import build_trials
from adaptive_ros.batch.loop import run_batch

__all__ = ['BatchResult', 'build_trials', 'run_batch']
