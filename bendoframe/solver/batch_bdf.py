"""The variable-order BDF in balance form on a case axis: every case of one layout takes one
accepted step.

The algorithm is :class:`~bendoframe.solver.balance_bdf.BalanceBDF`'s, decision for decision,
with each case's own order, step, backward differences, tolerances, matrices, Newton
contraction rate and counts: a case's Newton iteration stops when its own test says so, a
case whose attempt fails (Newton, or the error test) retries with its own smaller step while
the others wait, and each changes its order and step as it would alone. What is shared is
the arithmetic: the balances of every iterating case are one evaluation
(:meth:`BalanceSystem.cases_balances`), the Jacobians another, and the Newton matrices
dPhi/dy + G - c dF/dy are inverted as one stacked call (numpy's ``linalg.inv``, where the
single run factorises with LAPACK's getrf; the solves are then matrix products, equal to
round-off). The backward differences of the cases at one order are updated together, a
handful of orders at most. A case whose rows overflow or whose plugin fails is found as
:class:`~bendoframe.solver.batch_engine.BatchEngine` finds it, and only its iteration fails.
"""

from __future__ import annotations

import numpy as np

from bendoframe.solver.balance_bdf import (
    _FIRST_TOL,
    _NOISE_FLOOR,
    _ROUNDOFF_TOL,
    _STALL_RATE,
    MAX_FACTOR,
    MIN_FACTOR,
    NEWTON_MAXITER,
    SAFETY,
    BalanceBDF,
)
from bendoframe.solver.batch_arithmetic import stacked_inverse
from bendoframe.solver.batch_bdf_rows import COUNTS, BDFRows, fresh_bdf_rows
from bendoframe.solver.batch_engine import BatchEngine
from bendoframe.solver.ndf import ALPHA, ERROR_CONST, GAMMA, MAX_ORDER, NDFDenseOutput, unit_rescale
from bendoframe.solver.overflow import OVERFLOWS

#: GAMMA_j for the rows j = 0 .. MAX_ORDER + 2 of a table (zero where no formula reads one)
_GAMMA_ROWS = np.concatenate([GAMMA, [0.0, 0.0]])
_ROW = np.arange(MAX_ORDER + 3)
_FIRST_ORDER_COUNT = COUNTS.index("steps_at_order_1")


def rescale_matrices(order: int, factors: np.ndarray) -> np.ndarray:
    """:func:`~bendoframe.solver.ndf.rescale_matrix` for each of ``factors``: (F, k + 1, k + 1)."""
    i = np.arange(1, order + 1)[:, None]
    j = np.arange(1, order + 1)[None, :]
    m = np.zeros((factors.size, order + 1, order + 1))
    m[:, 1:, 1:] = (i - 1 - factors[:, None, None] * j) / i
    m[:, 0] = 1.0
    return np.cumprod(m, axis=1)


class BatchBDF(BatchEngine):
    """One accepted step of every case of a group (:meth:`step`); a case whose step cannot be
    taken is reported failed with the reason, as :meth:`BalanceBDF.step` would say it."""

    #: the rows of this integrator's state
    Rows = BDFRows

    #: A group of fewer cases hands them over to runs alone, and a layout with fewer at the
    #: start runs alone: a BDF step alone is cheap (0.3 ms at degree 8), and a tick costs
    #: about 1 ms whatever its size. Measured at a fit's setting (degree 8, rtol 1e-6, one
    #: core), together against alone: near-copies of the reference drop, which stay together,
    #: 2 cases 0.48 times, 5 1.0, 6 1.15, 10 1.7, 64 4.5; a grid of nu in 3..7 and V_hat in
    #: 0.2..0.4, whose cases end apart, 6 0.85, 8 0.99, 10 1.12, 16 1.46, 64 3.44
    #: (``tests/benchmarks/batch.py bdf``).
    FEWEST = 8

    @staticmethod
    def newton_tolerance(rtol):
        """:meth:`BalanceBDF.newton_tolerance` of each case's rtol."""
        return np.maximum(10.0 * np.finfo(float).eps / rtol, np.minimum(0.03, rtol**0.25))

    # -- the cases' rows, as a fresh stepper starts and as the single run's stepper goes on --

    def fresh(self, systems: list, t, y, t_bound, rtol, atol, first_step) -> BDFRows:
        """The rows of cases starting at ``(t, y)``; the BDF starts at order 1 from a step of its
        own (``first_step`` is not used, as by a fresh :class:`BalanceBDF`)."""
        return fresh_bdf_rows(self.system, systems, t, y, t_bound, rtol, atol, self.newton_tolerance)

    @staticmethod
    def dense(c: BDFRows, b: int) -> NDFDenseOutput:
        """Case ``b``'s last step as the single run's stepper shows it."""
        k = int(c.last_order[b])
        return NDFDenseOutput(float(c.last_t[b]), float(c.last_h[b]), k, c.last_D[b, : k + 1].copy())

    def alone(self, c: BDFRows, b: int, system) -> BalanceBDF:
        """Case ``b``'s integrator as the single run's :class:`BalanceBDF`, from its row."""
        return BalanceBDF.from_state(
            system, c.t[b], c.y[b], c.t_bound[b], float(c.rtol[b]), float(c.atol[b]), h=float(c.h[b]),
            order=int(c.order[b]), equal_steps=int(c.n_equal[b]), started=bool(c.started[b]),
            table=c.table[b].copy(), volume=float(c.volume[b]),
            jacobian=(c.phi_y[b].copy(), c.force_y[b].copy()) if c.has_jac[b] else None,
            inverse=None if np.isnan(c.lu_c[b]) else (float(c.lu_c[b]), c.inv[b].copy()),
            rate=None if np.isnan(c.rate[b]) else float(c.rate[b]), fresh=bool(c.fresh[b]),
            last=self.dense(c, b) if c.has_last[b] else None, overflow=c.overflow[b])

    # -- one step of every case -----------------------------------------------------------

    def _to_bound(self, c: BDFRows, over: np.ndarray) -> None:
        """The cases ``over``, whose next step would pass t_bound, step to it (their
        differences rescaled)."""
        over = np.flatnonzero(over)
        if over.size:
            self._change_step(c, over, (c.t_bound - c.t)[over] / c.h[over])

    def _attempt(self, c: BDFRows, systems: list, P: np.ndarray, spacing, failed: dict) -> np.ndarray:
        """One try at the step of the cases ``P``: those that must try again (smaller) are returned."""
        n = c.y.shape[1]
        k, h = c.order[P], c.h[P]
        t_new = c.t[P] + h
        t_new = np.where(c.t_bound[P] - t_new < spacing[P], c.t_bound[P], t_new)
        table = c.table[P]
        pred = np.where((_ROW[None, :] <= k[:, None])[:, :, None], table, 0.0).sum(axis=1)
        alpha = np.where(c.started[P], ALPHA[k], 1.0)
        gammas = np.where((_ROW[None, :] >= 1) & (_ROW[None, :] <= k[:, None]), _GAMMA_ROWS[None, :], 0.0)
        psis = (gammas[:, None, :] @ table)[:, 0] / alpha[:, None]
        step = (t_new, pred[:, :n], pred[:, n:], psis[:, n:], psis[:, :n], h / alpha)
        scales = (self._mass_scale(c, P, step[2]),
                  c.atol[P][:, None] + c.rtol[P][:, None] * np.abs(step[1][:, self.measured]))
        converged, y_new, force, errors = self._newton(c, systems, P, step, scales)
        again = np.flatnonzero(~converged & ~c.fresh[P] & ~np.isin(np.arange(P.size), list(errors)))
        if again.size:  # a stale matrix: refresh it, same step
            c.count("newton_failures", P[again])
            c.has_jac[P[again]] = False
            sub = tuple(part[again] for part in step)
            ok, y_again, f_again, raised = self._newton(c, systems, P[again], sub, tuple(s[again] for s in scales))
            converged[again], y_new[again], force[again] = ok, y_again, f_again
            errors.update({int(again[i]): exc for i, exc in raised.items()})
        for i, exc in errors.items():
            failed[int(P[i])] = f"{type(exc).__name__} at t={c.t[P[i]]:.6g}: {exc}"
        errored = np.isin(np.arange(P.size), list(errors))
        retry = ~converged & ~errored
        c.count("newton_failures", P[retry])
        self._change_step(c, P[retry], np.full(int(retry.sum()), 0.5))
        good = np.flatnonzero(converged & ~errored)
        if not good.size:
            return P[retry]
        judged = self._judge(c, systems, P[good], tuple(part[good] for part in step), y_new[good], force[good],
                             failed)
        return np.concatenate([P[retry], judged])

    def _judge(self, c: BDFRows, systems, Q, step, y_new, force, failed: dict) -> np.ndarray:
        """The volume put back and the error test of the converged cases ``Q``: accepted ones
        step on, the others are returned with a smaller step."""
        t_new, y_pred, phi_pred, psi, _, cc = step
        k = c.order[Q]
        volume = c.volume[Q]
        if not self.conserves:  # the formulas' volume row, linear in V, with the fluxes' sum
            rows = self.volume_rows
            volume = (phi_pred - psi)[:, rows].sum(axis=1) + cc * force[:, rows].sum(axis=1)
        held, raised = self._hold([systems[q] for q in Q], t_new, y_new, volume)
        for i, exc in raised.items():
            failed[int(Q[i])] = f"{type(exc).__name__} at t={c.t[Q[i]]:.6g}: {exc}"
        if held is None:
            return Q[:0]
        y_held, phi_new = held
        error = ERROR_CONST[k] * self._norm(c, Q, phi_new - phi_pred, y_held - y_pred, phi_new, y_held)
        keep = np.setdiff1d(np.arange(Q.size), list(raised))
        Q, k, t_new, y_pred, phi_pred, y_held, phi_new, error = (
            a[keep] for a in (Q, k, t_new, y_pred, phi_pred, y_held, phi_new, error))
        bad = error > 1.0  # as alone: a NaN estimate is not a rejection
        c.count("rejected_steps", Q[bad])
        with np.errstate(divide="ignore", over="ignore"):
            shrink = np.maximum(MIN_FACTOR, SAFETY * error[bad] ** (-1.0 / (k[bad] + 1)))
        self._change_step(c, Q[bad], shrink)
        good = ~bad
        if good.any():
            self._accept(c, Q[good], t_new[good], y_held[good], y_held[good] - y_pred[good],
                         phi_new[good] - phi_pred[good], error[good])
        return Q[bad]

    def _accept(self, c: BDFRows, A, t_new, y_new, d, d_phi, error) -> None:
        """Case ``A`` takes its step: its differences updated, then its order and step chosen
        (:meth:`BalanceBDF._accept`)."""
        n = c.y.shape[1]
        k = c.order[A]
        c.counts[A, _FIRST_ORDER_COUNT + k - 1] += 1
        c.n_equal[A] += 1
        c.fresh[A], c.started[A] = False, True
        c.t[A], c.y[A] = t_new, y_new
        delta = np.concatenate([d, d_phi], axis=1)
        for order in np.unique(k):
            at = k == order
            S, table = A[at], c.table[A[at]]
            table[:, order + 2] = delta[at] - table[:, order + 1]
            table[:, order + 1] = delta[at]
            table[:, : order + 2] = np.cumsum(table[:, order + 1 :: -1], axis=1)[:, ::-1]
            c.table[S] = table
        c.has_last[A], c.last_t[A], c.last_h[A], c.last_order[A] = True, t_new, c.h[A], k
        c.last_D[A] = c.table[A, : MAX_ORDER + 1, :n]
        going = (t_new < c.t_bound[A]) & (c.n_equal[A] >= k + 1)
        if not going.any():
            return
        A, k, y, error = A[going], k[going], y_new[going], error[going]
        phi = c.table[A, 0, n:]
        norms = np.stack([np.full(A.size, np.inf), error, np.full(A.size, np.inf)], axis=1)
        lower, upper = np.flatnonzero(k > 1), np.flatnonzero(k < MAX_ORDER)
        for which, at, shift in ((0, lower, 0), (2, upper, 2)):
            if at.size:
                rows = k[at] + shift
                table = c.table[A[at], rows]
                norms[at, which] = ERROR_CONST[k[at] + shift - 1] * self._norm(
                    c, A[at], table[:, n:], table[:, :n], phi[at], y[at])
        with np.errstate(divide="ignore", over="ignore"):
            factors = norms ** (-1.0 / (k[:, None] + np.arange(3)[None, :]))
        c.order[A] = k + np.argmax(factors, axis=1) - 1
        self._change_step(c, A, np.minimum(MAX_FACTOR, SAFETY * np.max(factors, axis=1)))

    def _change_step(self, c: BDFRows, P, factor) -> None:
        """The step of the cases ``P`` times ``factor``, their differences mapped to it
        (Shampine & Reichelt's R(r) U at each case's order)."""
        if not P.size:
            return
        k = c.order[P]
        for order in np.unique(k):
            at = k == order
            S = P[at]
            ru = np.swapaxes(rescale_matrices(int(order), factor[at]) @ unit_rescale(int(order)), 1, 2)
            c.table[S, : order + 1] = ru @ c.table[S, : order + 1]
        c.h[P] = c.h[P] * factor
        c.n_equal[P] = 0

    # -- Newton ---------------------------------------------------------------------------

    def _newton(self, c: BDFRows, systems, P, step, scales):
        """Newton's iterations of the cases ``P`` from their predictors, each stopped by its own
        test (:meth:`BalanceBDF._newton`): ``(converged, y, F at the last iterate, {k: an
        exception that ends case P[k]})``. An iterate at which the balances overflow has
        diverged: that case's iteration fails (its matrices are evaluated again)."""
        t_new, y_pred, phi_pred, psi, psi_y, cc = step
        scale_m, scale_y = scales
        m, tol = P.size, c.newton_tol[P]
        sub = [systems[p] for p in P]
        y = y_pred.copy()
        converged, done = np.zeros(m, bool), np.zeros(m, bool)
        errors: dict[int, Exception] = {}
        c.count("rhs_evaluations", P)
        values, bad = self._evaluate("cases_balances", sub, t_new[:, None], y_pred[:, None])
        self._raised(c, P, bad, done, errors)
        if values is None:
            return converged, y, np.full_like(y, np.nan), errors
        phi, frame, force = (part[:, 0] for part in values)
        need = np.flatnonzero(~c.has_jac[P] & ~done)
        if need.size:
            jacobians, bad = self._evaluate("cases_jacobians", [sub[i] for i in need], t_new[need], y_pred[need])
            self._raised(c, P, {int(need[i]): exc for i, exc in bad.items()}, done, errors)
            got = need[~done[need]]
            if got.size:
                at = np.flatnonzero(~done[need])
                c.count("jacobian_evaluations", P[got])
                c.phi_y[P[got]], c.force_y[P[got]] = jacobians[0][at], jacobians[1][at]
                c.has_jac[P[got]], c.fresh[P[got]], c.lu_c[P[got]] = True, True, np.nan
        mass = c.phi_y[P] + frame
        stale = np.flatnonzero(~done & ~(c.lu_c[P] == cc))
        if stale.size:
            force_y = c.force_y[P[stale]]
            matrix = np.where(self.algebraic[None, :, None], force_y, mass[stale] - cc[stale, None, None] * force_y)
            c.inv[P[stale]] = stacked_inverse(matrix)
            c.lu_c[P[stale]], c.rate[P[stale]] = cc[stale], np.nan
            c.count("lu_decompositions", P[stale])
        inv = c.inv[P]
        norm_old, norm = np.full(m, np.nan), np.full(m, np.nan)
        for iteration in range(NEWTON_MAXITER):
            R = np.flatnonzero(~done)
            if not R.size:
                break
            c.count("newton_iterations", P[R])
            moved_y = y[R] - y_pred[R] + psi_y[R]
            residual = (cc[R, None] * force[R] - psi[R] - (phi[R] - phi_pred[R])
                        - (frame[R] @ moved_y[:, :, None])[:, :, 0])
            residual[:, self.algebraic] = -force[R][:, self.algebraic]
            dy = (inv[R] @ residual[:, :, None])[:, :, 0]
            moved = (mass[R] @ dy[:, :, None])[:, :, 0][:, self.rows]
            v = dy[:, self.measured] / scale_y[R]
            with np.errstate(over="ignore", invalid="ignore"):
                size = np.sqrt(((moved * moved).sum(axis=1) / scale_m[R] ** 2 + (v * v).sum(axis=1)) / self.norm_size)
            finite = np.isfinite(size)
            done[R[~finite]] = True  # F was not finite
            R, size = R[finite], size[finite]
            y[R] = y[R] + dy[finite]
            norm[R] = size
            self._tests(c, P, R, size, norm_old[R], tol[R], iteration, converged, done)
            going = R[~done[R]]
            if going.size:
                c.count("rhs_evaluations", P[going])
                values, bad = self._evaluate("cases_balances", [sub[g] for g in going], t_new[going][:, None],
                                             y[going][:, None])
                self._raised(c, P, {int(going[i]): exc for i, exc in bad.items()}, done, errors)
                if values is not None:
                    ok = ~done[going]
                    phi[going[ok]], frame[going[ok]], force[going[ok]] = (part[ok, 0] for part in values)
            norm_old[R] = size
        rest = np.flatnonzero(~done)  # every iteration used: accepted at the noise floor only
        converged[rest] = c.fresh[P[rest]] & (norm[rest] < _ROUNDOFF_TOL)
        return converged, y, force, errors

    @staticmethod
    def _raised(c: BDFRows, P, bad: dict, done, errors) -> None:
        """Cases whose evaluation raised are done: an overflow has diverged (its matrices are
        evaluated again and the reason kept), any other error ends the case."""
        for i, exc in bad.items():
            done[i] = True
            if isinstance(exc, OVERFLOWS):
                c.has_jac[P[i]], c.overflow[P[i]] = False, str(exc)
            else:
                errors[int(i)] = exc

    @staticmethod
    def _tests(c: BDFRows, P, R, norm, norm_old, tol, iteration: int, converged, done) -> None:
        """The convergence tests of :meth:`BalanceBDF._newton` on the cases ``R`` of ``P``."""
        a = P[R]
        fresh = c.fresh[a]
        win = norm < _NOISE_FLOOR * tol
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if iteration == 0:  # the rate last seen with this matrix may vouch for one iteration
                seen = c.rate[a]
                win |= ~np.isnan(seen) & (seen / (1.0 - seen) * norm < _FIRST_TOL * tol)
                converged[R[win]], done[R[win]] = True, True
                return
            rate = norm / norm_old
            stall = ~win & ((rate >= 1.0) | (fresh & (rate > _STALL_RATE)))
            converged[R[stall]] = norm[stall] < np.where(fresh[stall], _ROUNDOFF_TOL, tol[stall])
            done[R[stall]] = True
            going = ~win & ~stall
            seen = c.rate[a]
            c.rate[a[going]] = np.where(np.isnan(seen), rate, np.maximum(0.9 * seen, rate))[going]
            error = rate / (1.0 - rate) * norm
            win |= going & (error < tol)
            slow = going & ~win & (error * rate ** (NEWTON_MAXITER - 1 - iteration) > tol)
        converged[R[slow]] = fresh[slow] & (norm[slow] < _ROUNDOFF_TOL)
        converged[R[win]] = True
        done[R[win | slow]] = True

    # -- norms ----------------------------------------------------------------------------

    def _norm(self, c: BDFRows, Q, d_phi, d_y, phi_new, y_new) -> np.ndarray:
        """:meth:`BalanceBDF._error_norm` without its constant: the change on the balanced rows
        over their scale and on the measured entries over theirs (the larger of the last and
        the new state's sizes)."""
        n = c.y.shape[1]
        m = self.measured
        y_scale = c.atol[Q][:, None] + c.rtol[Q][:, None] * np.maximum(np.abs(c.table[Q, 0, :n][:, m]),
                                                                       np.abs(y_new[:, m]))
        masses, v = d_phi[:, self.rows], d_y[:, m] / y_scale
        scale_m = self._mass_scale(c, Q, phi_new)
        with np.errstate(over="ignore", invalid="ignore"):
            return np.sqrt(((masses * masses).sum(axis=1) / scale_m**2 + (v * v).sum(axis=1)) / self.norm_size)
