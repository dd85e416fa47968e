"""An ODE dy/dt = f(t, y) advanced as the special case Phi = y, G = 0, F = f of the balance form.

:class:`OdeBDF` is :class:`~bendoframe.solver.balance_bdf.BalanceBDF` with the same NDF
formulas, order and step-size selection, Newton test and Jacobian policy; only what the
form changes is written here:

* every row is differential and balanced, so the Newton matrix is I - c J and a Newton
  correction moves the balanced quantities by itself;
* J is a sparse matrix (a discretiser's analytic Jacobian, or
  :class:`~bendoframe.toolkit.jacobian.GroupedJacobian` on its sparsity pattern), factorised
  by SuperLU (:func:`scipy.sparse.linalg.splu`) on J's own structure, or a dense array,
  factorised by LAPACK;
* the error is measured component by component, relative to each component's size (the
  weights of ode15s and scipy's BDF), not on one scale for all the masses.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from bendoframe.solver.balance_bdf import BalanceBDF
from bendoframe.solver.ndf import ERROR_CONST


class _AsBalance:
    """What :class:`BalanceBDF` reads of a system, for dy/dt = f: all rows differential."""

    measured = ()
    volume_rows = None
    volume_coordinate = None
    #: The volume row of the formulas gives each step's volume, w @ (y_pred - psi) + c w @ f,
    #: conserving or not: f's rows sum to zero or to the losses, so one rule serves both,
    #: and an effect of zero strength leaves every bit of the run as it was.
    conserves_volume = False
    complex_step = False

    def __init__(self, size: int) -> None:
        self.algebraic = np.zeros(size, dtype=bool)

    @staticmethod
    def masses(t: float, y: np.ndarray) -> np.ndarray:
        return y


class OdeBDF(BalanceBDF):
    """Integrates dy/dt = ``fun(t, y)`` from ``t0`` to ``t_bound`` with the Jacobian ``jac(t, y)``.

    Parameters
    ----------
    fun
        The right-hand side.
    jac
        df/dy: a sparse matrix (any format; CSC with sorted indices is used as it is) or a
        dense array.
    invariant
        Weights w of a linear functional w @ y, a drop volume, or ``None``. The formulas
        advance it exactly (kept, or following the losses that f's rows sum to), but each
        Newton solve only to its round-off, which grows with c |J| (the near-rigid
        finite-volume runs drifted by 1e-6 at steps of 1e3): after each step y is moved
        along w to where the formulas put it.
    conserves
        True when w @ y is invariant: an interpolated state is then moved onto its initial
        value too.
    """

    #: No first correction is accepted on an earlier rate: a moving-mesh Jacobian goes stale
    #: within a step (the finite-volume meniscus columns change by factors 100-1000 between
    #: the predictor and the solution), and one-iteration steps made the temporal error of
    #: the finite-volume reference at rtol 1e-6 150 rtol instead of ~30.
    first_tol = 0.0

    def __init__(self, fun: Callable, jac: Callable, t0: float, y0: np.ndarray, t_bound: float,
                 rtol: float = 1e-6, atol: float = 1e-9, invariant: np.ndarray | None = None,
                 conserves: bool = False) -> None:
        self.fun, self.jac = fun, jac
        self.invariant = None if invariant is None else np.asarray(invariant, dtype=float)
        self._invariant_norm2 = None if invariant is None else float(self.invariant @ self.invariant)
        self.conserves = conserves and invariant is not None
        self._diagonal: tuple[np.ndarray, np.ndarray] | None = None  # (indices, slots)
        super().__init__(_AsBalance(np.size(y0)), t0, y0, t_bound, rtol=rtol, atol=atol)

    def _balance(self, t: float, y: np.ndarray):
        self.nfev += 1
        return y, None, self.fun(t, y)

    def _evaluate_jacobian(self, t: float, y: np.ndarray):
        J = self.jac(t, y)
        if sp.issparse(J):
            J = sp.csc_matrix(J)
            if not J.has_sorted_indices:
                J.sort_indices()
            return J
        return np.asarray(J, dtype=float)

    def _volume_of(self, phi: np.ndarray) -> float:
        return 0.0 if self.invariant is None else float(self.invariant @ phi)

    def _restore_volume(self, t: float, y: np.ndarray, volume: float) -> tuple[np.ndarray, np.ndarray]:
        """y moved along the invariant's weights w by the least change that puts w @ y at ``volume``."""
        w = self.invariant
        if w is None:
            return y, y
        y = y + (volume - w @ y) / self._invariant_norm2 * w
        return y, y

    def project(self, y: np.ndarray) -> np.ndarray:
        return self._restore_volume(self.t, y, self._volume)[0] if self.conserves else y

    def _mass_matrix(self, frame) -> None:
        return None

    def _moved(self, mass, dy: np.ndarray) -> np.ndarray:
        return dy

    def _factorise(self, mass, c: float):
        """A solver for I - c J: SuperLU on J's structure when J is sparse, else LAPACK."""
        J = self._jacobian
        if not sp.issparse(J):
            lu, piv, info = lapack.dgetrf(np.eye(J.shape[0]) - c * J)
            if info < 0:
                raise ValueError(f"LAPACK getrf: argument {-info} is invalid")
            return lambda b: lapack.dgetrs(lu, piv, b)[0]
        slots = self._diagonal_slots(J)
        if slots is None:
            matrix = sp.csc_matrix(sp.identity(J.shape[0]) - c * J)
        else:  # I - c J on J's own structure, without sparse arithmetic
            data = -c * J.data
            data[slots] += 1.0
            matrix = sp.csc_matrix((data, J.indices, J.indptr), shape=J.shape)
        try:
            return splu(matrix).solve
        except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
            if "singular" not in str(exc):
                raise
            # c |lambda_max| beyond 1/eps: the identity is lost to rounding. A Newton failure
            # (non-finite corrections), so the step is halved, which bounds c |lambda_max|.
            return lambda b: np.full_like(b, np.nan)

    def _diagonal_slots(self, J: sp.csc_matrix) -> np.ndarray | None:
        """Where J stores its diagonal (``None`` if an entry is not stored); cached per structure."""
        if self._diagonal is not None and self._diagonal[0] is J.indices:
            return self._diagonal[1]
        cols = np.repeat(np.arange(J.shape[1]), np.diff(J.indptr))
        slots = np.flatnonzero(J.indices == cols)
        slots = slots if slots.size == J.shape[0] else None
        self._diagonal = (J.indices, slots)
        return slots

    def _residual(self, c, force, psi, phi, phi_pred, frame, y, y_pred, psi_y) -> np.ndarray:
        return c * force - psi - (y - y_pred)

    def _mass_scale(self, phi: np.ndarray) -> np.ndarray:
        return self.atol + self.rtol * np.abs(phi)

    def _norm(self, masses: np.ndarray, y: np.ndarray, scales) -> float:
        v = masses / scales[0]
        return float(np.sqrt(v @ v / v.size))

    def _error_norm(self, d_phi, d_y, phi_new, y_new, k: int) -> float:
        """RMS of the local error over atol + rtol max(|y_old|, |y_new|), component by component."""
        scale = self.atol + self.rtol * np.maximum(np.abs(self.D[0]), np.abs(y_new))
        return ERROR_CONST[k] * self._norm(d_y, d_y, (scale,))
