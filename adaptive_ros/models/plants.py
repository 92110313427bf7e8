"""The three plants of the paper's examples, as doc/paper.md gives them."""

from __future__ import annotations

import math

import numpy as np

from adaptive_ros.models.base import Parameter
from adaptive_ros.models.base import Plant


class VanDerPol(Plant):
    """
    Forced van der Pol (22) with the sign corrected (doc/paper.md).

    v'' - mu (1 - v^2) v' + v = u + q cos(omega t);  x = [v, v'], one joint.
    """

    joint_names = input_joints = ('oscillator',)
    state_size = 2
    PARAMETERS = {
        'mu': Parameter(5.0, 'nonlinear damping mu of (22)'),
        'q': Parameter(5.0, 'forcing amplitude q (unknown to the controller)'),
        'omega': Parameter(2.463, 'forcing frequency omega, rad/s'),
    }

    @staticmethod
    def equations(t, x, u, p, lib=math):
        return (x[1], p['mu'] * (1.0 - x[0] * x[0]) * x[1] - x[0] + u[0]
                + p['q'] * lib.cos(p['omega'] * t))

    def joints(self, x):
        return x[:1].copy(), x[1:2].copy()


class OneLink(Plant):
    """
    One-link rigid robot on a surface tilted by phi (26).

    q'' = -(d / m l^2) q' + u / (m l^2) - (g / l) cos(q + phi);  x = [q, q'], joint 'link'.
    """

    joint_names = input_joints = ('link',)
    state_size = 2
    PARAMETERS = {
        'm': Parameter(1.0, 'link mass, kg (the paper changes it to 0.8 at 0.5 s)'),
        'l': Parameter(1.0, 'link length, m'),
        'd': Parameter(1.0, 'viscous friction, N m s/rad'),
        'g': Parameter(9.8, 'gravity, m/s^2'),
        'phi': Parameter(math.pi / 6, 'surface tilt phi, rad (not given in the paper)'),
    }

    @staticmethod
    def equations(t, x, u, p, lib=math):
        ml2 = p['m'] * p['l'] ** 2
        return (x[1], (-p['d'] * x[1] + u[0]) / ml2
                - (p['g'] / p['l']) * lib.cos(x[0] + p['phi']))

    def joints(self, x):
        return x[:1].copy(), x[1:2].copy()


class FlexibleJoint(Plant):
    """
    Flexible-joint robot (31)-(32), physical two-inertia form.

    I th1'' + mgl sin th1 - K (th2 - th1) = 0,  J th2'' + beta th2' + K (th2 - th1) = u.
    x = [th1, th1', th2, th2'];  joints 'link' (th1) and 'motor' (th2).
    """

    joint_names = ('link', 'motor')
    input_joints = ('motor',)
    state_size = 4
    PARAMETERS = {
        'I': Parameter(0.00067478, 'link inertia, kg m^2'),
        'J': Parameter(0.007362, 'motor inertia, kg m^2'),
        'K': Parameter(3.0, 'joint stiffness, N m/rad'),
        'beta': Parameter(0.020308318, 'motor viscous friction, N m s/rad'),
        'mgl': Parameter(0.5, 'gravity torque coefficient m g l, N m'),
    }

    @staticmethod
    def equations(t, x, u, p, lib=math):
        spring = p['K'] * (x[2] - x[0])
        return (x[1], (spring - p['mgl'] * lib.sin(x[0])) / p['I'],
                x[3], (u[0] - p['beta'] * x[3] - spring) / p['J'])

    def joints(self, x):
        return np.array([x[0], x[2]]), np.array([x[1], x[3]])
