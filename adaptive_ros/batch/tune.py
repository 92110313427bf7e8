"""
Gain search: each candidate's cost measured on a whole Monte-Carlo set of plants.

A tune file (YAML)::

    experiment: ../one_link.yaml       # relative to the tune file
    campaign:                          # the set every candidate runs on (a campaign, same keys)
      trials: 50
      seed: 2
      duration: 1.0
      draw: {plant_simulator.parameters.m: {uniform: [0.7, 1.3]}}
    search:                            # a log-uniform factor on the file's value, [low, high]
      adaptive_controller.Y: [0.1, 10.0]
      adaptive_controller.Z: [0.1, 10.0]
    cost: {percentile: 95, effort_limit: 150.0}
    sampler: tpe                       # Optuna's TPE, or cmaes (CMA-ES)
    candidates: 40
    seed: 0

The cost of a candidate is the ``percentile`` of the max tracking error over the set; a
candidate with a trial that diverged, latched a fault or needed more than ``effort_limit``
is infeasible and costs 1 + the fraction of trials that broke the specification (above any
error a tracking controller is asked for, in rad).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import os

import numpy as np

from adaptive_ros.batch.campaign import Campaign
from adaptive_ros.batch.campaign import load_campaign
from adaptive_ros.batch.campaign import read_yaml
from adaptive_ros.config import load_experiment
from adaptive_ros.config import NODES
from adaptive_ros.core.matrices import ConfigurationError

SAMPLERS = ('tpe', 'cmaes')
KEYS = {'experiment', 'campaign', 'search', 'cost', 'sampler', 'candidates', 'seed'}


@dataclass(frozen=True)
class Gain:
    """A searched factor on the file's value of ``node.param``, log-uniform in [low, high]."""

    name: str
    node: str
    param: str
    low: float
    high: float


@dataclass
class TuneSpec:
    """A loaded, checked tune file (see the module docstring)."""

    path: str
    campaign: Campaign
    gains: list
    percentile: float
    effort_limit: float
    sampler: str
    candidates: int
    seed: int


def load_tune(path: str) -> TuneSpec:
    """Read and check a tune file; ConfigurationError names what is wrong."""
    tree = read_yaml(path)
    if not isinstance(tree, dict):
        raise ConfigurationError(path, 'a mapping (experiment, campaign, search, ...)',
                                 type(tree).__name__)
    unknown = sorted(set(tree) - KEYS)
    if unknown:
        raise ConfigurationError(f'tune.{unknown[0]}', f'one of {sorted(KEYS)}', unknown[0])
    for key in ('experiment', 'search'):
        if key not in tree:
            raise ConfigurationError(f'tune.{key}', 'a value', None)
    campaign = load_campaign(path, {'experiment': tree['experiment'],
                                    **(tree.get('campaign') or {})})
    exp = load_experiment(campaign.experiment_path)
    gains = []
    for name, bounds in (tree['search'] or {}).items():
        node, _, param = name.partition('.')
        where = f'tune.search.{name}'
        if node not in NODES or param not in exp.nodes[node]:
            raise ConfigurationError(where, "'node.parameter' the experiment sets", name)
        base = exp.nodes[node][param]
        if not (isinstance(base, float) or (isinstance(base, list) and base
                                            and all(isinstance(v, float) for v in base))):
            raise ConfigurationError(where, 'a gain the experiment sets (numbers to scale)',
                                     base)
        if not (isinstance(bounds, list) and len(bounds) == 2
                and all(isinstance(b, (int, float)) and math.isfinite(b) for b in bounds)
                and 0.0 < bounds[0] < bounds[1]):
            raise ConfigurationError(where, '[low, high] with 0 < low < high', bounds)
        gains.append(Gain(name, node, param, float(bounds[0]), float(bounds[1])))
    if not gains:
        raise ConfigurationError('tune.search', 'at least one gain', tree['search'])
    cost = tree.get('cost') or {}
    if set(cost) - {'percentile', 'effort_limit'}:
        raise ConfigurationError('tune.cost', "'percentile' and 'effort_limit'", cost)
    pct = cost.get('percentile', 95)
    if not isinstance(pct, (int, float)) or not 0 <= pct <= 100:
        raise ConfigurationError('tune.cost.percentile', 'a number 0-100', pct)
    limit = cost.get('effort_limit', math.inf)
    if not isinstance(limit, (int, float)) or not limit > 0:
        raise ConfigurationError('tune.cost.effort_limit', 'a number > 0', limit)
    sampler = tree.get('sampler', 'tpe')
    if sampler not in SAMPLERS:
        raise ConfigurationError('tune.sampler', f'one of {list(SAMPLERS)}', sampler)
    candidates, seed = tree.get('candidates', 30), tree.get('seed', 0)
    for key, value, minimum in (('candidates', candidates, 1), ('seed', seed, 0)):
        if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
            raise ConfigurationError(f'tune.{key}', f'an integer >= {minimum}', value)
    return TuneSpec(os.path.abspath(path), campaign, gains, float(pct), float(limit), sampler,
                    candidates, seed)


def settings(spec: TuneSpec) -> dict:
    """Return what the set fixes for every trial: its one-value grids (a sample period)."""
    out: dict = {}
    for q in spec.campaign.quantities:
        if len(q.grid) == 1:
            value = list(q.grid[0]) if isinstance(q.grid[0], tuple) else q.grid[0]
            for node in (NODES if q.node == '/**' else (q.node,)):
                out.setdefault(node, {})[q.param] = value
    return out


def candidate(spec: TuneSpec, factors: dict) -> dict:
    """Return {node: {parameter: value}}: the file's gains times ``factors`` ({name: f})."""
    exp = load_experiment(spec.campaign.experiment_path)
    out: dict = {}
    for g in spec.gains:
        base, f = exp.nodes[g.node][g.param], float(factors[g.name])
        out.setdefault(g.node, {})[g.param] = ([v * f for v in base] if isinstance(base, list)
                                               else base * f)
    return out


def cost(spec: TuneSpec, columns: dict) -> tuple[float, dict]:
    """Return the cost of a candidate from its set's columns, and the figures behind it."""
    err = np.asarray(columns['max_error'], dtype=float)
    effort = np.asarray(columns['max_effort'], dtype=float)
    broke = np.asarray(columns['failed'], dtype=bool) | ~(effort <= spec.effort_limit)
    figures = {'failed': int(np.count_nonzero(columns['failed'])),
               'over_effort_limit': int(np.count_nonzero(~(effort <= spec.effort_limit))),
               'max_effort': float(np.nanmax(effort))}
    if broke.any():
        return 1.0 + float(broke.mean()), figures
    value = float(np.percentile(err, spec.percentile))
    figures[f'p{spec.percentile:g}_max_error'] = value
    return value, figures
