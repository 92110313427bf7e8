"""
Certification: gains run on fresh plants of their envelope, and what the count proves.

If each of N independent plants drawn from an envelope is tracked (neither lost nor
saturated: :mod:`adaptive_ros.batch.outcomes`), the probability that the true share ε of
plants of that envelope which are lost or saturated exceeds a rate is at most
(1 − rate)^N: the scenario bound (Campi & Garatti). So 0 of N bounds ε below

    ε_N = 1 − (1 − confidence)^(1/N)

with that confidence: 688 plants for ε below 1 % at 99.9 % (0.99^688 = 9.9e-4), 1 000 for
0.69 %. With k > 0 plants lost or saturated the gains are not certified, and the bound is
Clopper and Pearson's one-sided one (the same as ε_N at k = 0). The plants must be fresh:
drawn from another seed than the ones the gains were tuned on, or the bound says nothing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
import math

import numpy as np

from adaptive_ros.batch.outcomes import all_plant_errors
from adaptive_ros.batch.outcomes import counts
from adaptive_ros.batch.outcomes import tail
from adaptive_ros.core.matrices import ConfigurationError

KEYS = ('trials', 'seed', 'rate', 'confidence')


@dataclass(frozen=True)
class CertifySpec:
    """How many fresh plants, from which seed, and the ``rate`` to bound at ``confidence``."""

    trials: int = 1000
    seed: int = 1
    rate: float = 0.01
    confidence: float = 0.999


def load_certify(tree, where: str = 'tune.certify') -> CertifySpec:
    """Return a file's ``certify`` mapping as a CertifySpec; ConfigurationError if bad."""
    if not isinstance(tree, dict) or set(tree) - set(KEYS) or 'seed' not in tree:
        raise ConfigurationError(where, f"a mapping of {list(KEYS)} with a 'seed'", tree)
    spec = CertifySpec(**tree)
    for key in ('trials', 'seed'):
        value = getattr(spec, key)
        if isinstance(value, bool) or not isinstance(value, int) or value < (key == 'trials'):
            raise ConfigurationError(f'{where}.{key}', f"an integer >= {int(key == 'trials')}",
                                     value)
    for key in ('rate', 'confidence'):
        value = getattr(spec, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not 0.0 < value < 1.0:
            raise ConfigurationError(f'{where}.{key}', 'a number between 0 and 1', value)
    return spec


def rate_bound(failures: int, plants: int, confidence: float) -> float:
    """
    Return the share of plants lost or saturated that ``failures`` of ``plants`` bound.

    The one-sided Clopper–Pearson bound at ``confidence``: at 0 failures the scenario bound
    1 − (1 − confidence)^(1/plants); 1.0 when every plant failed.
    """
    if failures >= plants:
        return 1.0
    if failures == 0:
        return -math.expm1(math.log1p(-confidence) / plants)
    from scipy.stats import beta
    return float(beta.ppf(confidence, failures + 1, plants - failures))


def plants_needed(rate: float, confidence: float) -> int:
    """Return the fewest plants whose every one tracked bounds the failure rate below ``rate``."""
    return int(math.ceil(math.log1p(-confidence) / math.log1p(-rate)))


def fresh(campaign, spec: CertifySpec, tuned_seed: int | None = None):
    """
    Return ``campaign`` over ``spec.trials`` plants drawn from ``spec.seed``.

    ``tuned_seed``: the seed of the plants the gains were tuned on, which the certification's
    must not be (ConfigurationError).
    """
    if tuned_seed is not None and spec.seed == tuned_seed:
        raise ConfigurationError('certify.seed', "another seed than the tuning plants' "
                                 f'({tuned_seed}): fresh plants', spec.seed)
    return dataclasses.replace(campaign, trials=spec.trials, seed=spec.seed)


def certificate(spec: CertifySpec, columns: dict, campaign) -> dict:
    """
    Return the certificate of a certification run's trial ``columns``.

    ``passed``: every plant tracked and the bound at or below ``spec.rate``. ``statement``:
    what the count proves, in words, as the tuner and adaptive-ros-certify print it.
    """
    outcome = np.asarray(columns['outcome'], dtype=object)
    n = len(outcome)
    found = counts(outcome)
    failures = found['lost'] + found['saturated']
    bound = rate_bound(failures, n, spec.confidence)
    passed = failures == 0 and bound <= spec.rate
    needed = plants_needed(spec.rate, spec.confidence)
    where = f'{n} fresh plants (seed {campaign.seed}) of {campaign.path}'
    if passed:
        statement = (f'certified: 0 of {where} lost or saturated; so, with confidence '
                     f'{spec.confidence:.1%}, fewer than {bound:.2%} of the plants of this '
                     f'envelope are (scenario bound: (1 - {bound:.4%})^{n} = '
                     f'{1 - spec.confidence:.3g})')
    elif failures == 0:
        statement = (f'not certified: 0 of {where} lost or saturated, but {n} plants bound '
                     f'the rate only below {bound:.2%} at {spec.confidence:.1%}; '
                     f'{spec.rate:.2%} needs at least {needed}')
    else:
        statement = (f"NOT certified: {found['lost']} lost and {found['saturated']} "
                     f'saturated of {where}; with confidence {spec.confidence:.1%} up to '
                     f'{bound:.2%} of the plants of this envelope are (Clopper-Pearson); '
                     f'the bar is 0 of at least {needed} for {spec.rate:.2%}')
    return {'passed': bool(passed), 'statement': statement, 'plants': n,
            'seed': campaign.seed, 'campaign': campaign.path,
            'experiment': campaign.experiment_path, 'rate': spec.rate,
            'confidence': spec.confidence, 'plants_needed': needed, 'rate_bound': bound,
            'outcomes': found, 'outcome_bounds': dataclasses.asdict(campaign.outcomes),
            'max_error': tail(all_plant_errors(columns))}
