"""Fixed-step integration under a zero-order-hold input."""

from __future__ import annotations

from typing import Callable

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
