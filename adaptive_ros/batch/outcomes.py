"""
Each trial's outcome: tracked, saturated or lost, by bounds its file states.

A campaign file (and the campaign of a tune file or of a comparison's row) may state::

    outcomes:
      lost_error: 0.05         # rad: a largest position error beyond it is a lost plant (0.05)
      saturated_for: 0.0       # s: an effort at its limit for longer at a stretch (0.0)
      saturated_share: 0.0     # of the samples: an effort at its limit on more of them (0.0)

A trial is

- **lost** when its state left the finite numbers (diverged), its supervisor latched a fault
  (it commands zero from then on: the arm falls), or its largest position error exceeds
  ``lost_error``;
- **saturated** when it is not lost and an effort stood at the controller's limit (the clamp
  of ``effort_limit``, an arm's description's limits: the samples the clamp changed) for
  longer than ``saturated_for`` seconds at a stretch, or on more than ``saturated_share`` of
  its samples; with both at 0, one sample at the limit is enough;
- **tracked** otherwise.

Tails are over every trial (:func:`tail`): a lost trial counts as its error, and as an
infinite one where it has none to count (diverged or faulted), never dropped.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from adaptive_ros.core.matrices import ConfigurationError

OUTCOMES = ('tracked', 'saturated', 'lost')
KEYS = ('lost_error', 'saturated_for', 'saturated_share')


@dataclass(frozen=True)
class OutcomeSpec:
    """The bounds of :data:`OUTCOMES` (the module docstring): rad, s, a share of samples."""

    lost_error: float = 0.05
    saturated_for: float = 0.0
    saturated_share: float = 0.0


def load_outcomes(tree, where: str = 'campaign.outcomes') -> OutcomeSpec:
    """Return the ``outcomes`` mapping of a file as an OutcomeSpec; ConfigurationError if bad."""
    if tree is None:
        return OutcomeSpec()
    if not isinstance(tree, dict) or set(tree) - set(KEYS):
        raise ConfigurationError(where, f'a mapping of {list(KEYS)}', tree)
    values = {}
    for key in KEYS:
        value = tree.get(key, getattr(OutcomeSpec, key))
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) \
                or value < 0.0 or (key == 'saturated_share' and value > 1.0) \
                or (key == 'lost_error' and value == 0.0):
            bounds = {'lost_error': 'a number > 0 (rad; .inf: no bound)',
                      'saturated_for': 'a number >= 0 (s)',
                      'saturated_share': 'a share of the samples, 0-1'}[key]
            raise ConfigurationError(f'{where}.{key}', bounds, value)
        values[key] = float(value)
    return OutcomeSpec(**values)


def classify(spec: OutcomeSpec, columns: dict, dt: float) -> np.ndarray:
    """
    Return each trial's outcome (N,) as strings of :data:`OUTCOMES`.

    ``columns``: a campaign's trial columns (:func:`adaptive_ros.batch.campaign.figures`),
    ``max_error``, ``failed``, ``saturated_samples``, ``longest_saturated_samples`` and
    ``samples``, (N,) each; ``dt``: the sample period, s (a scalar or (N,)).
    """
    err = np.asarray(columns['max_error'], dtype=float)
    lost = np.asarray(columns['failed'], dtype=bool) | ~np.isfinite(err)
    with np.errstate(invalid='ignore'):
        lost |= err > spec.lost_error
    at_limit = np.asarray(columns['saturated_samples'], dtype=float)
    longest = np.asarray(columns['longest_saturated_samples'], dtype=float)
    samples = np.maximum(np.asarray(columns['samples'], dtype=float), 1.0)
    saturated = (longest * dt > spec.saturated_for) | (at_limit / samples > spec.saturated_share)
    out = np.full(len(err), 'tracked', dtype=object)
    out[saturated] = 'saturated'
    out[lost] = 'lost'
    return out


def counts(outcome) -> dict:
    """Return {outcome: trials} for each of :data:`OUTCOMES`, and each one's share."""
    outcome = np.asarray(outcome, dtype=object)
    n = max(len(outcome), 1)
    found = {o: int(np.count_nonzero(outcome == o)) for o in OUTCOMES}
    return {**found, **{f'{o}_share': found[o] / n for o in OUTCOMES}}


def columns(rows: list[dict], keys=None) -> dict:
    """Return trial rows ({key: value} each) as columns {key: [values]}, of ``keys`` or all."""
    if keys is None:
        keys = rows[0] if rows else ('outcome',)
    return {k: [r[k] for r in rows] for k in keys}


def all_plant_errors(columns: dict) -> np.ndarray:
    """Each trial's largest error (N,), +inf where it has none to count (diverged, faulted)."""
    err = np.array(columns['max_error'], dtype=float)
    err[np.asarray(columns['failed'], dtype=bool) | ~np.isfinite(err)] = np.inf
    return err


def tail(err: np.ndarray) -> dict:
    """
    Return p50, p95, p99, the worst and CVaR 95 % (the mean of the worst 5 %) of ``err``.

    Over every value given (:func:`all_plant_errors`: lost plants included, +inf where they
    have no error to count); the percentiles by NumPy's linear interpolation. {} if empty.
    """
    err = np.sort(np.asarray(err, dtype=float))
    if not len(err):
        return {}
    worst = err[len(err) - max(1, int(math.ceil(0.05 * len(err)))):]
    out = {f'p{q}': percentile(err, q) for q in (50, 95, 99)}
    return {**out, 'max': float(err[-1]), 'cvar95': float(worst.mean())}


def percentile(err: np.ndarray, q: float) -> float:
    """
    Return NumPy's linear ``q`` percentile of ``err`` (sorted), +inf where it reaches one.

    NumPy interpolates an infinite neighbour to NaN; a percentile between a finite value and
    +inf is +inf here, one that falls on a finite value exactly is that value.
    """
    h = (len(err) - 1) * q / 100.0
    lo = int(math.floor(h))
    hi = min(lo + 1, len(err) - 1)
    if math.isfinite(err[hi]):
        with np.errstate(invalid='ignore'):
            return float(np.percentile(err, q))
    return float(err[lo]) if h == lo else math.inf
