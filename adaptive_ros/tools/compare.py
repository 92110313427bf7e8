"""
adaptive-ros-compare: controllers side by side, each row a campaign over the same plants.

    adaptive-ros-compare config/campaigns/ur5_1khz_compare_*.yaml --output runs/compare

Each campaign file is one row (its experiment names the controller: the paper's law, a
baseline, the law frozen). For each: the nominal run's max |e| per joint (the experiment
file itself, offline), over all the campaign's plants the p95, CVaR 95 % and worst of each
plant's largest error (a lost plant counted, never dropped), p95 of its largest |u|, the
shares of plants tracked, saturated and lost (:mod:`adaptive_ros.batch.outcomes`, by the
campaigns' bounds, which every row shares), and the controller's work per period (median,
microseconds, on the nominal run). Every row after the first is also set against the first
on the same plants (``against_first``): the ratio of their p95 errors with a paired
bootstrap interval, and the share of the plants on which the first row's error is the
lower. Writes DIR/<row>/ (each campaign's own output), DIR/comparison.json and
DIR/comparison.md, and prints the table. Rows run in the order given.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

from adaptive_ros.batch.campaign import draw
from adaptive_ros.batch.campaign import load_campaign
from adaptive_ros.batch.outcomes import all_plant_errors
from adaptive_ros.batch.outcomes import columns
from adaptive_ros.config import load_experiment
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.tools.bench import timed_run
from adaptive_ros.tools.campaign import run_campaign
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import Parser


def nominal(experiment_path: str) -> dict:
    """Return the nominal run's max |e| per joint, max |u| and the median µs of a period."""
    exp = load_experiment(experiment_path)
    steps = int(round(exp.duration * 1e9 / exp.sample_period_ns))
    run, controller, us = timed_run(exp, steps)
    joints = controller.structure.error_joints
    err = np.abs(run.x[:, :len(joints)]).max(axis=0)
    return {'max_error': dict(zip(joints, err.tolist())), 'max_effort': float(np.abs(run.u).max()),
            'diverged': run.diverged_at_ns is not None,
            'us_per_period': float(np.median(us[100:])) if len(us) > 100 else None}


def row(name: str, campaign, summary: dict) -> dict:
    """
    Return a row of the table from its campaign's summary.

    Over every plant (a lost one as its error, +inf where it has none:
    :func:`adaptive_ros.batch.outcomes.all_plant_errors`): the p95, the CVaR 95 % and the
    worst of the plants' largest errors; the shares tracked, saturated and lost by the
    campaign's bounds; p95 of the largest |u| over the plants not lost.
    """
    rows = summary['rows']
    o = summary['outcomes']
    lost = np.array([r['outcome'] == 'lost' for r in rows], dtype=bool)
    effort = np.array([r['max_effort'] for r in rows], dtype=float)[~lost]
    err = summary['max_error']
    return {'row': name, 'campaign': campaign.path, 'experiment': campaign.experiment_path,
            'plants': len(rows), 'nominal': nominal(campaign.experiment_path),
            'p95_max_error': err.get('p95'), 'cvar95_max_error': err.get('cvar95'),
            'worst_max_error': err.get('max'),
            'p95_max_effort': float(np.percentile(effort, 95)) if len(effort) else None,
            'tracked_share': o['tracked_share'], 'saturated_share': o['saturated_share'],
            'lost_share': o['lost_share'],
            'failed_share': float(np.mean([bool(r['failed']) for r in rows])) if rows else 0.0}


def check_same_plants(names: list[str], campaigns: list) -> None:
    """Refuse rows not on the first row's plants (trials, seed, draws) and outcome bounds."""
    first = draw(campaigns[0])
    for name, campaign in zip(names[1:], campaigns[1:]):
        values = draw(campaign)
        if values.keys() != first.keys() or not all(
                np.array_equal(values[k], first[k]) for k in first):
            raise ConfigurationError(
                name, f'the plants of the first row, {names[0]} (its trials, seed and draws: '
                f'{campaigns[0].trials} from seed {campaigns[0].seed})',
                f'{campaign.trials} trials from seed {campaign.seed}'
                + (', other draws' if (campaign.trials, campaign.seed) == (
                    campaigns[0].trials, campaigns[0].seed) else ''))
        if campaign.outcomes != campaigns[0].outcomes:
            raise ConfigurationError(f'{name}: outcomes', f'the bounds of the first row, '
                                     f'{names[0]}: {campaigns[0].outcomes}', campaign.outcomes)


def _errors(rows: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """Each plant's trial number and largest error (+inf where lost with none to count)."""
    trial = np.array([r['trial'] for r in rows])
    return trial, all_plant_errors(columns(rows, ('max_error', 'failed')))


def against_first(first: list[dict], rows: list[dict], resamples: int = 2000,
                  seed: int = 0) -> dict:
    """
    Return a row set against the first on the same plants (their campaigns' trial rows).

    ``p95_ratio``: the row's p95 of the plants' largest errors over the first row's;
    ``p95_ratio_interval``: its 95 % bootstrap interval, the plants resampled with
    replacement together for both rows (``resamples`` draws, ``seed``), so that what the
    plants share cancels; ``first_lower_share``: the share of plants whose largest error
    is lower under the first row. A diverged or faulted plant counts as an infinite error.
    """
    trial_a, a = _errors(first)
    trial_b, b = _errors(rows)
    if not np.array_equal(trial_a, trial_b):
        raise ConfigurationError('rows', "the first row's trials (the same plants)",
                                 f'trials {trial_b.tolist()[:5]}...')
    idx = np.random.default_rng(seed).integers(0, len(a), size=(resamples, len(a)))
    with np.errstate(invalid='ignore'):
        ratios = np.percentile(b[idx], 95, axis=1) / np.percentile(a[idx], 95, axis=1)
        ratio = float(np.percentile(b, 95) / np.percentile(a, 95))
    low, high = np.percentile(ratios, [2.5, 97.5])
    return {'p95_ratio': ratio, 'p95_ratio_interval': [float(low), float(high)],
            'first_lower_share': float(np.mean(a < b))}


def markdown(rows: list[dict]) -> str:
    def g(v):
        return '—' if v is None else f'{v:.3g}'

    def against(r):
        if r.get('against_first') is None:
            return '— | —'
        v = r['against_first']
        low, high = v['p95_ratio_interval']
        return f"{g(v['p95_ratio'])} ({g(low)}-{g(high)}) | {v['first_lower_share']:.1%}"
    out = ['| controller | nominal max \\|e\\| (rad) | p95 max \\|e\\| | CVaR 95 % | worst | '
           'p95 max \\|u\\| (N·m) | tracked | saturated | lost | µs / period | '
           "p95 / first row's (95 % interval) | first row lower on |",
           '|---|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        nom = r['nominal']
        out.append(f"| {r['row']} | {g(max(nom['max_error'].values()))} | "
                   f"{g(r['p95_max_error'])} | {g(r['cvar95_max_error'])} | "
                   f"{g(r['worst_max_error'])} | {g(r['p95_max_effort'])} | "
                   f"{r['tracked_share']:.1%} | {r['saturated_share']:.1%} | "
                   f"{r['lost_share']:.1%} | {g(nom['us_per_period'])} | {against(r)} |")
    return '\n'.join(out) + '\n'


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-compare', description=__doc__.splitlines()[1])
    ap.add_argument('campaigns', nargs='+', type=as_type('campaign', input_file),
                    help='campaign files (YAML), one a row')
    ap.add_argument('--output', required=True, type=as_type('--output', output_dir),
                    help='directory for each row and comparison.json, comparison.md')
    ap.add_argument('--resume', action='store_true',
                    help='run only the chunks of each row that an earlier (stopped or '
                         'killed) run into --output did not finish')
    ap.add_cluster()
    args = ap.parse_args(argv)
    names = [os.path.splitext(os.path.basename(p))[0] for p in args.campaigns]
    if len(set(names)) != len(names):
        return ap.fail(BadInput('campaigns', 'files of distinct names (a row each)',
                                args.campaigns))
    try:
        campaigns = [load_campaign(p) for p in args.campaigns]
        check_same_plants(names, campaigns)
    except (ConfigurationError, BadInput) as exc:
        return ap.fail(exc)
    rows, first = [], None
    for name, campaign in zip(names, campaigns):
        try:
            summary = run_campaign(campaign, os.path.join(args.output, name), args.workers,
                                   args.scheduler, args.resume)
        except BadInput as exc:
            return ap.fail(exc)
        if summary['interrupted']:
            return 130
        rows.append(row(name, campaign, summary))
        if first is None:
            first, rows[-1]['against_first'] = summary['rows'], None
        else:
            rows[-1]['against_first'] = against_first(first, summary['rows'])
    with open(os.path.join(args.output, 'comparison.json'), 'w', encoding='utf-8') as fh:
        json.dump(rows, fh, indent=2)
    table = markdown(rows)
    with open(os.path.join(args.output, 'comparison.md'), 'w', encoding='utf-8') as fh:
        fh.write(table)
    print(table, end='')
    return 0


if __name__ == '__main__':
    sys.exit(main())
