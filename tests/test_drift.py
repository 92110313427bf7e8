"""
Parameter drift under measurement noise, and what sigma-modification and projection do.

Van der Pol (the paper's gains, 1 kHz) with seeded Gaussian noise of std 0.2 on the measured
position and velocity, 100 s. The plain gradient laws (6)-(9) integrate the noise: the
parameter norm grows without bound (measured: 20 at 20 s, 44 at 100 s, still rising).
"""

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from conftest import CONFIG

DURATION = 100.0


def noisy_run(duration=DURATION, **controller):
    """Return (trajectory, parameter norm at 20, 40, 80, 100 s, max true |v| of the last half)."""
    key = (duration, tuple(sorted(controller.items())))
    if key not in _RUNS:            # a run's figures are used by several tests: made once
        _RUNS[key] = _noisy_run(duration, **controller)
    return _RUNS[key]


_RUNS: dict = {}


def _noisy_run(duration, **controller):
    overrides = {'plant_simulator': {'noise.position_std': 0.2, 'noise.velocity_std': 0.2,
                                     'noise.seed': 1},
                 'adaptive_controller': controller}
    exp = load_experiment(f'{CONFIG}/van_der_pol.yaml', overrides=overrides)
    plant, reference, ctrl = exp.build()
    tr = run_closed_loop(plant, reference, ctrl, exp.sample_period_ns,
                         int(duration * 1e9 / exp.sample_period_ns))
    norm = np.linalg.norm(tr.adaptive, axis=1)
    at = {s: norm[int(s * 1000)] for s in (20, 40, 80, 100) if s <= duration}
    true_error = np.abs(tr.true_positions[len(norm) // 2:, 0]).max()
    return tr, at, true_error


@pytest.fixture(scope='module')
def plain():
    return noisy_run()


def test_plain_laws_drift(plain):
    _, at, _ = plain
    assert at[100] > 1.8 * at[20]
    assert at[100] - at[80] > 0.5 * (at[40] - at[20])      # still growing at the end


def test_sigma_modification_keeps_parameters_bounded(plain):
    _, plain_at, _ = plain
    _, at, true_error = noisy_run(sigma=0.05)
    assert at[100] < 1.1 * at[40]
    assert at[100] < 0.5 * plain_at[100]
    assert true_error < 0.25                                # |v| over the last 50 s


def test_projection_keeps_parameters_bounded(plain):
    tr, at, true_error = noisy_run(projection_bound=15.0)
    names = tr.state_names
    for group in ('K_', 'Phi_', 'theta1_hat_', 'theta2_hat_'):
        cols = [i for i, n in enumerate(names) if n.startswith(group)]
        assert np.linalg.norm(tr.adaptive[:, cols], axis=1).max() <= 15.0 + 1e-9
    assert true_error < 0.25


def test_noise_is_seeded_and_reproducible():
    a, _, _ = _noisy_run(duration=5.0)
    b, _, _ = _noisy_run(duration=5.0)
    assert np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, a.true_positions)


# The drift figures of doc/safety.md (seeded, deterministic): parameter norm at 20, 40, 80
# and 100 s.
DRIFT = {'plain': (20.225, 25.833, 37.502, 43.554), 'sigma': (13.842, 12.336, 11.681, 11.753),
         'e_modification': (14.883, 14.800, 14.716, 14.782),
         'dead_zone': (19.092, 20.835, 23.006, 24.099)}


@pytest.mark.parametrize('name, option', [('sigma', {'sigma': 0.05}),
                                          ('e_modification', {'e_modification': 0.01}),
                                          ('dead_zone', {'dead_zone': 0.5})])
def test_drift_figures(plain, name, option):
    # e-modification holds the norm at 14.8; a dead zone of 0.5 only slows the growth (19 to 24);
    # sigma holds it at 11.7; the plain laws go from 20 to 44.
    _, at, _ = noisy_run(**option)
    for label, figures in (('plain', plain[1]), (name, at)):
        measured = tuple(figures[s] for s in (20, 40, 80, 100))
        assert measured == pytest.approx(DRIFT[label], abs=5e-4), label
    if name == 'dead_zone':
        assert at[100] > at[80] > at[40]                     # still growing, more slowly
        assert at[100] - at[20] < 0.3 * (plain[1][100] - plain[1][20])
    else:
        assert abs(at[100] - at[40]) < 0.05 * at[40]         # held
