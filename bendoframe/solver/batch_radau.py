"""Radau IIA in balance form on a case axis: every case of one layout takes one accepted step.

The algorithm is :class:`~bendoframe.solver.balance_radau.BalanceRadau`'s, decision for
decision, with each case's own step, tolerances, matrices, Newton contraction rate, error
and step-size history: a case's Newton iterations stop when its own test says so, and a
case whose attempt fails retries with its own smaller step while the others wait. What is
shared is the arithmetic: the stage balances of every iterating case are one evaluation
(:meth:`BalanceSystem.cases_balances`), the Jacobians another, and the Newton matrices are
inverted as one stacked call (numpy's ``linalg.inv`` on B n x n matrices, where the single
run factorises with LAPACK's getrf; the solves are then matrix products, equal to round-off).

A balance that overflows, or a plugin that fails, in one case's rows is found by evaluating
those rows case by case; that case's iteration fails as it would alone, and the others go on.
"""

from __future__ import annotations

import numpy as np

from bendoframe.solver.balance_radau import (
    _KEEP_STEP,
    _SLOW_RATE,
    MAX_FACTOR,
    MIN_FACTOR,
    NEWTON_MAXITER,
    BalanceRadau,
)
from bendoframe.solver.batch_arithmetic import (
    error_estimate,
    error_norm,
    newton_matrices,
    stacked_inverse,
)
from bendoframe.solver.batch_cases import CaseRows, fresh_rows
from bendoframe.solver.batch_engine import BatchEngine
from bendoframe.solver.batch_newton import CaseNewton
from bendoframe.solver.radau_iia import _TO_POWERS as TO_POWERS
from bendoframe.solver.radau_iia import B, C, CollocationDense


class BatchRadau(BatchEngine, CaseNewton):
    """One accepted step of every case of a group (:meth:`step`); a case whose step cannot be
    taken is reported failed with the reason, as :meth:`BalanceRadau.step` would say it."""

    #: A group of fewer cases hands them over to runs alone (a tick of one case costs about
    #: three of its steps alone); a layout with fewer at the start runs alone.
    FEWEST = 2

    @staticmethod
    def newton_tolerance(rtol):
        """:meth:`BalanceRadau.newton_tolerance` of each case's rtol."""
        return np.maximum(10.0 * np.finfo(float).eps / rtol, np.minimum(0.03, np.sqrt(rtol)))

    #: the rows of this integrator's state
    Rows = CaseRows

    # -- the cases' rows, as a fresh stepper starts and as the single run's stepper goes on --

    def fresh(self, systems: list, t, y, t_bound, rtol, atol, first_step) -> CaseRows:
        """The rows of cases starting at ``(t, y)`` (:func:`~.batch_cases.fresh_rows`)."""
        return fresh_rows(self.system, systems, t, y, t_bound, rtol, atol, first_step, self.newton_tolerance)

    @staticmethod
    def dense(c: CaseRows, b: int) -> CollocationDense:
        """Case ``b``'s last step as the single run's stepper shows it."""
        return CollocationDense(float(c.last_t[b]), float(c.last_h[b]), c.last_y[b], c.last_Z[b])

    def alone(self, c: CaseRows, b: int, system) -> BalanceRadau:
        """Case ``b``'s integrator as the single run's :class:`BalanceRadau`, from its row."""
        nan_none = (lambda v: None if np.isnan(v) else float(v))
        last = self.dense(c, b) if c.has_last[b] else None
        return BalanceRadau.from_state(
            system, c.t[b], c.y[b], c.t_bound[b], float(c.rtol[b]), float(c.atol[b]), h=c.h[b],
            balance=(c.phi[b].copy(), c.frame[b].copy(), c.force[b].copy()), volume=float(c.volume[b]),
            jacobian=(c.phi_y[b].copy(), c.force_y[b].copy()) if c.has_jac[b] else None,
            mass=c.mass[b].copy() if c.has_jac[b] else None, lu_h=nan_none(c.lu_h[b]),
            rate=nan_none(c.rate[b]), fresh=bool(c.fresh[b]), last=last,
            history=(nan_none(c.h_old[b]), nan_none(c.error_old[b])), overflow=c.overflow[b])

    # -- one step of every case -----------------------------------------------------------

    def _to_bound(self, c: CaseRows, over: np.ndarray) -> None:
        """The cases ``over``, whose next step would pass t_bound, step to it."""
        c.h[over], c.lu_h[over] = (c.t_bound - c.t)[over], np.nan

    def _attempt(self, c: CaseRows, systems: list, P: np.ndarray, spacing, failed: dict) -> np.ndarray:
        """One try at the step of the cases ``P``: those that must try again (smaller) are returned."""
        t, y, h = c.t[P], c.y[P], c.h[P]
        Z0 = self._predicted(c, P, t[:, None] + h[:, None] * C)
        need = P[~c.has_jac[P]]
        if need.size:  # the start's matrices; balances that raise here end the run, as alone
            raised = self._matrices(c, systems, need, None)
            for k, exc in raised.items():
                failed[int(need[k])] = f"{type(exc).__name__} at t={c.t[need[k]]:.6g}: {exc}"
            if raised:
                keep = ~np.isin(P, need[list(raised)])
                P, t, y, h, Z0 = P[keep], t[keep], y[keep], h[keep], Z0[keep]
                if not P.size:
                    return P
        converged, Z, dphi, forces, n_iter, errors = self._solve_stages(c, systems, P, Z0)
        for k, exc in errors.items():
            failed[int(P[k])] = f"{type(exc).__name__} at t={t[k]:.6g}: {exc}"
        ok = converged.copy()
        ok[list(errors)] = False
        retry = ~converged
        retry[list(errors)] = False
        c.h[P[retry]] *= 0.5
        c.lu_h[P[retry]] = np.nan
        if not ok.any():
            return P[retry]
        k = np.flatnonzero(ok)
        Q = P[k]
        judged = self._judge(c, systems, Q, Z[k], dphi[k], forces[k], n_iter[k], spacing[Q], failed)
        return np.concatenate([P[retry], judged])

    def _judge(self, c: CaseRows, systems, Q, Z, dphi, forces, n_iter, spacing, failed: dict) -> np.ndarray:
        """The error test of the converged cases ``Q``: accepted ones step on, the others are
        returned with a smaller step."""
        t, h, y = c.t[Q], c.h[Q], c.y[Q]
        t_new = t + h
        t_new = np.where(c.t_bound[Q] - t_new < spacing, c.t_bound[Q], t_new)
        volume = c.volume[Q]
        if not self.conserves:
            volume = volume + h * (forces[:, :, self.volume_rows].sum(axis=2) @ B)
        sub = [systems[q] for q in Q]
        held, raised = self._hold(sub, t_new, y + Z[:, 2], volume)
        for k, exc in raised.items():
            failed[int(Q[k])] = f"{type(exc).__name__} at t={t[k]:.6g}: {exc}"
        if held is None:
            return Q[:0]
        y_new, phi_new = held
        error = self._error_norm(c, Q, Z, dphi, phi_new, y_new)
        if raised:
            keep = np.setdiff1d(np.arange(Q.size), list(raised))
            Q, Z, t, h, t_new, volume, y_new, error, n_iter = (
                a[keep] for a in (Q, Z, t, h, t_new, volume, y_new, error, n_iter))
        safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
        factor = self._predicted_factor(c, Q, error)
        bad = ~(error <= 1.0)
        c.count("rejected_steps", Q[bad])
        c.h[Q[bad]] = h[bad] * np.maximum(MIN_FACTOR, safety[bad] * factor[bad])
        c.lu_h[Q[bad]] = np.nan
        good = ~bad
        if good.any():
            self._accept(c, systems, Q[good], t_new[good], y_new[good], volume[good], Z[good], error[good],
                         safety[good] * factor[good], n_iter[good], failed)
        return Q[bad]

    def _accept(self, c: CaseRows, systems, A, t_new, y_new, volume, Z, error, grow, n_iter, failed) -> None:
        c.has_last[A], c.last_t[A], c.last_h[A], c.last_y[A] = True, c.t[A], c.h[A], c.y[A]
        c.last_Z[A] = Z
        c.last_powers[A] = TO_POWERS @ Z
        c.t[A], c.y[A], c.volume[A] = t_new, y_new, volume
        sub = [systems[a] for a in A]
        values, raised = self._evaluate("cases_balances", sub, t_new[:, None], y_new[:, None])
        c.count("rhs_evaluations", A)
        for k, exc in raised.items():  # the accepted state cannot be evaluated: the run ends there
            failed[int(A[k])] = f"{type(exc).__name__} at t={c.last_t[A[k]]:.6g}: {exc}"
        if values is None:
            return
        phi, frame, force = values
        c.phi[A], c.frame[A], c.force[A] = phi[:, 0], frame[:, 0], force[:, 0]
        c.fresh[A] = False
        going = c.t[A] < c.t_bound[A]
        refresh = (n_iter > 2) & ~np.isnan(c.rate[A]) & (c.rate[A] > _SLOW_RATE)
        factor = np.minimum(MAX_FACTOR, grow)
        c.h_old[A], c.error_old[A] = np.where(going, c.h[A], c.h_old[A]), np.where(going, error, c.error_old[A])
        c.has_jac[A[going & refresh]] = False
        change = A[going & (refresh | (factor >= _KEEP_STEP))]
        c.h[change] = c.h[change] * factor[going & (refresh | (factor >= _KEEP_STEP))]
        c.lu_h[change] = np.nan

    def _predicted_factor(self, c: CaseRows, Q, error) -> np.ndarray:
        """Gustafsson's predictive controller, as :meth:`BalanceRadau._predicted_factor`."""
        h, h_old, e_old = c.h[Q], c.h_old[Q], c.error_old[Q]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            multiplier = np.where(np.isnan(e_old), 1.0, h / h_old * (e_old / error) ** 0.25)
            out = np.minimum(1.0, multiplier) * error**-0.25
        return np.where(error == 0.0, MAX_FACTOR, out)

    # -- Newton ---------------------------------------------------------------------------

    def _predicted(self, c: CaseRows, P, times: np.ndarray) -> np.ndarray:
        """The stages the last step's collocation polynomial extrapolates to (zeros without one)."""
        Z = np.zeros((P.size, times.shape[1], c.y.shape[1]))
        have = c.has_last[P]
        if have.any():
            R = P[have]
            s = (times[have] - c.last_t[R][:, None]) / c.last_h[R][:, None]
            s0 = ((c.t[R] - c.last_t[R]) / c.last_h[R])[:, None]
            powers = np.stack([s - s0, s * s - s0 * s0, s**3 - s0**3], axis=2)
            Z[have] = powers @ c.last_powers[R]
        return Z

    def _matrices(self, c: CaseRows, systems, P, Z) -> dict[int, Exception]:
        """M = dPhi/dy + G and J = dF/dy at the step's middle, as :meth:`BalanceRadau._evaluate_matrices`;
        ``{k: exception}`` for the cases ``P[k]`` whose balances raised there (their matrices are not set)."""
        t, y, h = c.t[P], c.y[P], c.h[P]
        t_at, y_at = t.copy(), y.copy()
        frame = c.frame[P].copy()
        if Z is not None:
            t_at = t + 0.5 * h
            q = TO_POWERS @ Z
            y_at = y + 0.5 * q[:, 0] + 0.25 * q[:, 1] + 0.125 * q[:, 2]
            mid = np.ones(P.size, bool)
        else:
            mid = c.has_last[P] & (self.measured.size > 0)
            if mid.any():
                t_at[mid] = t[mid] + 0.5 * h[mid]
                inc = self._predicted(c, P[mid], t_at[mid][:, None])[:, 0]
                y_at[np.ix_(np.flatnonzero(mid), self.measured)] += inc[:, self.measured]
        sub = [systems[p] for p in P]
        raised: dict[int, Exception] = {}
        if mid.any():
            k = np.flatnonzero(mid)
            values, bad = self._evaluate("cases_balances", [sub[i] for i in k], t_at[k][:, None], y_at[k][:, None])
            c.count("rhs_evaluations", P[k])
            raised.update({int(k[i]): exc for i, exc in bad.items()})
            if values is not None:
                frame[k] = values[1][:, 0]
        values, bad = self._evaluate("cases_jacobians", sub, t_at, y_at)
        for i, exc in bad.items():
            raised.setdefault(int(i), exc)
        c.count("jacobian_evaluations", np.delete(P, list(raised)))  # counted once evaluated, as alone
        if values is None:
            return raised
        mass = values[0] + frame
        mass[:, self.algebraic, :] = 0.0
        ok = np.setdiff1d(np.arange(P.size), list(raised))
        c.mass[P[ok]], c.phi_y[P[ok]], c.force_y[P[ok]] = mass[ok], values[0][ok], values[1][ok]
        c.has_jac[P[ok]], c.fresh[P[ok]], c.lu_h[P[ok]], c.rate[P[ok]] = True, True, np.nan, np.nan
        return raised

    def _factorise(self, c: CaseRows, P) -> None:
        """The inverses of gamma M - h J and lambda M - h J (NaN where singular)."""
        real, cplx = newton_matrices(c.h[P], c.mass[P], c.force_y[P])
        c.count("lu_decompositions", P, 2)
        c.inv_real[P], c.inv_cplx[P] = stacked_inverse(real), stacked_inverse(cplx)
        c.lu_h[P], c.rate[P] = c.h[P], np.nan

    @staticmethod
    def _diverged(c: CaseRows, a: int, exc: Exception) -> None:
        """An iterate of case ``a`` overflowed: its matrices are evaluated again, its reason kept."""
        c.has_jac[a] = False
        c.overflow[a] = str(exc)

    # -- norms ----------------------------------------------------------------------------

    def _error_norm(self, c: CaseRows, Q, Z, dphi, phi_new, y_new) -> np.ndarray:
        """Hairer's estimate filtered through gamma M - h J, as :meth:`BalanceRadau._error_norm`."""
        with np.errstate(over="ignore", invalid="ignore"):
            error = error_estimate(c.h[Q], c.force[Q], dphi, Z, c.frame[Q], self.algebraic, c.inv_real[Q])
            return error_norm(error, c.mass[Q], self.rows, c.y[Q], y_new, self.measured, c.atol[Q], c.rtol[Q],
                              self._mass_scale(c, Q, phi_new), self.norm_size)
