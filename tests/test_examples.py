"""The paper's three examples reproduced by the offline runner (paper-notes sections 2-4)."""

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.tools.sim import steps_of


def run(path, duration=None):
    exp = load_experiment(path)
    plant, reference, controller = exp.build()
    steps = steps_of(exp.duration if duration is None else duration, exp.sample_period_ns)
    return run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps)


@pytest.fixture(scope='module')
def vdp():
    from conftest import CONFIG
    return run(f'{CONFIG}/van_der_pol.yaml')


@pytest.fixture(scope='module')
def one_link():
    from conftest import CONFIG
    return run(f'{CONFIG}/one_link.yaml')


@pytest.fixture(scope='module')
def flexible():
    from conftest import CONFIG
    return run(f'{CONFIG}/flexible_joint.yaml')


def test_van_der_pol_regulates_to_origin(vdp):
    assert vdp.t[-1] == pytest.approx(60.0)
    assert np.linalg.norm(vdp.x[-1]) <= 1e-3
    assert np.abs(vdp.u).max() < 7.0


def test_van_der_pol_learns_to_cancel_the_forcing(vdp):
    names = vdp.state_names
    Phi = vdp.adaptive[-1, [names.index('Phi_0_0'), names.index('Phi_0_1')]]
    theta1 = vdp.adaptive[-1, [names.index('theta1_hat_0'), names.index('theta1_hat_1')]]
    assert Phi @ theta1 == pytest.approx(-5.0, rel=0.05)


def test_van_der_pol_open_loop_is_chaotic_not_regulated(config_path):
    exp = load_experiment(config_path('van_der_pol'))
    plant, _, _ = exp.build()
    peak = 0.0
    for _ in range(20_000):
        plant.step([0.0], exp.sample_period_ns)
        peak = max(peak, np.linalg.norm(plant.x))
    assert peak > 5.0 and np.all(np.isfinite(plant.x))


def test_one_link_tracks_the_reference_model(one_link):
    e1 = np.abs(one_link.x[:, 0])
    assert one_link.t[-1] == pytest.approx(2.0)
    assert e1.max() <= 5e-4
    after = one_link.t > 0.5
    assert e1[after].max() <= 5e-4          # also after the mass change


def period_mean_effort(tr, start):
    """Effort averaged over one period of r = sin(20 t): the reference motion averages out."""
    sel = (tr.t >= start) & (tr.t < start + 2 * np.pi / 20)
    return tr.u[sel, 0].mean()


def gravity_torque(m, phi=np.pi / 6, g=9.8, l=1.0):
    return m * g * l * np.cos(phi)


def test_one_link_effort_settles_to_gravity_compensation(one_link):
    # Over the last three periods of r the mean effort is the torque that holds the link.
    sel = one_link.t >= 2.0 - 3 * 2 * np.pi / 20
    assert one_link.u[sel, 0].mean() == pytest.approx(gravity_torque(0.8), rel=0.01)
    # What remains is the torque of the reference motion m q_r'' + d q_r', not drift:
    # its amplitude is |H(20j)| |d 20j - m 400| with H the transfer function of (27).
    H = 1.0 / abs(complex(16.0 - 400.0, 8.0 * 20.0))
    amplitude = H * abs(complex(-0.8 * 400.0, 1.0 * 20.0))
    assert np.ptp(one_link.u[sel, 0]) == pytest.approx(2 * amplitude, rel=0.05)


def test_one_link_readapts_after_the_mass_change(one_link):
    before = period_mean_effort(one_link, 0.5 - 2 * np.pi / 20)
    after = period_mean_effort(one_link, 0.55)
    assert before == pytest.approx(gravity_torque(1.0), rel=0.01)
    assert after == pytest.approx(gravity_torque(0.8), rel=0.01)


def test_flexible_joint_tuned_tracks_the_trajectory(flexible):
    assert flexible.t[-1] == pytest.approx(1.5)
    e1 = np.abs(flexible.positions[:, 0] - flexible.reference[:, 0])
    assert e1.max() <= 5e-3
    assert np.abs(flexible.u).max() <= 3.0
    assert flexible.positions[-1, 0] == pytest.approx(1.5851, abs=5e-3)


def test_flexible_joint_paper_gains_run_to_the_end(config_path):
    tr = run(config_path('flexible_joint_paper'))
    assert np.all(np.isfinite(tr.x)) and np.all(np.isfinite(tr.u))
    # Measured outcome (README): with the paper's gains the link barely moves.
    assert np.abs(tr.positions[:, 0]).max() < 0.05


def test_one_link_gains_need_the_fast_loop(config_path):
    """At 1 kHz the paper's one-link gains diverge; the runner reports it instead of crashing."""
    from adaptive_ros.config import load_experiment as load
    exp = load(config_path('one_link'), overrides={'/**': {'sample_period_ns': 1_000_000}})
    plant, reference, controller = exp.build()
    tr = run_closed_loop(plant, reference, controller, 1_000_000, 2000)
    summary = tr.summary()
    assert summary['all_finite'] is False and 0.0 < summary['diverged_at_s'] < 2.0
    assert len(tr.t_ns) < 2001 and np.all(np.isfinite(tr.positions))
