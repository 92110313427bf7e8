"""
Every shipped structure matches its plant: the error dynamics are what the structure claims.

With the plant's true parameters (the structures' nominal values equal them here), at random
states, inputs and times, the error derivative ė (the structure's e differentiated along the
plant's own x' = f(t, x, u), by a fourth-order central difference) must be

    ė = A_c e + B Ĝ (K_g F + Ψ (w̄ θ1 + θ2)) + N e  (+ B u),

for constants K_g, θ1, θ2 found by least squares over all samples, with N non-zero only in
rows that B does not reach (where a printed A_c cannot be reached, as example B's), a residual
at the difference's own error, B Ĝ a positive multiple of B0, and the fitted disturbance
D0 (w̄ θ1 + θ2) entering only where B does (the matching condition of Theorem 2.1). A
structure whose regressors cannot represent its plant fails this: the flexible joint's
'diagonal' form and the paper's (38) do (doc/paper.md).
"""

import math

import numpy as np
import pytest

from adaptive_ros.config import load_experiment
from adaptive_ros.loop import index_map
from adaptive_ros.models.plants import OneLink
from adaptive_ros.structures import STRUCTURES
from conftest import CONFIG

I4 = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
B0_4 = [0.0, 0.0, 0.0, 1.0]
# name: (experiment, controller overrides, where its states and times are drawn)
CASES = {
    'van_der_pol (paper, d = 2)': ('van_der_pol', {}),
    'van_der_pol (matched, d = 1)': ('van_der_pol', {
        'parameters.disturbance_dim': 1, 'D0': [0.0, 1.0], 'Z': [0.5], 'P1': [25.0]}),
    'one_link': ('one_link', {}),
    'one_link_arm (the model a baseline knows)': ('one_link', {
        'structure': 'one_link_arm', 'P1': [1.0],
        'theta1_0': [-1.0, -1.0, -0.8660254037844386, -0.5]}),
    'flexible_joint linear': ('flexible_joint', {}),
    'flexible_joint linear_matched': ('flexible_joint', {
        'parameters.regressor': 'linear_matched', 'D0': B0_4, 'Z': [10.0], 'P2': [1.0]}),
}
INCONSISTENT = {
    'flexible_joint diagonal': ('flexible_joint', {'parameters.regressor': 'diagonal'}),
    'flexible_joint paper (38)': ('flexible_joint_paper', {}),
}
SAMPLES = 200


class RichTrajectory:
    """
    r_d, a sum of three sines, and its four derivatives.

    The paper's move keeps the second and fourth derivatives proportional within each piece
    (one frequency), so no fit could tell their coefficients apart; three frequencies can.
    """

    signals = ('r_d', 'r_d_1', 'r_d_2', 'r_d_3', 'r_d_4')
    A = (0.7, 0.3, 0.1)
    W = (1.3, 4.1, 11.0)
    PHASE = (0.2, 1.1, 2.0)

    def sample(self, t):
        out = np.zeros(5)
        for a, w, ph in zip(self.A, self.W, self.PHASE):
            for k in range(5):
                out[k] += a * w ** k * math.sin(w * t + ph + k * math.pi / 2)
        return out


def draw(rng, name, plant):
    """Return a plant state and a time."""
    n = plant.state_size
    x = rng.uniform(-2.0, 2.0, n)
    if name.startswith('flexible_joint'):
        x[[1, 3]] *= 3.0
    t = rng.uniform(0.0, 20.0)
    return x, t


def error_of(structure, plant, reference, t, x):
    pos, vel = plant.joints(x)
    idx = index_map(structure.joint_names, plant.joint_names, 'joints')
    r_idx = index_map(structure.reference_signals, reference.signals, 'signals')
    e, F, w_bar = structure.evaluate(t, pos[idx], vel[idx], reference.sample(t)[r_idx])
    return np.asarray(e, float), np.asarray(F, float), np.atleast_2d(w_bar)


def derivative(structure, plant, reference, t, x, u, h=1e-4):
    """Return d e / d t along x' = f(t, x, u) (fourth-order central difference, Richardson)."""
    f = plant.f(t, x, np.array([u]))

    def e(tau):
        return error_of(structure, plant, reference, t + tau, x + tau * f)[0]

    def central(step):
        return (e(step) - e(-step)) / (2 * step)
    return (4 * central(h / 2) - central(h)) / 3


def fit(case):
    config, overrides = case
    exp = load_experiment(f'{CONFIG}/{config}.yaml', overrides={'adaptive_controller': overrides})
    plant, reference, controller = exp.build()
    if config.startswith('flexible_joint'):
        reference = RichTrajectory()
    structure, law = controller.structure, controller.law
    G_hat = np.eye(law.m) if law.G_hat is None else np.asarray(law.G_hat, float)
    rng = np.random.default_rng(0)
    B0, D0 = law.B0, law.D0
    free = [i for i in range(law.n) if not np.any(B0[i])]    # rows B does not reach
    rows, targets, B_seen, scale = [], [], [], []
    for _ in range(SAMPLES):
        x, t = draw(rng, config, plant)
        e, F, w_bar = error_of(structure, plant, reference, t, x)
        g = derivative(structure, plant, reference, t, x, 0.0)
        B_seen.append(derivative(structure, plant, reference, t, x, 1.0) - g)
        target = g - law.A_c @ e
        for i in range(law.n):
            # unknowns: k (s), theta1 (p), theta2 (d, if estimated), N (free rows x n)
            r = [B0[i, 0] * Fj for Fj in F]
            r += list(D0[i] @ w_bar)
            if law.use_theta2:
                r += list(D0[i])
            r += [ej if i == fi else 0.0 for fi in free for ej in e]
            rows.append(r)
            targets.append(target[i])
        scale.append(np.abs(g).max())
    A, b = np.array(rows), np.array(targets)
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    residual = np.abs(A @ c - b).max() / max(scale)
    s, p, d = law.s, law.p, law.d
    theta1 = c[s:s + p]
    theta2 = c[s + p:s + p + d] if law.use_theta2 else np.zeros(d)
    print(f'{config} {overrides}: residual {residual:.3g}')
    return {'residual': residual, 'scale': max(scale), 'B': np.array(B_seen), 'B0': B0,
            'D0': D0, 'G_hat': G_hat, 'free': free, 'theta1': theta1, 'theta2': theta2,
            'structure': structure, 'plant': plant, 'reference': reference, 'config': config,
            'rng': rng}


@pytest.mark.parametrize('name', list(CASES))
def test_structure_represents_its_plant(name):
    out = fit(CASES[name])
    # the error dynamics are exactly of the claimed form (to the difference's own error)
    # measured: 1.2e-13 to 3.2e-12; a structure that misses a term: 4.6e-4 and more
    assert out['residual'] < 1e-10, out['residual']
    # B Ĝ is a constant positive multiple of B0 (the sign Theorem 2.1 needs)
    B = out['B']
    assert np.allclose(B, B[0], rtol=1e-7, atol=1e-9 * np.abs(B).max())
    BG = B[0].reshape(-1, 1) @ out['G_hat']
    gamma = float(np.linalg.lstsq(out['B0'], BG, rcond=None)[0][0, 0])
    assert gamma > 0 and np.allclose(BG, gamma * out['B0'], atol=1e-9 * np.abs(BG).max())
    # the fitted disturbance enters only where B does
    rng = np.random.default_rng(1)
    for _ in range(50):
        x, t = draw(rng, out['config'], out['plant'])
        _, _, w_bar = error_of(out['structure'], out['plant'], out['reference'], t, x)
        Dw = out['D0'] @ (w_bar @ out['theta1'] + out['theta2'])
        assert np.abs(Dw[out['free']]).max() <= 1e-9 * out['scale']


@pytest.mark.parametrize('name', list(INCONSISTENT))
def test_a_structure_that_cannot_represent_its_plant_is_caught(name):
    out = fit(INCONSISTENT[name])
    assert out['residual'] > 1e-6, out['residual']


def test_flexible_joint_theta1_is_the_derived_one():
    # The linear row's constant is the derivation's: [-K beta/IJ, -(K/I + K/J), -beta/J, -1].
    out = fit(CASES['flexible_joint linear_matched'])
    p = out['plant'].params
    I, J, K, beta = p['I'], p['J'], p['K'], p['beta']
    expected = np.array([-K * beta / (I * J), -(K / I + K / J), -beta / J, -1.0])
    # in units of the input: B Ĝ Psi = D0 with B Ĝ = B0 here, so theta1 is the term itself
    assert np.allclose(out['theta1'], expected, rtol=1e-6)


@pytest.mark.parametrize('nominal', [{}, {'m': 1.3, 'l': 0.7, 'd': 0.4, 'g': 9.81, 'phi': -0.3}])
def test_the_one_link_arm_is_its_plants_equations(nominal):
    # Y(q, q', q', q'') pi_hat is the torque (26) needs for the q'' the plant's own equations
    # give, at random states and inputs; g_hat and M_hat are its parts
    structure, plant = STRUCTURES['one_link_arm'](nominal), OneLink(nominal)
    # its nominal values are the plant's defaults (the paper's nominal robot)
    assert {k: v.default for k, v in type(structure).PARAMETERS.items()} == \
        {k: v.default for k, v in OneLink.PARAMETERS.items()}
    rng = np.random.default_rng(3)
    for _ in range(50):
        q, v, u = rng.uniform(-3.0, 3.0, 3)
        a = plant.f(0.0, np.array([q, v]), np.array([u]))[1]
        Y = structure.reference_regressor([q], [v], [v], [a])
        assert Y @ structure.theta_hat == pytest.approx([u], abs=1e-12)
        g = structure.gravity([q])
        assert g + plant.f(0.0, np.array([q, 0.0]), np.zeros(1))[1] * structure.joint_inertias() \
            == pytest.approx([0.0], abs=1e-12)
    M = plant.params['m'] * plant.params['l'] ** 2
    assert structure.inertia([0.4]).tolist() == [[M]]
    # evaluate: x = [e, e'] and M_hat w_bar pi_hat = the torque for q_r'' (the arm's form)
    q, v, q_r, q_r_dot, q_r_ddot = rng.uniform(-3.0, 3.0, 5)
    x, F, w_bar = structure.evaluate(0.0, [q], [v], [q_r, q_r_dot, q_r_ddot])
    assert x.tolist() == F.tolist() == [q - q_r, v - q_r_dot]
    torque = structure.reference_regressor([q], [v], [v], [q_r_ddot]) @ structure.theta_hat
    assert M * (w_bar @ structure.theta_hat) == pytest.approx(torque, rel=1e-14)
