"""Sparse Jacobians by complex-step or central differences over column groups.

The semi-discrete bendotaxis system is very stiff (eigenvalues ~ (n / l)^6 / |nu|), and
a stiff integrator's Newton iteration fails unless the Jacobian is accurate to far better
than a forward difference gives: an absolute error e |lambda_max| feeds the slow modes
with a gain of the step size. Complex-step differentiation (Shampine 2007, used by the
supplement) is exact to round-off; columns that share no row are perturbed together.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

_COMPLEX_STEP = 1e-30
_CENTRAL_STEP = 6e-6  # ~ eps^(1/3), the optimum for central differences


def column_groups(pattern: sp.spmatrix) -> list[np.ndarray]:
    """Greedy colouring: groups of columns no two of which have a non-zero in the same row."""
    csc = sp.csc_matrix(pattern)
    n_rows = csc.shape[0]
    groups: list[list[int]] = []
    used: list[np.ndarray] = []
    order = np.argsort(-np.diff(csc.indptr), kind="stable")  # densest columns first
    for j in order:
        rows = csc.indices[csc.indptr[j] : csc.indptr[j + 1]]
        for g, mask in enumerate(used):
            if not mask[rows].any():
                groups[g].append(int(j))
                mask[rows] = True
                break
        else:
            mask = np.zeros(n_rows, dtype=bool)
            mask[rows] = True
            used.append(mask)
            groups.append([int(j)])
    return [np.array(sorted(g)) for g in groups]


class GroupedJacobian:
    """``jac(t, y)`` for a right-hand side with a known sparsity pattern."""

    def __init__(self, rhs: Callable, pattern: sp.spmatrix, complex_step: bool) -> None:
        self.rhs = rhs
        self.complex_step = complex_step
        coo = sp.coo_matrix(pattern)
        self.rows, self.cols = coo.row, coo.col
        self.shape = coo.shape
        self.groups = column_groups(pattern)
        self.evaluations = 0

    def __call__(self, t: float, y: np.ndarray) -> sp.csc_matrix:
        self.evaluations += 1
        values = np.empty(self.rows.size)
        for group in self.groups:
            in_group = np.isin(self.cols, group)
            r, c = self.rows[in_group], self.cols[in_group]
            if self.complex_step:
                yc = y.astype(complex)
                yc[group] += 1j * _COMPLEX_STEP
                values[in_group] = self.rhs(t, yc)[r].imag / _COMPLEX_STEP
            else:
                step = _CENTRAL_STEP * np.maximum(1.0, np.abs(y[group]))
                dy = np.zeros_like(y)
                dy[group] = step
                df = self.rhs(t, y + dy) - self.rhs(t, y - dy)
                values[in_group] = df[r] / (2.0 * dy[c])
        return sp.csc_matrix((values, (self.rows, self.cols)), shape=self.shape)
