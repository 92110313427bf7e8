"""
adaptive-ros-certify: an experiment's gains on fresh plants of an envelope, and what that proves.

    adaptive-ros-certify FILE --seed S [--trials 1000] [--rate 0.01] [--confidence 0.999]
        --output DIR [--resume] [--workers N] [--scheduler ADDRESS]

FILE is a campaign file (its experiment with the gains as they are, over the envelope it
draws) or a tune file (its campaign's envelope and its experiment's gains as they are, the
ones a tune applied; the seed of its tuning plants is refused). The campaign runs over
``--trials`` plants drawn from ``--seed`` into DIR (trials.parquet, summary.json, the worst
plants alone into MCAP), and DIR/certificate.json says how many plants were tracked,
saturated and lost, and what that bounds (:mod:`adaptive_ros.batch.certify`): exit code 0
when every plant was tracked and that bounds the share lost or saturated below ``--rate``
at ``--confidence``, 1 when not, 2 on bad input. ``--resume`` continues a killed run in
DIR without running its finished chunks again.
"""

from __future__ import annotations

import json
import os
import sys

from adaptive_ros.batch.campaign import load_campaign
from adaptive_ros.batch.campaign import read_yaml
from adaptive_ros.batch.certify import certificate
from adaptive_ros.batch.certify import CertifySpec
from adaptive_ros.batch.certify import fresh
from adaptive_ros.batch.certify import load_certify
from adaptive_ros.batch.outcomes import columns
from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.inputs import BadInput
from adaptive_ros.inputs import input_file
from adaptive_ros.inputs import output_dir
from adaptive_ros.tools.campaign import run_campaign
from adaptive_ros.tools.cli import as_type
from adaptive_ros.tools.cli import integer_in
from adaptive_ros.tools.cli import Parser


def load(path: str, spec: CertifySpec):
    """Return the campaign of a campaign or tune file over ``spec``'s fresh plants."""
    tree = read_yaml(path)
    if isinstance(tree, dict) and 'search' in tree:          # a tune file
        from adaptive_ros.batch.tune import load_tune
        tuned = load_tune(path).campaign
        return fresh(tuned, spec, tuned_seed=tuned.seed)
    return fresh(load_campaign(path), spec)


def main(argv=None) -> int:
    ap = Parser(prog='adaptive-ros-certify', description=__doc__.splitlines()[1])
    ap.add_argument('file', type=as_type('file', input_file),
                    help='a campaign file or a tune file (YAML)')
    ap.add_argument('--seed', required=True, type=integer_in('--seed', 0, 2 ** 32 - 1),
                    help="the fresh plants' seed (not the one the gains were tuned on)")
    ap.add_argument('--trials', type=integer_in('--trials', 1, 10 ** 7), default=1000,
                    help='fresh plants (1 000 by default; 688 bound 1 %% at 99.9 %%)')
    ap.add_argument('--rate', type=float, default=0.01,
                    help='the share of plants lost or saturated to bound (0.01)')
    ap.add_argument('--confidence', type=float, default=0.999,
                    help='the confidence of the bound (0.999)')
    ap.add_argument('--output', required=True, type=as_type('--output', output_dir),
                    help='directory for the campaign and certificate.json')
    ap.add_argument('--resume', action='store_true',
                    help='continue a killed or stopped run in --output: its finished chunks '
                         'are kept, not run again')
    ap.add_cluster()
    args = ap.parse_args(argv)
    try:
        spec = load_certify({'trials': args.trials, 'seed': args.seed, 'rate': args.rate,
                             'confidence': args.confidence}, where='certify')
        campaign = load(args.file, spec)
        summary = run_campaign(campaign, args.output, args.workers, args.scheduler,
                               args.resume)
    except (ConfigurationError, BadInput) as exc:
        return ap.fail(exc)
    if summary['interrupted']:
        return 130
    cert = certificate(spec, columns(summary['rows']), campaign)
    cert['certified_file'] = os.path.abspath(args.file)
    with open(os.path.join(args.output, 'certificate.json'), 'w', encoding='utf-8') as fh:
        json.dump(cert, fh, indent=2)
    print(cert['statement'])
    return 0 if cert['passed'] else 1


if __name__ == '__main__':
    sys.exit(main())
