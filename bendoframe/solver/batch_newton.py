"""Newton's iteration of Radau IIA's stages on a case axis, each case stopped by its own test.

The iteration of :meth:`~bendoframe.solver.balance_radau.BalanceRadau._newton` and its retries
(:meth:`~bendoframe.solver.balance_radau.BalanceRadau._solve_stages`: the start's matrices,
then the middle of the last iterate's step), for the cases of a group at once: the cases still
iterating evaluate their stage balances in one call, and a case leaves the iteration when its
own test has converged, stalled, or cannot converge in the iterations left.
"""

from __future__ import annotations

import numpy as np

from bendoframe.solver.balance_radau import _NOISE_FLOOR, _ROUNDOFF_TOL, NEWTON_MAXITER
from bendoframe.solver.batch_arithmetic import newton_norm, stage_correction
from bendoframe.solver.batch_cases import CaseRows
from bendoframe.solver.overflow import OVERFLOWS
from bendoframe.solver.radau_iia import C


class CaseNewton:
    """Mixed into :class:`~bendoframe.solver.batch_radau.BatchRadau`: its stages' Newton iteration."""

    def _solve_stages(self, c: CaseRows, systems, P, Z0):
        """Newton for the cases ``P`` with :meth:`BalanceRadau._solve_stages`'s retries (the
        start's matrices, then the middle of the last iterate's step), case by case."""
        n = P.size
        converged = np.zeros(n, bool)
        Z, dphi, forces = Z0.copy(), np.zeros_like(Z0), np.zeros_like(Z0)
        iterations = np.zeros(n, int)
        in_middle = np.zeros(n, bool)
        errors: dict[int, Exception] = {}
        active = np.arange(n)
        while active.size:
            A = P[active]
            stale = A[~(c.lu_h[A] == c.h[A])]
            if stale.size:
                self._factorise(c, stale)
            ok, Z_new, dphi_a, forces_a, n_it, raised = self._newton(c, systems, A, Z[active])
            iterations[active] += n_it
            for k, exc in raised.items():
                if exc is not None:
                    errors[int(active[k])] = exc
            converged[active[ok]] = True
            Z[active[ok]], dphi[active[ok]], forces[active[ok]] = Z_new[ok], dphi_a[ok], forces_a[ok]
            fail = ~ok
            c.count("newton_failures", A[fail])
            fail[list(raised)] = False
            again_start = fail & ~c.fresh[A]
            finite = np.all(np.isfinite(Z_new.reshape(Z_new.shape[0], -1)), axis=1)
            again_mid = fail & c.fresh[A] & ~in_middle[active] & finite
            give_up = fail & ~again_start & ~again_mid
            for mask, at in ((again_start, None), (again_mid, Z_new[again_mid])):
                if not mask.any():
                    continue
                rows = np.flatnonzero(mask)
                for k, exc in self._matrices(c, systems, A[rows], at).items():
                    if isinstance(exc, OVERFLOWS):  # a diverged iterate: the step is retried smaller
                        self._diverged(c, A[rows[k]], exc)
                    else:
                        errors[int(active[rows[k]])] = exc
                    mask[rows[k]] = False
                    give_up[rows[k]] = True
            Z[active[again_mid]] = Z_new[again_mid]
            in_middle[active[again_mid]] = True
            Z[active[give_up]], dphi[active[give_up]] = Z_new[give_up], dphi_a[give_up]
            active = active[again_start | again_mid]
        return converged, Z, dphi, forces, iterations, errors

    def _newton(self, c: CaseRows, systems, A, Z):
        """Newton's iterations of the cases ``A`` from ``Z``, each stopped by its own test (as
        :meth:`BalanceRadau._newton`): ``(converged, Z, Phi(Y) - Phi(y_n), F(Y), iterations, raised)``."""
        m, tol = A.size, c.newton_tol[A]
        t, y, h, phi = c.t[A], c.y[A], c.h[A], c.phi[A]
        mass_rows = c.mass[A][:, self.rows, :]
        scale_m = self._mass_scale(c, A, phi)
        scale_y = c.atol[A][:, None] + c.rtol[A][:, None] * np.abs(y[:, self.measured])
        Z = Z.copy()
        dphi, forces = np.zeros_like(Z), np.zeros_like(Z)
        converged, done = np.zeros(m, bool), np.zeros(m, bool)
        n_it = np.zeros(m, int)
        norm_old = np.full(m, np.nan)
        raised: dict[int, Exception] = {}
        overflowed = np.zeros(m, bool)
        sub = [systems[a] for a in A]
        for iteration in range(NEWTON_MAXITER):
            R = np.flatnonzero(~done)
            if not R.size:
                break
            n_it[R] += 1
            c.count("newton_iterations", A[R])
            c.count("rhs_evaluations", A[R], 3)
            values, bad = self._evaluate("cases_balances", [sub[r] for r in R],
                                         t[R][:, None] + h[R][:, None] * C, y[R][:, None] + Z[R])
            for k, exc in bad.items():
                if isinstance(exc, OVERFLOWS):
                    self._diverged(c, A[R[k]], exc)
                    overflowed[R[k]] = True
                else:
                    raised[int(R[k])] = exc
            if values is None:
                done[R] = True
                break
            phis, frames, f = values
            dphi[R], forces[R] = phis - phi[R][:, None], f
            a = A[R]
            dZ = stage_correction(dphi[R], frames, Z[R], self.differential, h[R], f, c.inv_real[a], c.inv_cplx[a])
            with np.errstate(over="ignore", invalid="ignore"):
                norm = newton_norm(mass_rows[R], dZ, self.measured, scale_m[R], scale_y[R], self.norm_size)
            nonfinite = ~np.isfinite(norm)
            done[R[nonfinite]] = True
            keep = R[~nonfinite]
            norm = norm[~nonfinite]
            Z[keep] = Z[keep] + dZ[~nonfinite]
            self._newton_tests(c, A, keep, norm, norm_old, tol, iteration, converged, done)
            norm_old[keep] = norm
        for k in np.flatnonzero(overflowed):
            raised[int(k)] = None  # diverged: the step is retried smaller, without the retries here
        return converged, Z, dphi, forces, n_it, raised

    def _newton_tests(self, c: CaseRows, A, keep, norm, norm_old, tol, iteration, converged, done) -> None:
        """The convergence tests of :meth:`BalanceRadau._newton` on the cases ``keep``."""
        a = A[keep]
        rate_seen = c.rate[a]
        old = norm_old[keep]
        first = np.isnan(old)
        win = norm < _NOISE_FLOOR * tol[keep]
        with np.errstate(divide="ignore", invalid="ignore"):
            win |= first & ~np.isnan(rate_seen) & (rate_seen / (1.0 - rate_seen) * norm < tol[keep])
            rate = norm / old
        stall = ~first & ~win & (rate >= 1.0)
        converged[keep[stall]] = c.fresh[a[stall]] & (norm[stall] < _ROUNDOFF_TOL)
        done[keep[stall]] = True
        going = ~first & ~win & ~stall
        new_rate = np.where(np.isnan(rate_seen), rate, np.maximum(0.9 * rate_seen, rate))
        c.rate[a[going]] = new_rate[going]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            win |= going & (rate / (1.0 - rate) * norm < tol[keep])
            slow = going & ~win & (rate ** (NEWTON_MAXITER - 1 - iteration) / (1.0 - rate) * norm > tol[keep])
        converged[keep[win]] = True
        done[keep[win | slow]] = True
