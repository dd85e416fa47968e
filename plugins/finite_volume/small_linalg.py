"""Closed-form 2 x 2 solves for the ghost closure (cheaper than LAPACK for one tiny system).

Cramer's rule is holomorphic, so complex-step differentiation passes through it.
"""

from __future__ import annotations

import numpy as np


def solve_2x2(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``x`` with ``M @ x = b`` for a 2 x 2 ``M`` and ``b`` of shape (2,) or (2, k)."""
    a, p, q, d = M[0, 0], M[0, 1], M[1, 0], M[1, 1]
    det = a * d - p * q
    if det == 0:
        raise np.linalg.LinAlgError("the meniscus conditions do not determine the ghost points")
    return np.stack([d * b[0] - p * b[1], a * b[1] - q * b[0]]) / det
