"""The NDF/BDF formulas in backward-difference form: constants, step-size change, interpolant.

Shampine & Reichelt's numerical differentiation formulas (SIAM J. Sci. Comput. 18, 1997,
section 2; MATLAB's ode15s) of orders 1 to 5: with the backward differences ``D`` of the
solution at a constant step h, the order-k formula is

    alpha_k (y_new - y_pred) + sum_{j=1..k} gamma_j D_j = h f(y_new),
    alpha_k = (1 - kappa_k) gamma_k,  gamma_k = sum_{j=1..k} 1/j,

with the predictor y_pred = sum_{j=0..k} D_j, and local error
(kappa_k gamma_k + 1/(k+1)) (y_new - y_pred). kappa = 0 gives the BDFs; the kappa_k below
(ode15s's, zero at order 5) make the formulas a little more accurate at the same stability.
A step change h -> r h maps the differences by Shampine & Reichelt's matrices R(r) U.
"""

from __future__ import annotations

import functools

import numpy as np

MAX_ORDER = 5
KAPPA = np.array([0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0])
GAMMA = np.concatenate([[0.0], np.cumsum(1.0 / np.arange(1, MAX_ORDER + 1))])
ALPHA = (1.0 - KAPPA) * GAMMA
ERROR_CONST = KAPPA * GAMMA + 1.0 / np.arange(1, MAX_ORDER + 2)


@functools.lru_cache(maxsize=MAX_ORDER)
def unit_rescale(order: int) -> np.ndarray:
    """:func:`rescale_matrix` at factor 1 (Shampine & Reichelt's U), which every step change uses."""
    return rescale_matrix(order, 1.0)


def rescale_matrix(order: int, factor: float) -> np.ndarray:
    """Maps backward differences at step h to those at step factor * h (Shampine & Reichelt)."""
    i = np.arange(1, order + 1)[:, None]
    j = np.arange(1, order + 1)[None, :]
    m = np.zeros((order + 1, order + 1))
    m[1:, 1:] = (i - 1 - factor * j) / i
    m[0] = 1.0
    return np.cumprod(m, axis=0)


class NDFDenseOutput:
    """The interpolating polynomial of the last step, from its backward differences."""

    def __init__(self, t: float, h: float, order: int, differences: np.ndarray) -> None:
        self.t, self.h, self.order = t, h, order
        self.differences = differences

    def __call__(self, t: float) -> np.ndarray:
        k = self.order
        shifts = self.t - self.h * np.arange(k)
        factors = np.cumprod((t - shifts) / (self.h * (1.0 + np.arange(k))))
        return self.differences[0] + factors @ self.differences[1 : k + 1]
