"""Fixed-step integration under a zero-order-hold input."""

from __future__ import annotations

import functools
from typing import Callable, Sequence

import numpy as np


def rk4_zoh(f: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
            t: float, x: np.ndarray, u: np.ndarray, dt: float, substeps: int) -> np.ndarray:
    """
    Integrate x' = f(t, x, u) over [t, t + dt) with u held, by ``substeps`` RK4 steps.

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


def rk4_zoh_floats(rhs: Callable[[float, Sequence[float], Sequence[float]], Sequence[float]],
                   t: float, x: Sequence[float], u: Sequence[float], dt: float,
                   substeps: int) -> list:
    """
    :func:`rk4_zoh` on floats, for small n where NumPy's per-call cost dominates.

    ``rhs(t, x, u)`` takes x as a tuple of n floats and returns n floats. The same
    operations in the same order as :func:`rk4_zoh`, element by element, so the
    result is bit-for-bit the same for the same right-hand side.
    """
    return _unrolled_rk4(len(x))(rhs, t, x, u, dt, substeps)


def rk4_zoh_rows(rhs: Callable, t: float, x: np.ndarray, u: np.ndarray, dt: float,
                 substeps: int) -> np.ndarray:
    """
    :func:`rk4_zoh_floats` for N systems at once, their states the columns of x (n, N).

    ``rhs(t, x, u)`` takes x (n, N) and u (m, N) and returns n rows (arrays (N,) or
    numbers). Each stage is one operation on the whole (n, N) array instead of one per row:
    per element the same operations in the same order as :func:`rk4_zoh_floats`, so every
    column is what that function gives for that system, bit for bit.
    """
    n, N = x.shape
    h = dt / substeps
    hh, h6 = 0.5 * h, h / 6.0

    def f(ti, xi):
        rows = rhs(ti, xi, u)
        try:            # n arrays (N,): one copy, its result checked (checking each row costs 2x)
            out = np.array(rows)
            if out.shape == (n, N) and out.dtype == np.float64:
                return out
        except ValueError:                               # numbers among the rows
            pass
        out = np.empty((n, N))
        for row, value in zip(out, rows):
            row[...] = value
        return out

    y = np.empty((n, N))
    for i in range(substeps):
        ti = t + i * h
        # the stages' sums in place, each element's operations as in rk4_zoh_floats:
        # hh * a + x is x + hh * a, and the final sum's terms are added in its order
        a = f(ti, x)
        np.multiply(a, hh, out=y)
        y += x
        b = f(ti + hh, y)
        np.multiply(b, hh, out=y)
        y += x
        c = f(ti + hh, y)
        np.multiply(c, h, out=y)
        y += x
        d = f(ti + h, y)
        b *= 2.0
        a += b
        c *= 2.0
        a += c
        a += d
        a *= h6
        a += x
        x = a
    return x


@functools.lru_cache(maxsize=None)
def _unrolled_rk4(n: int) -> Callable:
    """
    :func:`rk4_zoh_floats` for n states, its element loops written out.

    Generated once per n because on Python 3.11 a comprehension is a function call:
    the four stages' loops over n elements cost three times the arithmetic. The
    source is built from ``n`` alone.
    """
    def vec(term: Callable[[int], str]) -> str:
        return ''.join(term(i) + ', ' for i in range(n))

    def stage(h: str, k: str) -> str:             # x + h k, as rk4_zoh forms it
        return vec(lambda i: f'x{i} + {h} * {k}{i}')

    x, a, b, c, d = (vec(lambda i, v=v: f'{v}{i}') for v in 'xabcd')
    src = '\n'.join([
        'def rk4(rhs, t, x, u, dt, substeps):',
        '    h = dt / substeps',
        '    hh, h6 = 0.5 * h, h / 6.0',
        f'    {x} = x',
        '    for i in range(substeps):',
        '        ti = t + i * h',
        f'        {a} = rhs(ti, ({x}), u)',
        f'        {b} = rhs(ti + hh, ({stage("hh", "a")}), u)',
        f'        {c} = rhs(ti + hh, ({stage("hh", "b")}), u)',
        f'        {d} = rhs(ti + h, ({stage("h", "c")}), u)',
        *(f'        x{i} = x{i} + h6 * (a{i} + 2.0 * b{i} + 2.0 * c{i} + d{i})'
          for i in range(n)),
        f'    return [{x}]',
    ])
    namespace: dict = {}
    exec(compile(src, f'<rk4_zoh_floats, n={n}>', 'exec'), namespace)   # noqa: S102
    return namespace['rk4']
