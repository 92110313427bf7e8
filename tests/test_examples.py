"""
The paper's three examples reproduced by the offline runner (doc/paper.md).

The runs are deterministic, so each is held to the figure doc/examples.md states, measured to
more digits than it prints (FIGURES), not to a bound a few times looser: a change to a
structure, a law or a plant that moves a figure fails here.
"""

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.tools.sim import steps_of

#: What doc/examples.md states, to the digits measured.
#: The relative tolerance covers libm differences between machines, nothing more: dropping
#: sin q from the one-link regressor moves its max |e| by 9e-7 relative.
FIGURES = {
    'vdp |x(60 s)|': 1.584028038228887e-4,
    'vdp max |u|': 6.806986440574662,
    'vdp Phi theta1_hat': -5.002096410997559,
    'vdp open-loop Lyapunov exponent': 0.015378334772,
    'one_link max |e|': 2.0425135941925816e-4,
    'one_link max |e| after 0.5 s': 1.581813531954298e-4,
    'one_link max |u|': 67.79643490844548,
    'flexible max |e1|': 1.0875304614330616e-3,
    'flexible max |u|': 0.7802576458876499,
    'flexible theta1(1.5 s)': 1.5840940280711175,
    'paper gains max |e1|': 1.585178287601094,
    'paper gains max |u|': 2.640539329332599e-4,
}
REL = 1e-9


def held(name, value):
    assert value == pytest.approx(FIGURES[name], rel=REL), name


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
    held('vdp |x(60 s)|', np.linalg.norm(vdp.x[-1]))
    held('vdp max |u|', np.abs(vdp.u).max())
    # and it keeps falling: the last 10 s end lower than they start
    last = np.linalg.norm(vdp.x[vdp.t >= 50.0], axis=1)
    assert last[-1] < last[0]


def test_van_der_pol_learns_to_cancel_the_forcing(vdp):
    names = vdp.state_names
    Phi = vdp.adaptive[-1, [names.index('Phi_0_0'), names.index('Phi_0_1')]]
    theta1 = vdp.adaptive[-1, [names.index('theta1_hat_0'), names.index('theta1_hat_1')]]
    held('vdp Phi theta1_hat', Phi @ theta1)          # -q = -5: the forcing cancelled


def test_van_der_pol_open_loop_is_chaotic_not_regulated(config_path):
    # Bounded, never settling, and with a positive largest Lyapunov exponent: a neighbour 1e-8
    # away, renormalised every second (Benettin's method), separates on average over 300 s at a
    # rate held to the figure measured (0.0154 /s: small, so a run from x(0) + 1e-9 needs some
    # 1 400 s to part to the attractor's size; 60 s show no more than 50 times).
    exp = load_experiment(config_path('van_der_pol'))
    a, b = exp.build()[0], exp.build()[0]
    d0 = 1e-8
    b.x = a.x + np.array([d0, 0.0])
    logs, peak = [], 0.0
    for _ in range(300):
        for _ in range(1000):
            a.step([0.0], exp.sample_period_ns)
            b.step([0.0], exp.sample_period_ns)
            peak = max(peak, abs(a.x[0]))
        d = np.linalg.norm(b.x - a.x)
        logs.append(np.log(d / d0))
        b.x = a.x + (b.x - a.x) * d0 / d
    assert 2.0 < peak < 20.0 and np.all(np.isfinite(a.x))
    assert np.mean(logs) == pytest.approx(FIGURES['vdp open-loop Lyapunov exponent'], rel=1e-3)
    assert np.mean(logs) > 0.0
    assert np.linalg.norm(a.x) > 0.5             # not regulated


def test_one_link_tracks_the_reference_model(one_link):
    e1 = np.abs(one_link.x[:, 0])
    assert one_link.t[-1] == pytest.approx(2.0)
    held('one_link max |e|', e1.max())
    held('one_link max |e| after 0.5 s', e1[one_link.t > 0.5].max())   # after the mass change
    held('one_link max |u|', np.abs(one_link.u).max())      # the 68 N m peak while adapting
    assert np.argmax(np.abs(one_link.u)) < np.searchsorted(one_link.t, 0.2)


def period_mean_effort(tr, start):
    """Effort averaged over one period of r = sin(20 t): the reference motion averages out."""
    sel = (tr.t >= start) & (tr.t < start + 2 * np.pi / 20)
    return tr.u[sel, 0].mean()


def gravity_torque(m, phi=np.pi / 6, g=9.8, length=1.0):
    return m * g * length * np.cos(phi)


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
    held('flexible max |e1|', e1.max())
    held('flexible max |u|', np.abs(flexible.u).max())
    held('flexible theta1(1.5 s)', flexible.positions[-1, 0])   # the move ends at 1.5851


def test_flexible_joint_paper_gains_run_to_the_end(config_path):
    tr = run(config_path('flexible_joint_paper'))
    assert np.all(np.isfinite(tr.x)) and np.all(np.isfinite(tr.u))
    # Measured outcome (doc/examples.md): with the paper's gains the link barely moves.
    held('paper gains max |e1|', np.abs(tr.positions[:, 0] - tr.reference[:, 0]).max())
    held('paper gains max |u|', np.abs(tr.u).max())


@pytest.mark.parametrize('dt_ns, fault_at',
                         [(1_000_000, 0.027), (500_000, 0.0365), (200_000, 0.0788)],
                         ids=['1 kHz', '2 kHz', '5 kHz'])
def test_one_link_gains_need_the_fast_loop(config_path, dt_ns, fault_at):
    # At 1, 2 and 5 kHz the paper's one-link gains blow up (at the samples measured): the
    # supervisor latches a fault on the non-finite effort, as the node does, and the runner goes on
    # with zero effort instead of crashing.
    exp = load_experiment(config_path('one_link'),
                          overrides={'/**': {'sample_period_ns': dt_ns}})
    plant, reference, controller = exp.build()
    steps = int(2e9 / dt_ns)
    tr = run_closed_loop(plant, reference, controller, dt_ns, steps)
    summary = tr.summary()
    assert summary['all_finite'] is False
    assert summary['fault_at_s'] == pytest.approx(fault_at, abs=dt_ns * 1e-9 / 2)
    k = int(np.argmax(tr.fault))
    assert tr.fault[k:].all() and not tr.fault[:k].any()
    assert np.all(tr.u[k:] == 0.0) and np.all(np.isnan(tr.x[k:]))
    assert len(tr.t_ns) == steps + 1 and np.all(np.isfinite(tr.positions))


def test_one_link_smaller_adaptation_gains_alone_do_not_cure_1_khz(config_path):
    # doc/examples.md: Y and Z a hundred times smaller still blow up at 1 kHz (a fault at
    # 0.068 s, later
    # than the paper's gains at 0.027 s).
    exp = load_experiment(config_path('one_link'), overrides={
        '/**': {'sample_period_ns': 1_000_000},
        'adaptive_controller': {'Y': [60.0], 'Z': [80.0]}})
    plant, reference, controller = exp.build()
    summary = run_closed_loop(plant, reference, controller, 1_000_000, 2000).summary()
    assert summary['all_finite'] is False
    assert summary['fault_at_s'] == pytest.approx(0.068, abs=5e-4)
