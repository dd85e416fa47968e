"""scipy's BDF with a fresh Jacobian at every step and a Newton test that tolerates round-off.

Two properties of the bendotaxis semi-discretisation defeat scipy's BDF as it stands:

* **The Newton matrix goes stale within one step.** Every cell is advected with the
  meniscus speeds (the mapping z = (x - x_-) / l, eq. S24), and those speeds are fifth
  differences at the menisci (eq. S29) with sensitivities ~ n^5 / l^8 to the nearest cells
  (~1e12 at 100 cells). At the predictor, whose cells are off by a tolerance's worth,
  dx_-/dt is off by a factor 100-1000, and so is every entry of J that holds it (the
  bilinear advection U dx/dt); a J from the last accepted state is no better, because the
  Newton matrix amplifies changes of its meniscus columns by ||(I - cJ)^-1 c dJ|| ~ 1e6.
  scipy's policy (keep J until Newton fails, then re-evaluate at the predictor) therefore
  fails and halves the step again and again. Here J and its LU are evaluated at the
  predictor and again at the first ``refreshes`` Newton iterates (all of them by
  default: full Newton). With an exact, cheap Jacobian (the finite-volume plugin's
  analytic one) Newton converges in two or three iterations and the step size is set by
  the error estimate alone.
* **The Newton corrections hit a noise floor.** The same fifth differences amplify
  round-off in the residual by ~ n^5, so the corrections stop shrinking at a level that
  grows like c n^5 (c = h / alpha_k). scipy asks them to fall below min(0.03, rtol^0.5)
  of the error tolerance, 1e-3 at rtol = 1e-6, which the noise forbids at useful step
  sizes. We accept an iterate once the estimated remaining error is below
  ``NEWTON_TOL = 0.03`` of the local error tolerance (scipy's own value for rtol >= 1e-3;
  CVODE uses 0.1) or, if the iteration stalls (rate >= 0.9), once the last correction is
  below that level: the stalled correction is then round-off, not a Newton error, and it
  is far smaller than the error the step is allowed to make.

Everything else (the NDF formulas, order and step-size selection, error estimate, dense
output) is scipy's: this class overrides only :meth:`_step_impl`.

References
----------
L. F. Shampine and M. W. Reichelt, The MATLAB ODE suite, SIAM J. Sci. Comput. 18 (1997).
A. C. Hindmarsh et al., SUNDIALS: CVODE's nonlinear solver test (NLSCOEF = 0.1).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
from scipy.integrate import BDF
from scipy.integrate._ivp.bdf import MAX_FACTOR, MAX_ORDER, MIN_FACTOR, change_D
from scipy.integrate._ivp.common import norm

#: Newton is converged when its remaining error is below this fraction of the step's
#: error tolerance (the scaled norm the error test compares with 1).
NEWTON_TOL = 0.03
#: Newton iterations per attempt before the step is halved.
NEWTON_MAXITER = 4
#: A ratio of successive corrections at or above this is a stalled iteration.
STALL_RATE = 0.9


def solve_newton(
    fun: Callable, t_new: float, y_predict: np.ndarray, c: float, psi: np.ndarray,
    refactor: Callable[[np.ndarray], Callable], scale: np.ndarray, refreshes: int,
) -> tuple[bool, int, np.ndarray, np.ndarray]:
    """Newton for BDF's ``d = c f(t_new, y_predict + d) - psi``, J refreshed at the first iterates.

    ``refactor(y)`` returns a solver for ``(I - c J(y)) x = b``; it is called at the
    predictor and then at each of the next ``refreshes`` iterates (after which J is frozen,
    as in scipy's simplified Newton). Returns ``(converged, iterations, y, d)`` with
    ``d = y - y_predict``.
    """
    y = y_predict.copy()
    d = np.zeros_like(y)
    solve = refactor(y)
    dy_norm_old = None
    for k in range(NEWTON_MAXITER):
        if 0 < k <= refreshes:
            solve = refactor(y)
            dy_norm_old = None  # a new matrix: the contraction rate starts afresh
        f = fun(t_new, y)
        if not np.all(np.isfinite(f)):
            return False, k + 1, y, d
        dy = solve(c * f - psi - d)
        dy_norm = norm(dy / scale)
        rate = None if dy_norm_old is None else dy_norm / dy_norm_old
        if rate is not None and rate >= STALL_RATE:
            # Stalled: converged only if what is left is below the Newton tolerance.
            return dy_norm < NEWTON_TOL and dy_norm_old < 10 * NEWTON_TOL, k + 1, y, d
        if rate is not None and rate ** (NEWTON_MAXITER - k) / (1 - rate) * dy_norm > NEWTON_TOL:
            return False, k + 1, y, d
        y += dy
        d += dy
        if dy_norm == 0 or (rate is not None and rate / (1 - rate) * dy_norm < NEWTON_TOL):
            return True, k + 1, y, d
        if k < refreshes and dy_norm < NEWTON_TOL:  # quadratic convergence: next is tiny
            return True, k + 1, y, d
        dy_norm_old = dy_norm
    return False, NEWTON_MAXITER, y, d


class FreshJacobianBDF(BDF):
    """:class:`scipy.integrate.BDF` re-evaluating J at the predictor on every step attempt.

    Parameters
    ----------
    jac
        The Jacobian, a callable ``jac(t, y)`` (sparse CSC or dense).
    refreshes
        How many Newton iterates after the predictor get a fresh J and LU as well (full
        Newton with the default; 0 keeps the predictor's J for the whole attempt, the
        cheaper choice when J is expensive).
    """

    def __init__(self, fun, t0, y0, t_bound, *, jac: Callable, refreshes: int = NEWTON_MAXITER, **options) -> None:
        if not callable(jac):
            raise TypeError("FreshJacobianBDF needs the Jacobian as a callable jac(t, y)")
        super().__init__(fun, t0, y0, t_bound, jac=jac, **options)
        self.refreshes = refreshes

    def _newton_solver(self, c: float, J) -> Callable[[np.ndarray], np.ndarray]:
        if sp.isspmatrix_csc(J) and J.has_sorted_indices:
            diagonal = self._diagonal_slots(J)
            if diagonal is not None:  # I - c J on J's own structure, without sparse arithmetic
                data = -c * J.data
                data[diagonal] += 1.0
                LU = self.lu(sp.csc_matrix((data, J.indices, J.indptr), shape=J.shape))
                return LU.solve
        LU = self.lu(self.I - c * J)  # counts itself in nlu
        return lambda b: self.solve_lu(LU, b)

    @staticmethod
    def _diagonal_slots(J: sp.csc_matrix) -> np.ndarray | None:
        """Where J stores its diagonal, or ``None`` if an entry is not stored."""
        cols = np.repeat(np.arange(J.shape[1]), np.diff(J.indptr))
        slots = np.flatnonzero(J.indices == cols)
        return slots if slots.size == J.shape[0] else None

    def _step_impl(self):
        t, D = self.t, self.D
        max_step = self.max_step
        min_step = 10 * np.abs(np.nextafter(t, self.direction * np.inf) - t)
        if self.h_abs > max_step:
            h_abs = max_step
            change_D(D, self.order, max_step / self.h_abs)
            self.n_equal_steps = 0
        elif self.h_abs < min_step:
            h_abs = min_step
            change_D(D, self.order, min_step / self.h_abs)
            self.n_equal_steps = 0
        else:
            h_abs = self.h_abs

        atol, rtol, order = self.atol, self.rtol, self.order
        alpha, gamma, error_const = self.alpha, self.gamma, self.error_const

        while True:
            if h_abs < min_step:
                return False, self.TOO_SMALL_STEP
            h = h_abs * self.direction
            t_new = t + h
            if self.direction * (t_new - self.t_bound) > 0:
                t_new = self.t_bound
                change_D(D, order, np.abs(t_new - t) / h_abs)
                self.n_equal_steps = 0
            h = t_new - t
            h_abs = np.abs(h)

            y_predict = np.sum(D[: order + 1], axis=0)
            scale = atol + rtol * np.abs(y_predict)
            psi = np.dot(D[1 : order + 1].T, gamma[1 : order + 1]) / alpha[order]
            c = h / alpha[order]
            def refactor(y_at: np.ndarray, t_new: float = t_new, c: float = c) -> Callable:
                self.J = self.jac(t_new, y_at)
                return self._newton_solver(c, self.J)

            try:
                converged, n_iter, y_new, d = solve_newton(
                    self.fun, t_new, y_predict, c, psi, refactor, scale, self.refreshes
                )
            except RuntimeError:  # SuperLU: I - cJ exactly singular, c |lambda_max| beyond 1/eps
                converged = False
            if not converged:
                h_abs *= 0.5
                change_D(D, order, 0.5)
                self.n_equal_steps = 0
                continue

            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            scale = atol + rtol * np.abs(y_new)
            error_norm = norm(error_const[order] * d / scale)
            if error_norm > 1:
                factor = max(MIN_FACTOR, safety * error_norm ** (-1 / (order + 1)))
                h_abs *= factor
                change_D(D, order, factor)
                self.n_equal_steps = 0
                continue
            break

        self.n_equal_steps += 1
        self.t, self.y, self.h_abs = t_new, y_new, h_abs

        # scipy's update of the differences and its order / step-size selection.
        D[order + 2] = d - D[order + 1]
        D[order + 1] = d
        for i in reversed(range(order + 1)):
            D[i] += D[i + 1]
        if self.n_equal_steps < order + 1:
            return True, None
        error_m_norm = norm(error_const[order - 1] * D[order] / scale) if order > 1 else np.inf
        error_p_norm = norm(error_const[order + 1] * D[order + 2] / scale) if order < MAX_ORDER else np.inf
        error_norms = np.array([error_m_norm, error_norm, error_p_norm])
        with np.errstate(divide="ignore"):
            factors = error_norms ** (-1 / np.arange(order, order + 3))
        delta_order = int(np.argmax(factors)) - 1
        order += delta_order
        self.order = order
        factor = min(MAX_FACTOR, safety * np.max(factors))
        self.h_abs *= factor
        change_D(D, order, factor)
        self.n_equal_steps = 0
        return True, None
