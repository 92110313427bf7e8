"""
The rigid two-link planar arm in a vertical plane (example D), written once.

    M(q) q'' + C(q, q') q' + g(q) + F_v q' = tau,   q = [shoulder, elbow],

q1 from the horizontal, q2 relative to link 1. The dynamics are linear in the base
parameters a = (alpha, beta, delta, gamma1, gamma2, fv1, fv2) of :func:`base_parameters`:

    M = [[alpha + 2 beta c2, delta + beta c2], [delta + beta c2, delta]],
    C q' = beta s2 [-q2' (2 q1' + q2'), q1'^2],
    g = [gamma1 c1 + gamma2 c12, gamma2 c12],   F_v = diag(fv1, fv2),

so that M(q) qdd + C(q, q') q' + g(q) + F_v q' = Y(q, q', qdd) a (:func:`regressor`). The plant
(:class:`TwoLinkArm`) integrates these with its true parameters; the two-link structure
builds its nominal M_hat(q) and regressor from the same functions with nominal ones.
"""

from __future__ import annotations

import math

import numpy as np

from adaptive_ros.models.base import Parameter
from adaptive_ros.models.base import Plant

#: The physical parameters of the arm and their defaults (links of 1 m and 1 kg, their
#: centres of mass at mid-length, thin-rod inertias, viscous friction 0.5 N m s/rad).
ARM_PARAMETERS = {
    'm1': Parameter(1.0, 'link 1 mass, kg'),
    'l1': Parameter(1.0, 'link 1 length, m'),
    'lc1': Parameter(0.5, 'joint 1 to the centre of mass of link 1, m'),
    'I1': Parameter(1.0 / 12.0, 'link 1 inertia about its centre of mass, kg m^2'),
    'm2': Parameter(1.0, 'link 2 mass, kg'),
    'l2': Parameter(1.0, 'link 2 length, m'),
    'lc2': Parameter(0.5, 'joint 2 to the centre of mass of link 2, m'),
    'I2': Parameter(1.0 / 12.0, 'link 2 inertia about its centre of mass, kg m^2'),
    'payload': Parameter(0.0, 'point mass at the tip of link 2, kg'),
    'fv1': Parameter(0.5, 'shoulder viscous friction, N m s/rad'),
    'fv2': Parameter(0.5, 'elbow viscous friction, N m s/rad'),
    'g': Parameter(9.81, 'gravity, m/s^2'),
}

#: The names of the base parameters, in the order of a and of the regressor's columns.
BASE_PARAMETERS = ('alpha', 'beta', 'delta', 'gamma1', 'gamma2', 'fv1', 'fv2')


def base_parameters(p: dict) -> tuple:
    """
    Return the base parameters a (7 floats) of the physical ones ``p`` (ARM_PARAMETERS).

    The payload is a point mass at the tip of link 2: it adds to link 2's mass, first
    moment and inertia about the elbow.
    """
    mp = p['payload']
    delta = p['I2'] + p['m2'] * p['lc2'] ** 2 + mp * p['l2'] ** 2
    h2 = p['m2'] * p['lc2'] + mp * p['l2']                    # first moment of link 2
    alpha = p['I1'] + p['m1'] * p['lc1'] ** 2 + (p['m2'] + mp) * p['l1'] ** 2 + delta
    return (alpha, p['l1'] * h2, delta, (p['m1'] * p['lc1'] + (p['m2'] + mp) * p['l1']) * p['g'],
            h2 * p['g'], p['fv1'], p['fv2'])


def inertia(a, q2, lib=math, c2=None) -> tuple:
    """
    Return M(q) as (M11, M12, M22) for base parameters ``a``; it depends on q2 only.

    Floats with ``lib = math``; (N,) arrays (one per trial) with ``lib = numpy``. ``c2``:
    cos q2 if the caller has it already.
    """
    if c2 is None:
        c2 = lib.cos(q2)
    return a[0] + 2.0 * a[1] * c2, a[2] + a[1] * c2, a[2]


def bias(a, q1, q2, w1, w2, lib=math) -> tuple:
    """Return C(q, q') q' + g(q) + F_v q' (2 values) at q = (q1, q2), q' = (w1, w2)."""
    s2, c12 = lib.sin(q2), lib.cos(q1 + q2)
    g2 = a[4] * c12
    return (-a[1] * s2 * w2 * (2.0 * w1 + w2) + a[3] * lib.cos(q1) + g2 + a[5] * w1,
            a[1] * s2 * w1 * w1 + g2 + a[6] * w2)


def regressor(q1: float, q2: float, w1: float, w2: float, a1: float, a2: float) -> np.ndarray:
    """
    Return Y (2, 7) with Y a = M(q) [a1, a2] + C(q, q') q' + g(q) + F_v q'.

    (a1, a2) is any acceleration (the reference's, in the structure).
    """
    s2, c2, c12 = math.sin(q2), math.cos(q2), math.cos(q1 + q2)
    return np.array([
        [a1, c2 * (2.0 * a1 + a2) - s2 * w2 * (2.0 * w1 + w2), a2, math.cos(q1), c12, w1, 0.0],
        [0.0, c2 * a1 + s2 * w1 * w1, a1 + a2, 0.0, c12, 0.0, w2],
    ])


def regressor_batch(q1, q2, w1, w2, a1, a2, c2=None) -> np.ndarray:
    """
    Return :func:`regressor` for N trials, (N, 2, 7): q, q' (N,) arrays, a1, a2 floats.

    ``c2``: cos q2 if the caller has it already (a sixth of the time is each cosine).

    The trial axis is the last in memory (a (2, 7, N) array seen as (N, 2, 7)): each entry's
    N values are contiguous, so that filling them and the products with them run on
    contiguous rows (row-major, its products cost three times as much).
    """
    s2, c12 = np.sin(q2), np.cos(q1 + q2)
    if c2 is None:
        c2 = np.cos(q2)
    Y = np.zeros((2, 7, len(q1))).transpose(2, 0, 1)     # filled entry by entry
    Y[:, 0, 0] = a1
    Y[:, 0, 1] = c2 * (2.0 * a1 + a2) - s2 * w2 * (2.0 * w1 + w2)
    Y[:, 0, 2] = a2
    Y[:, 0, 3] = np.cos(q1)
    Y[:, 0, 4] = c12
    Y[:, 0, 5] = w1
    Y[:, 1, 1] = c2 * a1 + s2 * w1 * w1
    Y[:, 1, 2] = a1 + a2
    Y[:, 1, 4] = c12
    Y[:, 1, 6] = w2
    return Y


class TwoLinkArm(Plant):
    """
    Example D: the rigid two-link arm under gravity, joints 'shoulder' and 'elbow'.

    x = [q1, q1', q2, q2'], u = [tau1, tau2]; q'' = M(q)^-1 (tau - C q' - g - F_v q').
    A parameter event (the payload, say) changes the base parameters from the next sample.
    """

    joint_names = input_joints = ('shoulder', 'elbow')
    state_size = 4
    input_size = 2
    PARAMETERS = ARM_PARAMETERS

    @staticmethod
    def derived(p):
        """Return the base parameters a of ``p`` (formed again only when an event applies)."""
        return base_parameters(p)

    @staticmethod
    def equations(t, x, u, a, lib=math):
        q1, w1, q2, w2 = x[0], x[1], x[2], x[3]
        m11, m12, m22 = inertia(a, q2, lib)
        b1, b2 = bias(a, q1, q2, w1, w2, lib)
        r1, r2 = u[0] - b1, u[1] - b2
        det = m11 * m22 - m12 * m12
        return (w1, (m22 * r1 - m12 * r2) / det, w2, (m11 * r2 - m12 * r1) / det)

    def joints(self, x):
        return np.array([x[0], x[2]]), np.array([x[1], x[3]])
