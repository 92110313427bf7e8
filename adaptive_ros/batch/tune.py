"""
Gain search: each candidate's cost measured on a whole Monte-Carlo set of plants.

A tune file (YAML)::

    experiment: ../one_link.yaml       # relative to the tune file
    campaign:                          # the set every candidate runs on (a campaign, same keys)
      trials: 50
      seed: 2
      duration: 1.0
      draw: {plant_simulator.parameters.m: {uniform: [0.7, 1.3]}}
    start:                             # optional: the gains the search starts from, set
      adaptive_controller.Y: [60.0]    # over the experiment's (its own where not given)
    search:                            # a log-uniform factor on the start's value, [low, high]
      adaptive_controller.Y: [0.1, 10.0]
      adaptive_controller.Z: [0.1, 10.0]
      adaptive_controller.A_c: [0.5, 2.0]   # on A_c: its poles (and K0, if set, with them)
    cost: {percentile: 95, effort_limit: 150.0}   # saturated_samples: 0 besides, optional
    # or, a tail: cost: {objective: cvar95, refuse: [lost, saturated]}  (objective: worst)
    certify: {trials: 1000, seed: 12}  # optional: the winner on fresh plants afterwards
    sampler: tpe                       # Optuna's TPE, or cmaes (CMA-ES)
    candidates: 40
    seed: 0

The cost of a candidate is the ``percentile`` of the max tracking error over the set; a
candidate with a trial that diverged, latched a fault or needed more than ``effort_limit``
is infeasible and costs 1 + the fraction of trials that broke the specification (above any
error a tracking controller is asked for, in rad). ``saturated_samples: k`` makes a trial
with more than k samples at the controller's own effort limits (an arm's: its description's,
joint by joint) break it too. Each candidate's figures also give its set's outcomes
(tracked, saturated, lost: :mod:`adaptive_ros.batch.outcomes`, by the campaign's bounds)
and the CVaR 95 % and worst of the max error over every plant.

``objective`` picks the cost of a feasible candidate: ``percentile`` (the default, of
``percentile``), ``cvar95`` (the mean of the worst 5 % of the plants' max errors) or
``worst`` (the largest); ``refuse`` lists the outcomes that make a candidate infeasible
besides the screens above (``lost``, ``saturated``; none by default). ``certify`` runs the
winner, after the search, on ``trials`` fresh plants of the same envelope drawn from
``seed`` (not the tuning plants' seed) and states what they bound
(:mod:`adaptive_ros.batch.certify`).

With ``start``, the search and its result do not depend on the gains the experiment file
holds: a configuration whose gains came from a tune file names it, and that tune file,
run again, gives those gains (the same seed gives the same study).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import os

import numpy as np

from adaptive_ros.batch.campaign import Campaign
from adaptive_ros.batch.campaign import check_keys
from adaptive_ros.batch.campaign import load_campaign
from adaptive_ros.batch.campaign import read_yaml
from adaptive_ros.batch.certify import CertifySpec
from adaptive_ros.batch.certify import load_certify
from adaptive_ros.batch.outcomes import all_plant_errors
from adaptive_ros.batch.outcomes import counts
from adaptive_ros.batch.outcomes import tail
from adaptive_ros.config import load_experiment
from adaptive_ros.config import NODES
from adaptive_ros.core.matrices import ConfigurationError

SAMPLERS = ('tpe', 'cmaes')
KEYS = {'experiment', 'campaign', 'start', 'search', 'cost', 'sampler', 'candidates', 'seed',
        'certify'}
OBJECTIVES = ('percentile', 'cvar95', 'worst')
COST_KEYS = {'objective', 'percentile', 'effort_limit', 'saturated_samples', 'refuse'}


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
    start: dict                 # {node: {parameter: value}} set over the experiment's
    gains: list
    percentile: float
    effort_limit: float
    saturated_samples: float        # most samples a trial may saturate (inf: no bound)
    sampler: str
    candidates: int
    seed: int
    objective: str = 'percentile'
    refuse: tuple = ()              # outcomes that make a candidate infeasible
    certify: CertifySpec | None = None


def load_tune(path: str) -> TuneSpec:
    """Read and check a tune file; ConfigurationError names what is wrong."""
    tree = read_yaml(path)
    check_keys(tree, path, 'tune', KEYS, ('experiment', 'search'))
    campaign = load_campaign(path, {'experiment': tree['experiment'],
                                    **(tree.get('campaign') or {})})
    start = _start(tree.get('start'), load_experiment(campaign.experiment_path))
    exp = load_experiment(campaign.experiment_path, overrides=start)
    gains = []
    # a searched A_c's poles scale in its form (scaled_poles): the experiment's A_c is Hurwitz,
    # so its chains of integrators hold no cycle (a cycle's eigenvalues are on the unit circle)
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
    if not isinstance(cost, dict) or set(cost) - COST_KEYS:
        raise ConfigurationError('tune.cost', f'a mapping of {sorted(COST_KEYS)}', cost)
    objective = cost.get('objective', 'percentile')
    if objective not in OBJECTIVES:
        raise ConfigurationError('tune.cost.objective', f'one of {list(OBJECTIVES)}', objective)
    refuse = cost.get('refuse', [])
    if not isinstance(refuse, list) or set(refuse) - {'lost', 'saturated'}:
        raise ConfigurationError('tune.cost.refuse', "a list of 'lost', 'saturated'", refuse)
    certify = None if tree.get('certify') is None else load_certify(tree['certify'])
    if certify is not None and certify.seed == campaign.seed:
        raise ConfigurationError('tune.certify.seed', "another seed than the tuning plants' "
                                 f'({campaign.seed}): fresh plants', certify.seed)
    pct = cost.get('percentile', 95)
    if not isinstance(pct, (int, float)) or not 0 <= pct <= 100:
        raise ConfigurationError('tune.cost.percentile', 'a number 0-100', pct)
    limit = cost.get('effort_limit', math.inf)
    if not isinstance(limit, (int, float)) or not limit > 0:
        raise ConfigurationError('tune.cost.effort_limit', 'a number > 0', limit)
    saturated = cost.get('saturated_samples', math.inf)
    if not (saturated == math.inf or (isinstance(saturated, int)
                                      and not isinstance(saturated, bool) and saturated >= 0)):
        raise ConfigurationError('tune.cost.saturated_samples', 'an integer >= 0', saturated)
    sampler = tree.get('sampler', 'tpe')
    if sampler not in SAMPLERS:
        raise ConfigurationError('tune.sampler', f'one of {list(SAMPLERS)}', sampler)
    candidates, seed = tree.get('candidates', 30), tree.get('seed', 0)
    for key, value, minimum in (('candidates', candidates, 1), ('seed', seed, 0)):
        if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
            raise ConfigurationError(f'tune.{key}', f'an integer >= {minimum}', value)
    return TuneSpec(os.path.abspath(path), campaign, start, gains, float(pct), float(limit),
                    float(saturated), sampler, candidates, seed, objective, tuple(refuse),
                    certify)


def _start(tree, exp) -> dict:
    """Return a tune file's ``start`` as {node: {parameter: value}}, each one the file sets."""
    out: dict = {}
    for name, value in (tree or {}).items():
        node, _, param = str(name).partition('.')
        if node not in NODES or param not in exp.nodes[node]:
            raise ConfigurationError(f'tune.start.{name}', "'node.parameter' the experiment "
                                     'has', name)
        base = exp.nodes[node][param]
        if isinstance(base, list) and isinstance(value, list):
            value = [float(v) if isinstance(v, (int, float)) and not isinstance(v, bool)
                     else v for v in value]
        elif isinstance(base, float) and isinstance(value, (int, float)):
            value = float(value)
        out.setdefault(node, {})[param] = value
    return out


def trial_settings(spec: TuneSpec, values: dict) -> dict:
    """Return what every trial of a candidate sets: the start, then the candidate's ``values``."""
    out = {node: dict(params) for node, params in spec.start.items()}
    for node, params in values.items():
        out.setdefault(node, {}).update(params)
    return out


def settings(spec: TuneSpec) -> dict:
    """Return what the set fixes for every trial: its one-value grids (a sample period)."""
    out: dict = {}
    for q in spec.campaign.quantities:
        if len(q.grid) == 1:
            value = list(q.grid[0]) if isinstance(q.grid[0], tuple) else q.grid[0]
            for node in (NODES if q.node == '/**' else (q.node,)):
                out.setdefault(node, {})[q.param] = value
    return out


def integrator_chains(A_c: np.ndarray) -> dict:
    """Return {i: j} for each row i of A_c that is x_i' = x_j (one nonzero entry, a 1)."""
    out = {}
    for i, row in enumerate(A_c):
        nz = np.flatnonzero(row)
        if len(nz) == 1 and row[nz[0]] == 1.0:
            out[i] = int(nz[0])
    return out


def derivative_orders(A_c: np.ndarray) -> np.ndarray:
    """
    Return each state's derivative order in A_c's chains of integrators, (n,) ints.

    A row with a single nonzero entry, 1 in column j, says x_i' = x_j: x_j is one order above
    x_i (x = [e; e'] gives 0, 0, 1, 1; a companion form 0, 1, ..., n - 1). ValueError if the
    chains do not order every state.
    """
    n = len(A_c)
    above = integrator_chains(A_c)
    order = np.zeros(n, dtype=int)
    for i in range(n):
        if i in above.values():
            continue                          # a chain starts at a state nothing integrates to
        seen, k = {i}, i
        while k in above:
            nxt = above[k]
            if nxt in seen:
                raise ValueError('A_c: a cycle of integrators')
            order[nxt], k = order[k] + 1, nxt
            seen.add(k)
    starts = [i for i in range(n) if i not in above.values()]
    if not starts:
        raise ValueError('A_c: no chain of integrators to order its states')
    return order


def scaled_poles(A_c: np.ndarray, c: float, B0: np.ndarray, K0: np.ndarray | None):
    """
    Return A_c with every pole times ``c`` in the same form, and K0 to match, or None.

    A_c' = c S A_c S^-1, S = diag(c^order): the chains' ones stay ones, the last rows'
    coefficients scale as a polynomial's whose roots scale by c. K0 (a nominal K_g with
    A + B0 G K_g = A_c on F's first n entries, which are x in every structure that starts
    from one) follows as K0 + B0^+ (A_c' - A_c) on those columns: what K_g cancels of the
    plant stays, only the closed loop's part moves. A_c (n, n), B0 (n, m), K0 (m, s >= n).
    """
    order = derivative_orders(A_c)
    S = np.diag(float(c) ** order)
    S_inv = np.diag(float(c) ** -order)
    new = c * S @ A_c @ S_inv
    for i, j in integrator_chains(A_c).items():
        new[i, j] = 1.0                  # c^(o_i + 1 - o_j) = 1 exactly, not to rounding
    if K0 is None:
        return new, None
    n = len(A_c)
    if K0.shape[1] < n:
        raise ValueError(f'K0 of {K0.shape[1]} columns: F must begin with the {n} of x')
    K0_new = K0.copy()
    K0_new[:, :n] += np.linalg.pinv(B0) @ (new - A_c)
    return new, K0_new


def candidate(spec: TuneSpec, factors: dict) -> dict:
    """
    Return {node: {parameter: value}}: the start's gains times ``factors`` ({name: f}).

    A factor on A_c scales its poles (:func:`scaled_poles`), with K0 if the file sets it.
    The values scaled are the start's (the experiment's where the start does not set them).
    """
    exp = load_experiment(spec.campaign.experiment_path, overrides=spec.start)
    out: dict = {}
    for g in spec.gains:
        base, f = exp.nodes[g.node][g.param], float(factors[g.name])
        if g.param == 'A_c':
            p = exp.nodes[g.node]
            n = int(round(len(base) ** 0.5))
            B0 = np.array(p['B0']).reshape(n, -1)
            K0 = None if p['K0'] is None else np.array(p['K0']).reshape(B0.shape[1], -1)
            A_c, K0 = scaled_poles(np.array(base).reshape(n, n), f, B0, K0)
            out.setdefault(g.node, {})['A_c'] = A_c.ravel().tolist()
            if K0 is not None:
                out[g.node]['K0'] = K0.ravel().tolist()
            continue
        out.setdefault(g.node, {})[g.param] = ([v * f for v in base] if isinstance(base, list)
                                               else base * f)
    return out


def cost(spec: TuneSpec, columns: dict) -> tuple[float, dict]:
    """Return the cost of a candidate from its set's columns, and the figures behind it."""
    err = np.asarray(columns['max_error'], dtype=float)
    effort = np.asarray(columns['max_effort'], dtype=float)
    saturated = np.asarray(columns['saturated_samples']) > spec.saturated_samples
    broke = (np.asarray(columns['failed'], dtype=bool) | ~(effort <= spec.effort_limit)
             | saturated)
    every = tail(all_plant_errors(columns))
    refused = np.isin(np.asarray(columns['outcome'], dtype=object), list(spec.refuse))
    broke = broke | refused
    figures = {'failed': int(np.count_nonzero(columns['failed'])),
               'over_effort_limit': int(np.count_nonzero(~(effort <= spec.effort_limit))),
               'saturated': int(np.count_nonzero(saturated)),
               'max_effort': float(np.nanmax(effort)),
               # the set's outcomes by its campaign's bounds, its tail over every plant
               'outcomes': counts(columns['outcome']),
               'cvar95_max_error': every['cvar95'], 'worst_max_error': every['max']}
    if spec.refuse:
        figures['refused'] = int(np.count_nonzero(refused))
    if broke.any():
        return 1.0 + float(broke.mean()), figures
    if spec.objective == 'cvar95':
        return every['cvar95'], figures
    if spec.objective == 'worst':
        return every['max'], figures
    value = float(np.percentile(err, spec.percentile))
    figures[f'p{spec.percentile:g}_max_error'] = value
    return value, figures


def _flow(value) -> str:
    """Return ``value`` (a number or a list of numbers) as YAML flow, every float a float."""
    if isinstance(value, list):
        return '[' + ', '.join(repr(float(v)) for v in value) + ']'
    return repr(float(value)) if isinstance(value, float) else repr(value)


def apply_gains(text: str, values: dict, width: int = 99) -> str:
    """
    Return the experiment ``text`` with ``values`` ({node: {parameter: value}}) set in place.

    Each parameter's line in the node's own section (``/**/<node>`` or ``<node>``, under
    ``ros__parameters``) gets the new value, its comment and every other line kept: a list
    laid out over several lines (a matrix row by row) keeps as many numbers on each, a comment
    keeps its column where the line leaves room. A parameter the section does not set is
    added at its end. A nested name (``parameters.poles``) is set in the section's mapping of
    that name (``parameters:``, which must be there), at two more spaces a level.
    """
    lines = text.split('\n')
    for node, params in values.items():
        start = next((i for i, line in enumerate(lines)
                      if line.rstrip().rstrip(':').strip('/').split('/')[-1] == node
                      and not line.startswith((' ', '#'))), None)
        if start is None:
            raise ConfigurationError(node, 'a section of the experiment file', 'none')
        end = next((i for i in range(start + 1, len(lines))
                    if lines[i] and not lines[i].startswith((' ', '#'))), len(lines))
        for name, value in params.items():
            *parents, leaf = name.split('.')
            lo, hi, indent = start, end, 4
            for parent in parents:               # into the mapping ``parent:`` of the node's
                at = next((i for i in range(lo, hi)
                           if lines[i].startswith(' ' * indent + parent + ':')), None)
                if at is None or lines[at].split('#')[0].strip() != parent + ':':
                    raise ConfigurationError(f'{node}.{name}', f'a mapping {parent}: in the '
                                             "node's section", 'none')
                indent += 2
                lo = at + 1
                hi = next((i for i in range(lo, hi) if lines[i].strip()
                           and not lines[i].startswith(' ' * indent)), hi)
            key = ' ' * indent + f'{leaf}:'
            at = next((i for i in range(lo, hi) if lines[i].startswith(key)), None)
            if at is None:
                lines.insert(hi, f'{key} {_flow(value)}')
                end += 1
                continue
            stop = at
            if '[' in lines[at] and ']' not in lines[at].split('#')[0]:
                while ']' not in lines[stop].split('#')[0]:
                    stop += 1
            new = _laid_out(lines[at:stop + 1], key, value, width)
            lines[at:stop + 1] = new
            end += len(new) - (stop + 1 - at)
    return '\n'.join(lines)


def _laid_out(old: list, key: str, value, width: int) -> list:
    """Return ``key value`` as ``old`` (its lines) laid it out: numbers per line, comments."""
    values = value if isinstance(value, list) else None
    comments = [(line.index('#'), line[line.index('#'):]) if '#' in line else None
                for line in old]
    if values is None:
        body = [f'{key} {_flow(value)}']
    else:
        counts = [len([v for v in line.split('#')[0].replace('[', ' ').replace(']', ' ')
                       .split(',') if v.strip() and not v.strip().endswith(':')])
                  for line in old]
        if sum(counts) != len(values):
            counts = [len(values)]
        body, i, indent = [], 0, ' ' * (len(key) + 2)
        for n, count in enumerate(counts):
            part = ', '.join(repr(float(v)) for v in values[i:i + count])
            i += count
            head = f'{key} [' if n == 0 else indent
            tail = ']' if i == len(values) else ','
            body.append(head + part + tail)
        body = [piece for line in body for piece in _wrap(line, indent, width)]
    out = []
    for n, line in enumerate(body):
        comment = comments[n] if n < len(comments) else None
        if comment is not None:
            column, text = comment
            pad = max(column, len(line) + 2)
            line = line + ' ' * (pad - len(line)) + text if pad + len(text) <= width else \
                line + '  ' + text
        out.append(line)
    return out


def _wrap(line: str, indent: str, width: int) -> list:
    """Return ``line`` broken after commas so that each piece fits ``width``."""
    out = []
    while len(line) > width and ', ' in line[:width]:
        cut = line[:width].rindex(', ') + 1
        out.append(line[:cut])
        line = indent + line[cut:].lstrip()
    return out + [line]
