"""
adaptive-ros-tune: search gains against a specification on a Monte-Carlo set (Optuna).

Writes DIR/best.yaml (the experiment with the best gains found, ready for adaptive-ros-sim
or ros2 run), DIR/report.json (the best candidates, the cost of each), DIR/cost.png (the
cost over the search) and DIR/study.db (Optuna's storage: the same command again resumes
the study up to ``candidates``); with --apply CONFIG, the best gains also go into CONFIG's
own lines, in place. The set's chunks run on this machine's cores or, with
--scheduler (or DASK_SCHEDULER_ADDRESS), on a Dask cluster. The same seed gives the same
study. When no candidate meets the specification it says what the best one broke, writes
no best.yaml, applies nothing and exits 1. With the tune file's ``certify``, the best runs
on fresh plants after the search: DIR/certificate.json and the printed statement say what
they bound; gains that do not pass are not applied, and it exits 1.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

from adaptive_ros.batch.campaign import write_experiment
from adaptive_ros.batch.certify import certificate
from adaptive_ros.batch.certify import fresh
from adaptive_ros.batch.tune import apply_gains
from adaptive_ros.batch.tune import candidate
from adaptive_ros.batch.tune import cost
from adaptive_ros.batch.tune import load_tune
from adaptive_ros.batch.tune import settings
from adaptive_ros.batch.tune import trial_settings
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.tools.campaign import ChunkRunner
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import Parser


def columns(runner: ChunkRunner, extra: dict) -> dict:
    """Return the columns of the whole set with ``extra`` (a candidate), in trial order."""
    parts = dict(runner.completed(extra))
    return {k: np.concatenate([np.asarray(parts[i][k]) for i in range(len(parts))])
            for k in parts[0]}


def make_sampler(spec):
    import optuna
    if spec.sampler == 'cmaes':
        return optuna.samplers.CmaEsSampler(seed=spec.seed)
    return optuna.samplers.TPESampler(seed=spec.seed)


def report(spec, study, output: str) -> dict:
    done = [t for t in study.trials if t.value is not None]
    ranked = sorted(done, key=lambda t: t.value)
    return {'tune': spec.path, 'experiment': spec.campaign.experiment_path,
            'sampler': spec.sampler, 'seed': spec.seed, 'candidates': len(done),
            'set_trials': spec.campaign.total, 'percentile': spec.percentile,
            'effort_limit': spec.effort_limit,
            'best': {'cost': ranked[0].value, 'factors': ranked[0].params,
                     **ranked[0].user_attrs} if ranked else None,
            'top': [{'number': t.number, 'cost': t.value, 'factors': t.params, **t.user_attrs}
                    for t in ranked[:5]],
            'history': [{'number': t.number, 'cost': t.value} for t in done],
            'best_yaml': os.path.join(output, 'best.yaml')}


def plot(summary: dict, output: str) -> str:
    import matplotlib
    import matplotlib.pyplot as plt
    matplotlib.use('Agg')
    costs = np.array([h['cost'] for h in summary['history']])
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.semilogy(costs, '.', label='candidate')
    ax.semilogy(np.minimum.accumulate(costs), '-', label='best so far')
    ax.axhline(1.0, color='r', lw=0.8, ls=':', label='infeasible above')
    ax.set(xlabel='candidate', ylabel=f"cost (p{summary['percentile']:g} of the max error)",
           title=f"{summary['sampler']}: {summary['candidates']} candidates on "
                 f"{summary['set_trials']} trials each")
    ax.legend()
    fig.tight_layout()
    path = os.path.join(output, 'cost.png')
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-tune', description=__doc__.splitlines()[1])
    ap.add_argument('tune', type=as_type('tune', input_file), help='tune file (YAML)')
    ap.add_argument('--output', required=True, type=as_type('--output', output_dir),
                    help='directory for best.yaml, report.json, cost.png, study.db')
    ap.add_argument('--apply', type=as_type('--apply', input_file), metavar='CONFIG',
                    help="write the best gains into CONFIG's own lines, in place (the "
                         'configuration the tune file is for; its comments kept)')
    ap.add_cluster()
    args = ap.parse_args(argv)
    try:
        spec = load_tune(args.tune)
        if args.apply:                # the file takes the gains' lines: known before the search
            with open(args.apply, encoding='utf-8') as fh:
                apply_gains(fh.read(), trial_settings(spec, candidate(
                    spec, {g.name: 1.0 for g in spec.gains})))
    except (ConfigurationError, BadInput) as exc:
        return ap.fail(exc)
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    os.makedirs(args.output, exist_ok=True)
    storage = f"sqlite:///{os.path.join(os.path.abspath(args.output), 'study.db')}"
    try:
        runner = ChunkRunner(spec.campaign, args.workers, args.scheduler)
    except BadInput as exc:          # before the study is made: nothing written
        return ap.fail(exc)
    study = optuna.create_study(study_name='adaptive_ros', storage=storage,
                                sampler=make_sampler(spec), direction='minimize',
                                load_if_exists=True)

    def objective(trial):
        factors = {g.name: trial.suggest_float(g.name, g.low, g.high, log=True)
                   for g in spec.gains}
        settings_of_trials = trial_settings(spec, candidate(spec, factors))
        value, figures = cost(spec, columns(runner, settings_of_trials))
        for key, v in figures.items():
            trial.set_user_attr(key, v)
        print(f'candidate {trial.number}: cost {value:.4g} {figures}', file=sys.stderr)
        return value

    if not study.trials:                     # a new study: the start itself comes first
        start = {g.name: 1.0 for g in spec.gains if g.low <= 1.0 <= g.high}
        if len(start) == len(spec.gains):
            study.enqueue_trial(start)
    done = len([t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE])
    try:
        if spec.candidates > done:
            study.optimize(objective, n_trials=spec.candidates - done)
    except KeyboardInterrupt:
        pass                                 # the storage holds what finished: run again
    finally:
        runner.close()
    summary = report(spec, study, args.output)
    best = summary['best']
    if best is not None:
        best['gains'] = candidate(spec, best['factors'])
        best['feasible'] = bool(best['cost'] < 1.0)      # cost() gives 1 + a share otherwise
    if best is not None and not best['feasible']:
        summary.pop('best_yaml')
        with open(os.path.join(args.output, 'report.json'), 'w', encoding='utf-8') as fh:
            json.dump(summary, fh, indent=2)
        print(infeasible(spec, summary), file=sys.stderr)
        return 1
    if best is not None:
        tuned = trial_settings(spec, candidate(spec, best['factors']))
        for node, params in settings(spec).items():        # the rate it was tuned for
            tuned.setdefault(node, {}).update(params)
        write_experiment(spec.campaign.experiment_text, tuned,
                         summary['best_yaml'],
                         f'best gains of {spec.path} ({spec.sampler}, seed {spec.seed}):\n'
                         f"cost {summary['best']['cost']:.6g}, factors "
                         f"{summary['best']['factors']}")
        summary['figure'] = plot(summary, args.output)
        if spec.certify is not None:
            try:
                summary['certificate'] = certify_best(spec, best['factors'], args)
            except BadInput as exc:
                return ap.fail(exc)
            print(summary['certificate']['statement'])
        certified = summary.get('certificate', {'passed': True})['passed']
        if args.apply and not certified:
            print(f'adaptive-ros-tune: the best gains are in {summary["best_yaml"]}, not '
                  f'applied to {args.apply}: they did not pass the certification',
                  file=sys.stderr)
        if args.apply and certified:
            gains = trial_settings(spec, candidate(spec, summary['best']['factors']))
            with open(args.apply, encoding='utf-8') as fh:
                text = apply_gains(fh.read(), gains)
            # the whole new file or the old one: never a file cut short
            held = f'{args.apply}.tmp'
            with open(held, 'w', encoding='utf-8') as fh:
                fh.write(text)
            os.replace(held, args.apply)
            summary['applied_to'] = os.path.abspath(args.apply)
    with open(os.path.join(args.output, 'report.json'), 'w', encoding='utf-8') as fh:
        json.dump(summary, fh, indent=2)
    print(f"{summary['candidates']} candidates; best cost {best['cost']:.4g} with gains "
          f"{gains_text(best['gains'])}{outcomes_text(best)} -> {summary['best_yaml']}"
          if best else 'no candidate finished')
    return 0 if best and summary.get('certificate', {'passed': True})['passed'] else 1


def certify_best(spec, factors: dict, args) -> dict:
    """Run the best candidate on the certification's fresh plants; return its certificate."""
    campaign = fresh(spec.campaign, spec.certify, tuned_seed=spec.campaign.seed)
    runner = ChunkRunner(campaign, args.workers, args.scheduler)
    try:
        cols = columns(runner, trial_settings(spec, candidate(spec, factors)))
    finally:
        runner.close()
    cert = certificate(spec.certify, cols, campaign)
    with open(os.path.join(args.output, 'certificate.json'), 'w', encoding='utf-8') as fh:
        json.dump(cert, fh, indent=2)
    return cert


def outcomes_text(best: dict) -> str:
    """Return ', on the set: N tracked, N saturated, N lost' of a candidate's figures."""
    o = best.get('outcomes')
    return '' if not o else (f", on the set: {o['tracked']} tracked, {o['saturated']} "
                             f"saturated, {o['lost']} lost")


def gains_text(gains: dict) -> str:
    """Return {node: {parameter: value}} as ``node.parameter = value`` items, 4 digits."""
    def fmt(v):
        return ('[' + ', '.join(f'{x:.4g}' for x in v) + ']') if isinstance(v, list) \
            else f'{v:.4g}'
    return ', '.join(f'{node}.{name} = {fmt(v)}' for node, params in gains.items()
                     for name, v in params.items())


def infeasible(spec, summary: dict) -> str:
    """Say that no candidate met the specification, what the best one broke, and how often."""
    best = summary['best']
    n = spec.campaign.total
    parts = [f'{best[key]} of {n} {what}' for key, what in (
        ('failed', 'plants failed (a state not finite)'),
        ('over_effort_limit', f'plants over the effort limit {spec.effort_limit:g}'),
        ('saturated', f'plants saturated on more than {spec.saturated_samples} samples'))
        if best.get(key)]
    return (f"adaptive-ros-tune: no candidate of {summary['candidates']} meets the "
            f"specification; the best ({gains_text(best['gains'])}) broke it: "
            f"{'; '.join(parts)}. Nothing written to best.yaml, nothing applied; widen the "
            'search or change the start (report.json has every candidate).')


if __name__ == '__main__':
    sys.exit(main())
