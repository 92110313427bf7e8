"""
Shape and definiteness checks, and the flat-array matrix notation of the YAML files.

ROS parameters hold flat arrays only, so a k x k gain is written as

* one number ``[a]``           -> a I_k,
* k numbers ``[a1, ..., ak]``  -> diag(a1, ..., ak),
* k*k numbers, row-major       -> the full matrix.
"""

from __future__ import annotations

import numpy as np


class ConfigurationError(ValueError):
    """A parameter is wrong: the message names it, what was expected and what was received."""

    def __init__(self, name: str, expected: str, received):
        self.name, self.expected, self.received = name, expected, received
        super().__init__(f"parameter '{name}': expected {expected}, received {received!r}")


def _short(value) -> str:
    a = np.asarray(value)
    return np.array2string(a, precision=4, threshold=20) if a.size else '[]'


def check_shape(name: str, value, shape: tuple) -> None:
    a = np.asarray(value)
    if a.shape != tuple(shape) or any(k < 0 for k in shape):
        raise ConfigurationError(name, f'shape {tuple(shape)}', f'shape {a.shape}')


def check_finite(name: str, value) -> None:
    a = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ConfigurationError(name, 'finite numbers', _short(a))


def check_spd(name: str, value) -> None:
    """Symmetric positive definite, tested with a Cholesky factorisation."""
    a = np.asarray(value, dtype=float)
    check_finite(name, a)
    if not np.allclose(a, a.T, rtol=1e-10, atol=1e-12 * max(1.0, np.abs(a).max())):
        raise ConfigurationError(name, 'a symmetric matrix', _short(a))
    try:
        np.linalg.cholesky(a)
    except np.linalg.LinAlgError:
        eig = np.linalg.eigvalsh(0.5 * (a + a.T))
        raise ConfigurationError(
            name, 'a positive definite matrix',
            f'{_short(a)} with smallest eigenvalue {eig.min():.4g}') from None


def check_hurwitz(name: str, value) -> None:
    a = np.asarray(value, dtype=float)
    check_finite(name, a)
    eig = np.linalg.eigvals(a)
    if np.any(eig.real >= 0.0):
        raise ConfigurationError(
            name, 'a Hurwitz matrix (every eigenvalue with negative real part)',
            f'{_short(a)} with eigenvalues {np.array2string(eig, precision=4)}')


def square_from_flat(name: str, values, k: int) -> np.ndarray:
    """Return a k x k matrix from 1, k or k*k numbers (see the module docstring)."""
    a = np.asarray(values, dtype=float).ravel()
    check_finite(name, a)
    if a.size == 1:
        return a[0] * np.eye(k)
    if a.size == k:
        return np.diag(a)
    if a.size == k * k:
        return a.reshape(k, k)
    raise ConfigurationError(name, f'1, {k} or {k * k} numbers for a {k}x{k} matrix',
                             f'{a.size} numbers')


def matrix_from_flat(name: str, values, rows: int, cols: int) -> np.ndarray:
    """Return a rows x cols matrix from rows*cols numbers, row-major."""
    a = np.asarray(values, dtype=float).ravel()
    check_finite(name, a)
    if a.size != rows * cols:
        raise ConfigurationError(name, f'{rows * cols} numbers for a {rows}x{cols} matrix, '
                                       'row-major', f'{a.size} numbers')
    return a.reshape(rows, cols)
