"""Fixed-step integration under a zero-order-hold input."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np


def rk4_zoh(f: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
            t: float, x: np.ndarray, u: np.ndarray, dt: float, substeps: int) -> np.ndarray:
    """Integrate x' = f(t, x, u) over [t, t + dt) with u held, by ``substeps`` RK4 steps.

    x (n,), u (m,); returns x(t + dt) (n,).
    """
    h = dt / substeps
    for i in range(substeps):
        ti = t + i * h
        k1 = f(ti, x, u)
        k2 = f(ti + 0.5 * h, x + 0.5 * h * k1, u)
        k3 = f(ti + 0.5 * h, x + 0.5 * h * k2, u)
        k4 = f(ti + h, x + h * k3, u)
        x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return x


def rk4_zoh_floats(rhs: Callable[[float, list, list], Sequence[float]],
                   t: float, x: list, u: list, dt: float, substeps: int) -> list:
    """:func:`rk4_zoh` on lists of floats, for small n where NumPy's per-call cost dominates.

    The same operations in the same order as :func:`rk4_zoh`, element by element, so
    the result is bit-for-bit the same for the same right-hand side.
    """
    h = dt / substeps
    hh, h6 = 0.5 * h, h / 6.0
    for i in range(substeps):
        ti = t + i * h
        k1 = rhs(ti, x, u)
        k2 = rhs(ti + hh, [a + hh * k for a, k in zip(x, k1)], u)
        k3 = rhs(ti + hh, [a + hh * k for a, k in zip(x, k2)], u)
        k4 = rhs(ti + h, [a + h * k for a, k in zip(x, k3)], u)
        x = [a + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
             for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4)]
    return x
