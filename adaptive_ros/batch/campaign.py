"""
Campaigns: a base experiment, quantities drawn or swept per trial, run in chunks.

A campaign file (YAML)::

    experiment: one_link.yaml          # relative to the campaign file
    trials: 1000                       # per grid point (100 if not set)
    seed: 1                            # (0)
    chunk: 250                         # trials per chunk, what one worker holds at a time (250)
    duration: 2.0                      # (the experiment's own)
    worst: 3                           # trials re-run alone into MCAP, tools.campaign (3)
    draw:                              # node.parameter (flat names, as the file's sections)
      plant_simulator.parameters.m: {uniform: [0.8, 1.2]}
      plant_simulator.noise.position_std: {log_uniform: [1.0e-6, 1.0e-4]}
      adaptive_controller.Y: {scale: {normal: [1.0, 0.1]}}     # a factor on the file's value
    grid:                              # every combination, each with ``trials`` trials
      sample_period_ns: [100000, 200000]
    outcomes: {lost_error: 0.05, saturated_for: 0.0, saturated_share: 0.0}   # the defaults

Draws are made up front from ``seed``, in the file's order, so the same file gives the same
trials wherever the chunks run. Every grid point gets the same ``trials`` draws (common
random numbers: grid points, say ``adaptive_controller.start_frozen: [false, true]``, are
compared on the same plants). ``sample_period_ns`` is set on every node; trials of
different periods run in separate batches. Each trial is tracked, saturated or lost by the
bounds of ``outcomes`` (:mod:`adaptive_ros.batch.outcomes`).
"""

from __future__ import annotations

from dataclasses import dataclass
import itertools
import math
import os
import tempfile

import numpy as np
import yaml

from adaptive_ros.batch.loop import build_trials
from adaptive_ros.batch.loop import run_batch
from adaptive_ros.batch.outcomes import classify
from adaptive_ros.batch.outcomes import load_outcomes
from adaptive_ros.batch.outcomes import OutcomeSpec
from adaptive_ros.config import load_experiment
from adaptive_ros.config import NODES
from adaptive_ros.core.matrices import ConfigurationError

DISTRIBUTIONS = ('uniform', 'normal', 'log_uniform')
KEYS = {'experiment', 'trials', 'seed', 'chunk', 'duration', 'worst', 'draw', 'grid',
        'outcomes'}
SPD_GAINS = ('R', 'Y', 'Z', 'P1', 'P2')


@dataclass(frozen=True)
class Quantity:
    """One drawn or swept quantity: ``name`` 'node.parameter' (or 'sample_period_ns')."""

    name: str
    node: str
    param: str
    scale: bool = False                  # a factor on the file's value
    distribution: str = ''
    args: tuple = ()
    grid: tuple = ()


@dataclass
class Campaign:
    """A loaded, checked campaign file (see the module docstring)."""

    path: str
    experiment_path: str
    experiment_text: str
    trials: int
    seed: int
    chunk: int
    duration: float
    worst: int
    quantities: list
    outcomes: OutcomeSpec = OutcomeSpec()

    @property
    def total(self) -> int:
        points = 1
        for q in self.quantities:
            points *= len(q.grid) if q.grid else 1
        return self.trials * points


def _quantity(name: str, spec, grid=None) -> Quantity:
    where = f'campaign.{"grid" if grid is not None else "draw"}.{name}'
    if name == 'sample_period_ns':
        node, param = '/**', 'sample_period_ns'
    else:
        node, _, param = name.partition('.')
        if node not in NODES or not param:
            raise ConfigurationError(where, f"'node.parameter' with a node of {list(NODES)}",
                                     name)
    if grid is not None:
        if not isinstance(grid, list) or not grid:
            raise ConfigurationError(where, 'a non-empty list of values', grid)
        return Quantity(name, node, param, grid=tuple(
            tuple(v) if isinstance(v, list) else v for v in grid))
    scale = False
    if isinstance(spec, dict) and set(spec) == {'scale'}:
        scale, spec = True, spec['scale']
    if not (isinstance(spec, dict) and len(spec) == 1 and next(iter(spec)) in DISTRIBUTIONS):
        raise ConfigurationError(where, f'one of {list(DISTRIBUTIONS)} (optionally under '
                                 "'scale'), e.g. {uniform: [0.8, 1.2]}", spec)
    dist, args = next(iter(spec.items()))
    if not (isinstance(args, list) and len(args) == 2
            and all(isinstance(a, (int, float)) and math.isfinite(a) for a in args)):
        raise ConfigurationError(where, 'two finite numbers', args)
    low, high = float(args[0]), float(args[1])
    if dist in ('uniform', 'log_uniform') and not low < high:
        raise ConfigurationError(where, 'low < high', args)
    if dist == 'log_uniform' and low <= 0.0:
        raise ConfigurationError(where, 'positive bounds for log_uniform', args)
    if dist == 'normal' and high < 0.0:
        raise ConfigurationError(where, 'a standard deviation >= 0', args)
    return Quantity(name, node, param, scale, dist, (low, high))


def read_yaml(path: str):
    """Return the YAML tree of ``path``; ConfigurationError if it is not well-formed."""
    try:
        with open(path, encoding='utf-8') as fh:
            return yaml.safe_load(fh)
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ConfigurationError(path, 'a well-formed YAML file',
                                 str(exc).splitlines()[0]) from None


def check_keys(tree, path: str, kind: str, keys: set, required: tuple) -> None:
    """Raise ConfigurationError unless ``tree`` maps only ``keys`` and has ``required``."""
    if not isinstance(tree, dict):
        raise ConfigurationError(path, f'a mapping of {sorted(keys)}', type(tree).__name__)
    unknown = sorted(set(tree) - keys)
    if unknown:
        raise ConfigurationError(f'{kind}.{unknown[0]}', f'one of {sorted(keys)}', unknown[0])
    for key in required:
        if key not in tree:
            raise ConfigurationError(f'{kind}.{key}', 'a value', None)


def load_campaign(path: str, tree: dict | None = None) -> Campaign:
    """
    Read and check a campaign file; ConfigurationError names what is wrong.

    ``tree``: the campaign's mapping when it is part of another file at ``path`` (a tuner's).
    """
    if tree is None:
        tree = read_yaml(path)
    check_keys(tree, path, 'campaign', KEYS, ('experiment',))
    exp_path = os.path.join(os.path.dirname(os.path.abspath(path)), str(tree['experiment']))
    exp = load_experiment(exp_path)           # checked here, once, with its own messages

    def integer(key, default, minimum):
        value = tree.get(key, default)
        if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
            raise ConfigurationError(f'campaign.{key}', f'an integer >= {minimum}', value)
        return value

    duration = tree.get('duration', exp.duration)
    if not isinstance(duration, (int, float)) or not math.isfinite(duration) or duration <= 0:
        raise ConfigurationError('campaign.duration', 'a finite number > 0', duration)
    quantities = [_quantity(k, v) for k, v in (tree.get('draw') or {}).items()]
    quantities += [_quantity(k, None, v) for k, v in (tree.get('grid') or {}).items()]
    names = [q.name for q in quantities]
    if len(set(names)) != len(names):
        raise ConfigurationError('campaign.grid', 'quantities not also drawn', names)
    trials = integer('trials', 100, 1)
    if trials > 1 and all(q.grid for q in quantities):
        # every trial would be the same plant: a set of one, counted `trials` times
        raise ConfigurationError('campaign.trials', '1, or a draw that makes the trials '
                                 'differ', f'{trials} trials and nothing drawn')
    with open(exp_path, encoding='utf-8') as fh:
        text = fh.read()
    campaign = Campaign(os.path.abspath(path), exp_path, text, trials,
                        integer('seed', 0, 0), integer('chunk', 250, 1), float(duration),
                        integer('worst', 3, 0), quantities, load_outcomes(tree.get('outcomes')))
    values = draw(campaign)                  # the first trial is built as a check
    for q in quantities:                     # a positive factor keeps an SPD gain SPD
        if q.scale and q.param in SPD_GAINS and not (values[q.name] > 0.0).all():
            raise ConfigurationError(f'campaign.draw.{q.name}', f'factors > 0 (that keep '
                                     f'{q.param} positive definite)',
                                     f'{float(values[q.name].min()):.4g} among the draws')
    build_trials(exp, [overrides(campaign, exp, values, 0)])
    return campaign


def draw(campaign: Campaign) -> dict:
    """Return {quantity name: values (total,)} of every trial, in trial order, from the seed."""
    rng = np.random.default_rng(campaign.seed)
    grids = [q for q in campaign.quantities if q.grid]
    points = list(itertools.product(*(q.grid for q in grids))) or [()]
    n = campaign.trials
    values = {}
    for q in campaign.quantities:
        if q.grid:
            continue
        low, high = q.args
        if q.distribution == 'uniform':
            drawn = rng.uniform(low, high, n)
        elif q.distribution == 'normal':
            drawn = rng.normal(low, high, n)
        else:
            drawn = np.exp(rng.uniform(math.log(low), math.log(high), n))
        values[q.name] = np.tile(drawn, len(points))       # the same plants at every point
    for j, q in enumerate(grids):
        column = [point[j] for point in points for _ in range(n)]
        if isinstance(column[0], tuple):         # lists stay one value each (not a 2-D array)
            values[q.name] = np.empty(len(column), dtype=object)
            values[q.name][:] = column
        else:
            values[q.name] = np.array(column)
    return values


def overrides(campaign: Campaign, exp, values: dict, i: int) -> dict:
    """Return what trial i sets instead of the file, {node: {parameter: value}}."""
    out: dict = {}
    for q in campaign.quantities:
        v = values[q.name][i]
        nodes = NODES if q.node == '/**' else (q.node,)
        for node in nodes:
            params = exp.nodes[node]
            if q.param not in params:
                raise ConfigurationError(f'campaign.{q.name}',
                                         f'a parameter of {node} in the experiment', q.param)
            base = params[q.param]
            if q.scale:
                if isinstance(base, list):
                    v_node = [b * float(v) for b in base]
                elif isinstance(base, float):
                    v_node = base * float(v)
                else:
                    raise ConfigurationError(f'campaign.{q.name}', 'a number or list of numbers '
                                             'set in the experiment (to scale)', base)
            elif isinstance(v, tuple):
                v_node = list(v)
            elif isinstance(base, bool):
                v_node = bool(v)
            elif isinstance(base, int):
                v_node = int(round(float(v)))
            else:
                v_node = float(v)
            out.setdefault(node, {})[q.param] = v_node
    return out


def figures(result, error_joints, integral_states: int = 0) -> dict:
    """
    Return the per-trial outcome columns of one batch result.

    ``error_joints``: the joints whose position errors are x's first states after the
    ``integral_states`` (the controller's sigma, in front), in that order (the structure's
    error_joints). ``max_error`` and ``final_error`` are the largest over them;
    ``max_error.<joint>`` and ``final_error.<joint>`` each one's.
    """
    n = result.max_abs_x.shape[1]
    k, joints = integral_states, tuple(error_joints)
    errors = slice(k, k + len(joints))
    cols = {}
    with np.errstate(all='ignore'):
        cols['max_error'] = result.max_abs_x[:, errors].max(axis=1)
        cols['final_error'] = np.nanmax(result.final_abs_x[:, errors], axis=1)
    if len(joints) > 1:
        for i, joint in enumerate(joints):
            cols[f'max_error.{joint}'] = result.max_abs_x[:, k + i]
            cols[f'final_error.{joint}'] = result.final_abs_x[:, k + i]
    cols['max_effort'] = result.max_abs_u.max(axis=1)
    for i in range(n):
        cols[f'max_abs_x{i}'] = result.max_abs_x[:, i]
        cols[f'final_abs_x{i}'] = result.final_abs_x[:, i]
    for j in range(result.max_abs_u.shape[1]):
        cols[f'max_abs_u{j}'] = result.max_abs_u[:, j]
    cols['saturated_samples'] = result.saturated_samples
    cols['longest_saturated_samples'] = result.longest_saturated_samples
    cols['samples'] = result.samples
    cols['diverged_at_s'] = result.diverged_at_s
    cols['fault_at_s'] = result.fault_at_s
    cols['failed'] = ~np.isnan(result.diverged_at_s) | ~np.isnan(result.fault_at_s)
    return cols


def run_chunk(campaign: Campaign, start: int, stop: int, extra: dict | None = None) -> dict:
    """
    Run trials [start, stop) and return their columns (drawn values, then outcomes).

    Self-contained (the experiment travels as text), so any worker can run it. ``extra``
    ({node: {parameter: value}}) is set on every trial after its draws (a tuner's candidate).
    """
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, os.path.basename(campaign.experiment_path))
        with open(path, 'w', encoding='utf-8') as fh:
            fh.write(campaign.experiment_text)
        exp = load_experiment(path)
    values = draw(campaign)
    over = [overrides(campaign, exp, values, i) for i in range(start, stop)]
    for node, params in (extra or {}).items():
        for o in over:
            o.setdefault(node, {}).update(params)
    trials = build_trials(exp, over)
    periods = [t[3].dt_ns for t in trials]
    columns: dict = {}
    for period in sorted(set(periods)):
        idx = [k for k, p in enumerate(periods) if p == period]
        steps = int(round(campaign.duration * 1e9 / period))
        result = run_batch([trials[k] for k in idx], period, steps)
        controller = trials[idx[0]][2]
        cols = {'trial': np.array([start + k for k in idx]),
                **figures(result, controller.structure.error_joints,
                          controller.integral_states)}
        cols['outcome'] = classify(campaign.outcomes, cols, period * 1e-9)
        for key, value in cols.items():
            columns.setdefault(key, []).append(value)
    merged = {k: np.concatenate(v) for k, v in columns.items()}
    order = np.argsort(merged['trial'], kind='stable')
    out = {q.name: [list(v) if isinstance(v, tuple) else v
                    for v in values[q.name][start:stop]] if values[q.name].dtype == object
           else values[q.name][start:stop] for q in campaign.quantities}
    out.update({k: v[order] for k, v in merged.items()})
    return out


def write_experiment(text: str, over: dict, path: str, header: str) -> None:
    """
    Write the experiment ``text`` with ``over`` ({node: {parameter: value}}) to ``path``.

    The values go into sections of their own after the file's ('/plant_simulator', ...):
    rcl and the loader apply later sections over earlier ones, so the file runs as is with
    ``adaptive-ros-sim`` or ``ros2 run``.
    """
    with open(path, 'w', encoding='utf-8') as fh:
        fh.write(''.join(f'# {line}\n' for line in header.splitlines()))
        fh.write(with_sections(text, over))


def with_sections(text: str, over: dict) -> str:
    """Return the experiment ``text`` with ``over`` in sections of their own after the file's."""
    tree = yaml.safe_load(text)
    for node, params in over.items():
        section: dict = {}
        for key, value in params.items():
            *parents, last = key.split('.')
            target = section
            for part in parents:
                target = target.setdefault(part, {})
            target[last] = value
        if f'/{node}' in tree:
            raise ConfigurationError(f'/{node}', 'a section name the experiment does not use',
                                     f'/{node}')
        tree[f'/{node}'] = {'ros__parameters': section}
    return yaml.safe_dump(tree, sort_keys=False)
