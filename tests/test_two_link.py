"""
Example D, the two-link arm (models.two_link), offline: its model, structure and figures.

The arm's equations are checked against what they must be physically (the kinetic energy
of the links, energy kept without friction and effort), the structure against the matching
it claims (with M_hat = M the nominal start gives e'' = A_c's rows exactly), the reference
against its own derivatives, and the 1 kHz run against the figures doc/examples.md states.
"""

import math

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import run_closed_loop
from adaptive_ros.models.two_link import ARM_PARAMETERS
from adaptive_ros.models.two_link import base_parameters
from adaptive_ros.models.two_link import inertia
from adaptive_ros.models.two_link import TwoLinkArm
from adaptive_ros.references.signals import PointToPoint
from adaptive_ros.structures import TwoLinkStructure
from adaptive_ros.tools.sim import steps_of
from conftest import CONFIG

#: doc/robot_rates.md (measured 2026-12-15): max |q - q_r| per joint over the whole 4 s run
#: (the largest come after the payload is added at 1 s), with the laws adapting and frozen
#: at their initial values; and at 10 kHz. Deterministic: held to rounding across machines.
FIGURES = {
    '1 kHz max |e|': [1.4913390452842012e-4, 5.827577264960748e-4],
    '1 kHz max |u|': [38.16123148717364, 16.325080744184607],
    '1 kHz frozen max |e|': [6.054016198651646e-4, 3.5443149275081187e-3],
    '1 kHz frozen final |e|': [1.1992445293795839e-4, 1.6888713343454764e-3],
    '10 kHz max |e|': [1.392929986057112e-4, 5.691745466976927e-4],
}
REL = 1e-9
DEFAULTS = {name: spec.default for name, spec in ARM_PARAMETERS.items()}


def arm_run(tmp_path, period_ns=None, frozen=False):
    path = f'{CONFIG}/two_link.yaml'
    if period_ns is not None:            # the file at another rate, nothing else changed
        text = open(path).read().replace('sample_period_ns: 1000000',
                                         f'sample_period_ns: {period_ns}')
        path = tmp_path / f'two_link_{period_ns}.yaml'
        path.write_text(text)
    exp = load_experiment(str(path))
    plant, reference, controller = exp.build()
    controller.adapting = not frozen
    return run_closed_loop(plant, reference, controller, exp.sample_period_ns,
                           steps_of(exp.duration, exp.sample_period_ns),
                           exp.supervisor(controller))


@pytest.fixture(scope='module')
def nominal(tmp_path_factory):
    return arm_run(tmp_path_factory.mktemp('arm'))


def kinetic_energy(p, q, w):
    """Sum of the links' and the payload's kinetic energies from their velocities."""
    q1, q12, w1, w12 = q[0], q[0] + q[1], w[0], w[0] + w[1]

    def point(r1, r2):            # velocity of a point r1 along link 1, then r2 along link 2
        return np.array([-r1 * math.sin(q1) * w1 - r2 * math.sin(q12) * w12,
                         r1 * math.cos(q1) * w1 + r2 * math.cos(q12) * w12])

    v1, v2, tip = point(p['lc1'], 0.0), point(p['l1'], p['lc2']), point(p['l1'], p['l2'])
    return 0.5 * (p['m1'] * v1 @ v1 + p['I1'] * w1 ** 2 + p['m2'] * v2 @ v2
                  + p['I2'] * w12 ** 2 + p['payload'] * tip @ tip)


@pytest.mark.parametrize('payload', [0.0, 0.5])
def test_inertia_is_the_links_kinetic_energy(payload):
    p = dict(DEFAULTS, payload=payload, lc1=0.4, I2=0.1, l2=0.8, lc2=0.35, m2=1.3)
    a = base_parameters(p)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, w = rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 2)
        m11, m12, m22 = inertia(a, q[1])
        M = np.array([[m11, m12], [m12, m22]])
        assert 0.5 * w @ M @ w == pytest.approx(kinetic_energy(p, q, w), rel=1e-13)


def test_without_friction_or_effort_the_arm_keeps_its_energy():
    # Coriolis and gravity terms consistent with M: E = T + gamma1 sin q1 + gamma2 sin q12
    # stays put (RK4 at 1 kHz over 2 s of swinging from 0.49 to -3.34 rad: drift 3.9e-14
    # relative, measured; a sign flipped in C q' makes it 1e-2).
    p = dict(DEFAULTS, fv1=0.0, fv2=0.0, payload=0.3)
    arm = TwoLinkArm(p, [0.3, 2.0, -0.5, -1.0], substeps=4)
    a = base_parameters(p)

    def energy(x):
        m11, m12, m22 = inertia(a, x[2])
        w = np.array([x[1], x[3]])
        return (0.5 * w @ np.array([[m11, m12], [m12, m22]]) @ w + a[3] * math.sin(x[0])
                + a[4] * math.sin(x[0] + x[2]))

    e0, q1 = energy(arm.x), []
    for _ in range(2000):
        arm.step([0.0, 0.0], 1_000_000)
        q1.append(arm.x[0])
    assert abs(energy(arm.x) - e0) <= 1e-12 * abs(e0)
    assert np.ptp(q1) > 3.0                                   # it did swing


def test_nominal_start_matches_exactly_when_the_model_is_right():
    # M_hat = M (no payload): K(0) = K_g, Phi(0) = -I, theta1_hat(0) = -a give
    # e'' = -Kp e - Kd e' at any state and reference, as the structure's docstring says.
    exp = load_experiment(f'{CONFIG}/two_link.yaml')
    _, _, controller = exp.build()
    arm = TwoLinkArm(DEFAULTS)
    st, law = controller.structure, controller.law
    Kp, Kd = -law.A_c[2, 0], -law.A_c[2, 2]
    rng = np.random.default_rng(5)
    for _ in range(20):
        q, w, ref = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 6)
        x, F, w_bar = st.evaluate(0.0, q, w, ref)
        u = controller._gained(q, law.effort(F, w_bar))
        qdd = arm.f(0.0, np.array([q[0], w[0], q[1], w[1]]), u)[[1, 3]]
        e, ed = x[:2], x[2:]
        np.testing.assert_allclose(qdd - ref[[2, 5]], -Kp * e - Kd * ed, rtol=1e-9, atol=1e-9)


def test_the_files_initial_values_are_the_nominal_model():
    exp = load_experiment(f'{CONFIG}/two_link.yaml')
    _, _, controller = exp.build()
    law, st = controller.law, controller.structure
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    np.testing.assert_array_equal(A + law.B0 @ law.initial_state.K, law.A_c)       # K_g
    np.testing.assert_array_equal(law.initial_state.Phi, -np.eye(2))
    np.testing.assert_allclose(law.initial_state.theta1_hat, -np.array(st.a_hat), rtol=1e-15)
    assert st.a_hat == base_parameters(dict(DEFAULTS, payload=0.0))


def test_point_to_point_derivatives_and_rest():
    ref = PointToPoint({'move_time': 1.5, 'hold_time': 0.5, 'cycles': 1})
    h = 1e-6
    for t in np.linspace(0.01, 3.99, 57):
        r, rp, rm = ref.sample(t), ref.sample(t + h), ref.sample(t - h)
        for j in (0, 3):
            assert (rp[j] - rm[j]) / (2 * h) == pytest.approx(r[j + 1], abs=1e-6)
            assert (rp[j + 1] - rm[j + 1]) / (2 * h) == pytest.approx(r[j + 2], abs=1e-5)
    np.testing.assert_array_equal(ref.sample(0.0), [-1, 0, 0, 1, 0, 0])
    np.testing.assert_allclose(ref.sample(1.75), [1, 0, 0, -1, 0, 0], atol=0)     # the hold
    np.testing.assert_array_equal(ref.sample(4.0), ref.sample(100.0))             # at rest
    for t in (1.5, 2.0, 3.5):            # position, velocity, acceleration continuous
        np.testing.assert_allclose(ref.sample(t - 1e-9), ref.sample(t + 1e-9), atol=1e-7)


def held(name, value):
    assert list(value) == pytest.approx(FIGURES[name], rel=REL), name


def test_tracks_within_1e_3_rad_at_1_khz_after_the_payload(nominal):
    e = np.abs(nominal.x[:, :2])
    held('1 kHz max |e|', e.max(axis=0))
    assert e.max() <= 1e-3
    held('1 kHz max |u|', np.abs(nominal.u).max(axis=0))
    assert not nominal.saturated.any() and not nominal.fault.any()
    # the largest errors come with the payload (from 1 s on), and they die out
    assert np.array_equal(e[nominal.t >= 1.0].max(axis=0), e.max(axis=0))
    assert np.abs(nominal.x[-1]).max() < 1e-7


def test_adaptation_removes_what_the_payload_leaves(nominal, tmp_path):
    frozen = arm_run(tmp_path, frozen=True)
    e, e0 = np.abs(nominal.x[:, :2]), np.abs(frozen.x[:, :2])
    held('1 kHz frozen max |e|', e0.max(axis=0))
    held('1 kHz frozen final |e|', e0[-1])    # the payload's gravity, never compensated
    assert e0.max(axis=0)[1] > 6 * e.max(axis=0)[1]
    assert np.all(e[-1] < 1e-8)


def test_at_10_khz_and_at_500_hz(tmp_path):
    held('10 kHz max |e|', np.abs(arm_run(tmp_path, 100_000).x[:, :2]).max(axis=0))
    # 500 Hz: these adaptation gains are too large for forward Euler at 2 ms; the effort
    # sits at its limits and the error grows past a radian (frozen, it tracks as at 1 kHz)
    slow = arm_run(tmp_path, 2_000_000)
    assert np.abs(slow.x[:, :2]).max() > 1.0 and slow.saturated.sum() > 100
    assert np.abs(arm_run(tmp_path, 2_000_000, frozen=True).x[:, :2]).max() < 4e-3


class ElbowFirst(TwoLinkArm):
    """The same arm, its joints and inputs listed elbow first (a driver's own order)."""

    joint_names = input_joints = ('elbow', 'shoulder')

    def joints(self, x):
        pos, vel = super().joints(x)
        return pos[::-1], vel[::-1]

    def step(self, u, dt_ns):
        super().step(np.asarray(u)[::-1], dt_ns)


class Shuffled(PointToPoint):
    """The same reference, its signals listed in another order."""

    ORDER = (5, 0, 3, 1, 4, 2)
    signals = tuple(PointToPoint.signals[i] for i in ORDER)

    def sample(self, t):
        values = super().sample(t)
        return np.asarray(values)[list(self.ORDER)]


def test_the_structure_reads_its_joints_and_signals_by_name():
    # the arm and the reference listed in orders of their own: the same run, joint by joint
    st = TwoLinkStructure()
    assert st.joint_names == st.command_joints == ('shoulder', 'elbow')
    assert (st.n, st.s, st.d, st.p, st.m) == (4, 4, 2, 7, 2)
    gain = st.input_gain(np.array([0.0, 0.4]))
    np.testing.assert_array_equal(gain, gain.T)
    assert np.all(np.linalg.eigvalsh(gain) > 0)              # sign definite, as (5) needs
    exp = load_experiment(f'{CONFIG}/two_link.yaml')
    plant, reference, controller = exp.build()
    steps = 1200                                              # across the payload at 1 s
    ours = run_closed_loop(plant, reference, controller, exp.sample_period_ns, steps)
    p = exp.nodes['plant_simulator']
    swapped = ElbowFirst({k[len('parameters.'):]: v for k, v in p.items()
                          if k.startswith('parameters.')}, p['initial_state'], p['substeps'],
                         plant.events)
    shuffled = Shuffled({k[len('parameters.'):]: v for k, v in
                         exp.nodes['reference_generator'].items()
                         if k.startswith('parameters.')})
    theirs = run_closed_loop(swapped, shuffled, exp.build()[2], exp.sample_period_ns, steps)
    assert theirs.joint_names == ('elbow', 'shoulder')
    np.testing.assert_array_equal(theirs.positions[:, ::-1], ours.positions)
    np.testing.assert_array_equal(theirs.u, ours.u)          # in command_joints order
    np.testing.assert_array_equal(theirs.x, ours.x)
    assert np.abs(ours.u[:, 0] - ours.u[:, 1]).max() > 1.0   # the two joints do differ
