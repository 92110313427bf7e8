"""
adaptive-ros-compare: controllers side by side, each row a campaign over the same plants.

    adaptive-ros-compare config/campaigns/ur5_1khz_compare_*.yaml --output runs/compare

Each campaign file is one row (its experiment names the controller: the paper's law, a
baseline, the law frozen). For each: the nominal run's max |e| per joint (the experiment
file itself, offline), over the campaign's plants the p95 and the worst of each plant's
largest error, p95 of its largest |u|, the share of plants that saturated or failed
(diverged or faulted), and the controller's work per period (median, microseconds, on the
nominal run). Writes DIR/<row>/ (each campaign's own output), DIR/comparison.json and
DIR/comparison.md, and prints the table. Rows run in the order given.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

from adaptive_ros.batch.campaign import load_campaign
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
    rows = summary['rows']
    failed = np.array([bool(r['failed']) for r in rows])
    saturated = np.array([r['saturated_samples'] > 0 for r in rows])
    good = [r for r, f in zip(rows, failed) if not f]
    effort = np.array([r['max_effort'] for r in good], dtype=float)
    err = np.array([r['max_error'] for r in good], dtype=float)
    return {'row': name, 'campaign': campaign.path, 'experiment': campaign.experiment_path,
            'plants': len(rows), 'nominal': nominal(campaign.experiment_path),
            'p95_max_error': float(np.percentile(err, 95)) if len(err) else None,
            'worst_max_error': float(err.max()) if len(err) else None,
            'p95_max_effort': float(np.percentile(effort, 95)) if len(effort) else None,
            'saturated_share': float(saturated.mean()), 'failed_share': float(failed.mean())}


def markdown(rows: list[dict]) -> str:
    def g(v):
        return '—' if v is None else f'{v:.3g}'
    out = ['| controller | nominal max \\|e\\| (rad) | p95 max \\|e\\| | worst | p95 max \\|u\\| '
           '(N·m) | saturated | failed | µs / period |', '|---|---|---|---|---|---|---|---|']
    for r in rows:
        nom = r['nominal']
        out.append(f"| {r['row']} | {g(max(nom['max_error'].values()))} | "
                   f"{g(r['p95_max_error'])} | {g(r['worst_max_error'])} | "
                   f"{g(r['p95_max_effort'])} | {r['saturated_share']:.1%} | "
                   f"{r['failed_share']:.1%} | {g(nom['us_per_period'])} |")
    return '\n'.join(out) + '\n'


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-compare', description=__doc__.splitlines()[1])
    ap.add_argument('campaigns', nargs='+', type=as_type('campaign', input_file),
                    help='campaign files (YAML), one a row')
    ap.add_argument('--output', required=True, type=as_type('--output', output_dir),
                    help='directory for each row and comparison.json, comparison.md')
    ap.add_cluster()
    args = ap.parse_args(argv)
    names = [os.path.splitext(os.path.basename(p))[0] for p in args.campaigns]
    if len(set(names)) != len(names):
        return ap.fail(BadInput('campaigns', 'files of distinct names (a row each)',
                                args.campaigns))
    try:
        campaigns = [load_campaign(p) for p in args.campaigns]
    except (ConfigurationError, BadInput) as exc:
        return ap.fail(exc)
    rows = []
    for name, campaign in zip(names, campaigns):
        try:
            summary = run_campaign(campaign, os.path.join(args.output, name), args.workers,
                                   args.scheduler)
        except BadInput as exc:
            return ap.fail(exc)
        if summary['interrupted']:
            return 130
        rows.append(row(name, campaign, summary))
    with open(os.path.join(args.output, 'comparison.json'), 'w', encoding='utf-8') as fh:
        json.dump(rows, fh, indent=2)
    table = markdown(rows)
    with open(os.path.join(args.output, 'comparison.md'), 'w', encoding='utf-8') as fh:
        fh.write(table)
    print(table, end='')
    return 0


if __name__ == '__main__':
    sys.exit(main())
