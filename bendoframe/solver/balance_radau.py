"""Radau IIA (order 5) for systems in balance form, d Phi(y)/dt + G(y) dy/dt = F(y), some
rows algebraic (0 = F(y)).

The collocation conditions are applied to the balanced quantities, as
:mod:`bendoframe.solver.balance_bdf` applies its formulas: with the stages Y_i = y_n + Z_i
at t_n + c_i h (:mod:`bendoframe.solver.radau_iia`),

    sum_j (A^-1)_ij (Phi(Y_j) - Phi(y_n)) + G(Y_i) sum_j (A^-1)_ij Z_j = h F(Y_i),  i = 1, 2, 3,

on the differential rows and F(Y_i) = 0 on the algebraic ones; y_{n+1} = Y_3. The left side
is linear in the Phi differences and A^-1 is invertible, so a volume whose F rows sum to
zero is kept by every stage (to the Newton tolerance, then put back to round-off as in
BalanceBDF); with losses it follows the budget h sum_j B_j (sum of F(Y_j)).

Newton is simplified (Hairer & Wanner's RADAU5): one matrix pair M = dPhi/dy + G and
J = dF/dy, evaluated at the predicted middle of a step (the walls' response changes by tens
of percent over a step of the relaxation, and the middle halves the mismatch), serves the
three stages and is kept while Newton contracts fast; the 3n system splits through the
eigenvectors of A^-1 into one real and one complex n x n system, gamma M - h J and
lambda M - h J. The local error is Hairer's estimate, (gamma M - h J)^-1 (h F(y_n) +
sum_i E_i (Phi(Y_i) - Phi(y_n) + G(y_n) Z_i)), measured like BalanceBDF's on the masses and
``system.measured``; the step size follows Gustafsson's predictive controller.

Against the variable-order BDF: every step is of order 5 and L-stable, so the flat walls'
start-up and the relaxation are crossed in a few dozen steps rather than a few hundred,
and the per-step overhead of a Python integrator (events, record, volume) is paid that
many fewer times (docs/integrator.md, docs/performance.md).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import lapack

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.solver.balance_norms import BalanceNorms
from bendoframe.solver.overflow import OVERFLOWS, OverflowingIterates
from bendoframe.solver.radau_iia import (
    A_INV,
    FROM_EIGEN,
    GAMMA,
    LAMBDA,
    TO_EIGEN,
    B,
    C,
    CollocationDense,
    E,
)
from bendoframe.solver.volume_hold import HoldsVolume

NEWTON_MAXITER = 6
MIN_FACTOR, MAX_FACTOR = 0.2, 10.0
_KEEP_STEP = 1.2  # a step growth below this keeps the factorised matrices (RADAU5's quot2)
_SLOW_RATE = 1e-3  # a Newton that needed more than two iterations at a rate above this refreshes J
_NOISE_FLOOR = 1e-2  # a Newton correction this far below the tolerance has converged
_ROUNDOFF_TOL = 0.5  # with a fresh J, a stalled Newton is accepted below this (ode15s's tolerance)


class BalanceRadau(BalanceNorms, HoldsVolume, OverflowingIterates):
    """Integrates a :class:`~bendoframe.interfaces.balance.BalanceSystem` from ``t0`` to ``t_bound``."""

    def __init__(self, system: BalanceSystem, t0: float, y0: np.ndarray, t_bound: float,
                 rtol: float = 1e-6, atol: float = 1e-9, first_step: float | None = None) -> None:
        self.system = system
        self.t, self.y = float(t0), np.array(y0, dtype=float)
        self.t_bound = float(t_bound)
        self._measure_on(system, rtol, atol)
        self._differential = (~self.algebraic).astype(float)  # 0 on the algebraic rows
        self.status = "running"
        self.nfev = self.njev = self.nlu = 0
        self.rejected_steps = self.newton_failures = self.newton_iterations = 0
        self.newton_tol = self.newton_tolerance(rtol)
        self.phi, self.frame, self.force = self._balance(self.t, self.y)
        self._volume = self._volume_of(self.phi)
        # a run that goes on in another system of the same motion (a new resolution) goes on
        # with its step; a fresh start grows from one tolerance unit of change
        self.h = self._first_step() if first_step is None else min(first_step, self.t_bound - self.t)
        self._jacobian = self._matrices = self._lu = None
        self._fresh = False  # the matrices were evaluated for this step
        self._rate: float | None = None  # Newton's last contraction rate with these matrices
        self._last: CollocationDense | None = None
        self._h_old = self._error_old = None

    @classmethod
    def from_state(cls, system: BalanceSystem, t: float, y: np.ndarray, t_bound: float, rtol: float, atol: float,
                   *, h: float, balance: tuple, volume: float, jacobian: tuple | None, mass: np.ndarray | None,
                   lu_h: float | None,
                   rate: float | None, fresh: bool, last: CollocationDense | None,
                   history: tuple[float | None, float | None], overflow: str | None) -> BalanceRadau:
        """The integrator part-way through a run, from the state another integrator of this
        algorithm kept (a batch handing one case over): its time, state, next step,
        tolerances, balance ``(Phi, G, F)`` at ``(t, y)``, volume, matrices ``(dPhi/dy, dF/dy)``
        and the Newton mass matrix M made with them, the step their factorisations are for, Newton's rate, the last step's polynomial,
        the controller's last step and error, and what overflowed last. Nothing is evaluated
        but the factorisations the state had."""
        self = cls.__new__(cls)
        self.system, self.t, self.y, self.t_bound = system, float(t), np.array(y, dtype=float), float(t_bound)
        self._measure_on(system, rtol, atol)
        self._differential = (~self.algebraic).astype(float)
        self.status = "running"
        self.nfev = self.njev = self.nlu = 0
        self.rejected_steps = self.newton_failures = self.newton_iterations = 0
        self.newton_tol = self.newton_tolerance(rtol)
        self.phi, self.frame, self.force = balance
        self._volume, self.h, self._fresh, self._rate, self._last = volume, float(h), fresh, rate, last
        self._h_old, self._error_old = history
        self._overflow = overflow
        self._jacobian = self._matrices = self._lu = None
        if jacobian is not None:
            self._jacobian = jacobian
            self._matrices, self._mass_rows = (mass, jacobian[1]), mass[self._rows]
            if lu_h is not None:
                self._lu = (lu_h, *self._factorise(lu_h))
                self.nlu -= 2  # the state had them: counted where they were made
        return self

    @staticmethod
    def newton_tolerance(rtol: float) -> float:
        """The Newton tolerance of scipy's Radau (Hairer & Wanner's): a fraction of the local
        error scale that shrinks as rtol**0.5."""
        return max(10.0 * np.finfo(float).eps / rtol, min(0.03, rtol**0.5))

    def _balance(self, t: float, y: np.ndarray):
        self.nfev += 1
        return self.system.balance(t, y)

    # -- one step -------------------------------------------------------------------------

    def step(self) -> str | None:
        """One accepted step, or status ``failed`` with the reason."""
        t, y = self.t, self.y
        spacing = 10.0 * math.ulp(t)
        if self.h > self.t_bound - t:
            self.h, self._lu = self.t_bound - t, None
        while True:
            h = self.h
            if h < spacing:
                return self._too_small()
            Z0 = np.zeros((3, y.size)) if self._last is None else self._last.increments(t, t + h * C)
            if self._jacobian is None:
                self._evaluate_matrices(t, y, h)
            try:
                converged, Z, dphi, forces, n_iter = self._solve_stages(t, y, h, Z0)
            except OVERFLOWS as exc:  # the balances overflow at an iterate: diverged
                self.newton_failures += 1
                self._diverged(exc)
                converged = False
            if not converged:
                self.h, self._lu = 0.5 * h, None
                continue
            t_new = t + h
            if self.t_bound - t_new < spacing:
                t_new = self.t_bound
            volume = (self._volume if self.system.conserves_volume
                      else self._volume + h * float(B @ [self._volume_of(f) for f in forces]))
            y_new, phi_new = self._restore_volume(t_new, y + Z[2], volume)
            error = self._error_norm(h, Z, dphi, phi_new, y, y_new)
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            if error > 1.0:
                self.rejected_steps += 1
                self.h, self._lu = h * max(MIN_FACTOR, safety * self._predicted_factor(h, error)), None
                continue
            break
        self._accept(t, h, t_new, y, y_new, volume, Z, error, safety, n_iter)
        return None

    def _accept(self, t, h, t_new, y, y_new, volume, Z, error, safety, n_iter) -> None:
        self._last = CollocationDense(t, h, y, Z)
        self.t, self.y, self._volume = t_new, y_new, volume
        self.phi, self.frame, self.force = self._balance(t_new, y_new)
        self._fresh = False
        if self.t >= self.t_bound:
            self.status = "finished"
            return
        refresh = n_iter > 2 and self._rate is not None and self._rate > _SLOW_RATE
        factor = min(MAX_FACTOR, safety * self._predicted_factor(h, error))
        self._h_old, self._error_old = h, error
        if refresh:
            self._jacobian = None
        if refresh or factor >= _KEEP_STEP:
            self.h, self._lu = h * factor, None

    def _predicted_factor(self, h: float, error: float) -> float:
        """Gustafsson's predictive controller (RADAU5, scipy's Radau): error^(-1/4), and no more
        than the last two errors and steps extrapolate to."""
        if error == 0.0:
            return MAX_FACTOR
        multiplier = 1.0 if self._error_old is None else h / self._h_old * (self._error_old / error) ** 0.25
        return min(1.0, multiplier) * error ** -0.25

    # -- Newton --------------------------------------------------------------------------

    def _evaluate_matrices(self, t: float, y: np.ndarray, h: float, Z: np.ndarray | None = None) -> None:
        """M = dPhi/dy + G and J = dF/dy in the middle of the step: given a Newton iterate
        ``Z``, at the middle of its collocation polynomial; else at the step's start with
        the measured entries (the positions) moved to where the last step's polynomial puts
        them at mid-step (the others, pressures whose fast modes that extrapolation cannot
        follow, stay at the start). At the first step, at the start."""
        if Z is not None:
            t_at = t + 0.5 * h
            y_at = CollocationDense(t, h, y, Z)(t_at)
            frame = self._balance(t_at, y_at)[1]
        elif self._last is not None and self.measured.size:
            t_at, y_at = t + 0.5 * h, y.copy()
            y_at[self.measured] += self._last.increments(t, np.array([t_at]))[0, self.measured]
            frame = self._balance(t_at, y_at)[1]
        else:
            t_at, y_at, frame = t, y, self.frame
        self._jacobian = self.system.balance_jacobian(t_at, y_at)
        self.njev += 1
        phi_y, force_y = self._jacobian
        mass = phi_y + frame
        mass[self.algebraic] = 0.0  # those rows are F = 0 alone
        self._matrices = (mass, force_y)
        self._mass_rows = mass[self._rows]  # M on the balanced rows, which the norms measure
        self._fresh, self._lu, self._rate = True, None, None

    def _factorise(self, h: float):
        """LU of gamma M - h J and lambda M - h J (-h J on the algebraic rows, where M is zero)."""
        mass, force_y = self._matrices
        stiff = h * force_y
        real = GAMMA * mass - stiff
        cplx = LAMBDA * mass - stiff
        self.nlu += 2
        lu_r, piv_r, info_r = lapack.dgetrf(real)
        lu_c, piv_c, info_c = lapack.zgetrf(cplx)
        if info_r < 0 or info_c < 0:
            raise ValueError(f"LAPACK getrf: argument {-min(info_r, info_c)} is invalid")
        return (lu_r, piv_r), (lu_c, piv_c)

    def _stage_balances(self, t: float, h: float, Y: np.ndarray):
        self.nfev += 3
        return self.system.balances(t + h * C, Y)

    def _solve_stages(self, t: float, y: np.ndarray, h: float, Z0: np.ndarray):
        """Newton from the predictor ``Z0``, with the matrices kept from earlier steps; if it
        fails, again with the matrices of the step's start; if that fails, once more from
        its last iterate with the matrices evaluated in the middle of that iterate's step:
        where the walls' response changes fast (a front near the free end) the start's
        matrices contract too slowly however small the step, and the middle halves their
        mismatch. ``(converged, Z, Phi(Y) - Phi(y_n), F(Y), iterations)``."""
        iterations, Z, in_the_middle = 0, Z0, False
        while True:
            if self._lu is None or self._lu[0] != h:  # the contraction rate seen belongs to the old h
                self._lu, self._rate = (h, *self._factorise(h)), None
            converged, Z_new, dphi, forces, n_iter = self._newton(t, y, h, Z)
            iterations += n_iter
            if converged:
                return True, Z_new, dphi, forces, iterations
            self.newton_failures += 1
            if not self._fresh:
                self._evaluate_matrices(t, y, h)
            elif not in_the_middle and np.all(np.isfinite(Z_new)):
                self._evaluate_matrices(t, y, h, Z_new)
                Z, in_the_middle = Z_new, True
            else:
                return False, Z_new, dphi, forces, iterations

    def _newton(self, t: float, y: np.ndarray, h: float, Z: np.ndarray):
        """Solve the stage equations from the predictor ``Z``: ``(converged, Z, Phi(Y) -
        Phi(y_n), F(Y), iterations)``, the last two at the last iterate but one.

        Convergence is judged on the stages' change of masses, M dZ, and of the measured
        entries (pressure modes that carry no mass are ill-determined while they relax);
        as in RADAU5 the rate last seen with these matrices may vouch for one iteration,
        and an iteration that cannot converge within ``NEWTON_MAXITER`` is abandoned early.
        """
        _, (lu_r, piv_r), (lu_c, piv_c) = self._lu
        n = y.size
        scales = (self._mass_scale(self.phi), self._scale(y[self.measured]))
        norm_old = None
        for iteration in range(NEWTON_MAXITER):
            self.newton_iterations += 1
            phis, frames, forces = self._stage_balances(t, h, y + Z)
            dphi = phis - self.phi
            change = A_INV @ dphi + np.matmul(frames, (A_INV @ Z)[:, :, None])[:, :, 0]
            transformed = TO_EIGEN @ (change * self._differential - h * forces)
            w = np.empty((3, n))
            w[0] = lapack.dgetrs(lu_r, piv_r, -transformed[0])[0]
            w_cplx = lapack.zgetrs(lu_c, piv_c, -(transformed[1] + 1j * transformed[2]))[0]
            w[1], w[2] = w_cplx.real, w_cplx.imag
            dZ = FROM_EIGEN @ w
            norm = self._stages_norm(self._mass_rows @ dZ.T, dZ, scales)
            if not math.isfinite(norm):  # F was not finite
                return False, Z, dphi, forces, iteration + 1
            Z = Z + dZ
            if norm < _NOISE_FLOOR * self.newton_tol:
                return True, Z, dphi, forces, iteration + 1
            if norm_old is None:
                if self._rate is not None and self._rate / (1.0 - self._rate) * norm < self.newton_tol:
                    return True, Z, dphi, forces, iteration + 1
            else:
                rate = norm / norm_old
                if rate >= 1.0:  # corrections that stop shrinking: round-off, if they are this small
                    return self._fresh and norm < _ROUNDOFF_TOL, Z, dphi, forces, iteration + 1
                self._rate = rate if self._rate is None else max(0.9 * self._rate, rate)
                if rate / (1.0 - rate) * norm < self.newton_tol:
                    return True, Z, dphi, forces, iteration + 1
                if rate ** (NEWTON_MAXITER - 1 - iteration) / (1.0 - rate) * norm > self.newton_tol:
                    return False, Z, dphi, forces, iteration + 1  # too slow in the iterations left
            norm_old = norm
        return False, Z, dphi, forces, NEWTON_MAXITER

    def _stages_norm(self, moved: np.ndarray, dZ: np.ndarray, scales: tuple[float, np.ndarray]) -> float:
        """RMS over the three stages of :meth:`_norm` (``moved`` holds M dZ_i of the balanced
        rows in its columns). The sums of squares are BLAS dot products: a diverging iterate
        gives an infinite norm, which fails the iteration, without an overflow warning."""
        v = dZ[:, self.measured] / scales[1]
        return math.sqrt((float(np.vdot(moved, moved)) / scales[0] ** 2 + float(np.vdot(v, v))) / (3 * self._norm_size))

    def _error_norm(self, h, Z, dphi, phi_new, y, y_new) -> float:
        """Hairer's estimate of the local error, filtered through gamma M - h J (so that stiff
        components do not inflate it), measured on the masses and the measured entries."""
        _, (lu_r, piv_r), _ = self._lu
        mass, _ = self._matrices
        rhs = h * self.force + E @ (dphi + Z @ self.frame.T)
        rhs[self.algebraic] = h * self.force[self.algebraic]
        error = lapack.dgetrs(lu_r, piv_r, rhs)[0]
        m = self.measured
        y_scale = self.atol + self.rtol * np.maximum(np.abs(y[m]), np.abs(y_new[m]))
        return self._norm(mass @ error, error, (self._mass_scale(phi_new), y_scale))

    # -- what the stepper shows ------------------------------------------------------------

    def dense_output(self) -> CollocationDense:
        return self._last

    def counts(self) -> dict[str, int]:
        """The work done so far."""
        return {"rhs_evaluations": self.nfev, "jacobian_evaluations": self.njev,
                "lu_decompositions": self.nlu, "newton_iterations": self.newton_iterations,
                "newton_failures": self.newton_failures, "rejected_steps": self.rejected_steps}
