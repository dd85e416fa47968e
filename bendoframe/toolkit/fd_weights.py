"""Finite-difference weights on arbitrary stencils."""

from __future__ import annotations

from math import factorial

import numpy as np


def fd_weights(offsets: np.ndarray, derivative: int) -> np.ndarray:
    """Weights ``c`` with ``sum(c * f(x0 + offsets)) ~ f^(derivative)(x0)`` (unit spacing).

    Exact for polynomials of degree ``len(offsets) - 1``; on a stencil symmetric about
    ``x0`` the error is then of second order for every derivative used here.
    """
    offsets = np.asarray(offsets, dtype=float)
    m = len(offsets)
    if not 0 <= derivative < m:
        raise ValueError(f"a {derivative}-th derivative needs more than {m} points")
    vandermonde = np.vander(offsets, m, increasing=True).T
    target = np.zeros(m)
    target[derivative] = factorial(derivative)
    return np.linalg.solve(vandermonde, target)
