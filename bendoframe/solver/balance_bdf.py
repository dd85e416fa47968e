"""Variable-order BDF for systems in balance form, d Phi(y)/dt + G(y) dy/dt = F(y), some
rows algebraic (0 = F(y)).

The formulas are the NDF/BDF family of Shampine & Reichelt (SIAM J. Sci. Comput. 18, 1997;
MATLAB's ode15s, scipy's ``BDF``) in backward-difference form, applied to the balanced
quantities Phi rather than to y: at each step

    (Phi(y_new) - Phi_pred + psi) + G (y_new - y_pred + psi_y) = c F(y_new),   c = h / alpha_k,

on the differential rows and F(y_new) = 0 on the algebraic ones, solved by Newton with the
matrix dPhi/dy + G - c dF/dy. Because the formulas are linear in the Phi history, a linear
combination of Phi rows whose G rows sum to zero (a drop's volume) obeys a formula linear
in itself, however nonlinear Phi is in y: with F rows summing to zero (or to the losses)
it is kept (or follows the losses' budget) to the Newton tolerance, and after each step
the integrator solves that row exactly, to round-off, by moving ``system.volume_coordinate``.
A mass matrix that is singular or badly scaled (pressures whose masses are four-fold
integrals) is harmless here, where an explicit ODE dy/dt = Phi'^-1 F would be hopelessly
stiff and ill-conditioned.

An ODE dy/dt = f is the special case Phi = y, G = 0, F = f (:mod:`bendoframe.solver.ode_form`):
the same formulas (:mod:`bendoframe.solver.ndf`), Newton rules and step-size control. The
algorithm and its sources are described in docs/integrator.md.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import lapack

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.solver.balance_norms import BalanceNorms
from bendoframe.solver.ndf import (
    ALPHA,
    ERROR_CONST,
    GAMMA,
    MAX_ORDER,
    NDFDenseOutput,
    rescale_matrix,
    unit_rescale,
)
from bendoframe.solver.overflow import OVERFLOWS, OverflowingIterates
from bendoframe.solver.volume_hold import HoldsVolume

NEWTON_MAXITER = 4
MIN_FACTOR, MAX_FACTOR, SAFETY = 0.2, 10.0, 0.9
_NOISE_FLOOR = 1e-2  # a first Newton correction this far below the tolerance has converged
_FIRST_TOL = 0.1  # stricter when only the last rate vouches for one iteration (ode15s)
_STALL_RATE = 0.9  # ode15s's 'too slow'; a fresh Jacobian's Newton contracts far faster unless it sees round-off
_ROUNDOFF_TOL = 0.5  # ode15s's Newton tolerance (errit <= 0.5 rtol), for round-off-limited corrections


class BalanceBDF(BalanceNorms, HoldsVolume, OverflowingIterates):
    """Integrates a :class:`~bendoframe.interfaces.balance.BalanceSystem` from ``t0`` to ``t_bound``."""

    #: A first correction is accepted when the last contraction rate seen with this matrix
    #: puts the remaining error below this fraction of ``newton_tol`` (ode15s).
    first_tol = _FIRST_TOL

    def __init__(self, system: BalanceSystem, t0: float, y0: np.ndarray, t_bound: float,
                 rtol: float = 1e-6, atol: float = 1e-9) -> None:
        self.system = system
        self.t, self.y = float(t0), np.array(y0, dtype=float)
        self.t_bound = float(t_bound)
        self._measure_on(system, rtol, atol)
        self.status = "running"
        self.nfev = self.njev = self.nlu = 0
        self.rejected_steps = self.newton_failures = self.newton_iterations = 0
        self.order_steps = [0] * (MAX_ORDER + 1)  # accepted steps at each order
        self.newton_tol = self.newton_tolerance(rtol)
        n = self.y.size
        self.order = 1
        self.n_equal_steps = 0
        # one tolerance unit of change: the first step is backward Euler with y0 as the
        # predictor, so its error estimate is ERROR_CONST[1] (0.3) of that, and steps grow
        self.h = self._first_step()
        # Backward differences of y (columns :n, ``D``) and of Phi(y) (columns n:, ``E``),
        # one table so that each update is one numpy operation.
        self.table = np.zeros((MAX_ORDER + 3, 2 * n))
        self.D, self.E = self.table[:, :n], self.table[:, n:]
        phi, _, _ = self._balance(self.t, self.y)
        self.D[0], self.E[0] = self.y, phi
        self._jacobian, self._lu, self._fresh = None, None, False
        self._rate = None  # the Newton contraction rate seen with the current LU
        self._volume = self._volume_of(phi)
        # D[1] = E[1] = 0: the first step is backward Euler from y0 with y0 as predictor, so
        # an initial state off the slow manifold (flat walls, pressures set at the menisci)
        # needs no consistent initial slope. Backward Euler, not NDF1: against a predictor
        # that is no extrapolation, NDF1's kappa term would shrink the step by 1 - kappa_1.
        self._started = False
        self._last = None

    @classmethod
    def from_state(cls, system: BalanceSystem, t: float, y: np.ndarray, t_bound: float, rtol: float, atol: float,
                   *, h: float, order: int, equal_steps: int, started: bool, table: np.ndarray, volume: float,
                   jacobian: tuple | None, inverse: tuple[float, np.ndarray] | None, rate: float | None,
                   fresh: bool, last: NDFDenseOutput | None, overflow: str | None) -> BalanceBDF:
        """The integrator part-way through a run, from the state another integrator of this
        algorithm kept (a batch handing one case over): its time, state, next step, order and
        steps taken at it, whether it has left backward Euler, tolerances, backward
        differences of y and Phi, volume, matrices ``(dPhi/dy, dF/dy)``, the inverse of the
        Newton matrix with the c it was made for (used as the single run uses its LU, until c
        changes), Newton's rate, the last step's interpolant and what overflowed last.
        Nothing is evaluated."""
        self = cls.__new__(cls)
        self.system, self.t, self.y, self.t_bound = system, float(t), np.array(y, dtype=float), float(t_bound)
        self._measure_on(system, rtol, atol)
        self.status = "running"
        self.nfev = self.njev = self.nlu = 0
        self.rejected_steps = self.newton_failures = self.newton_iterations = 0
        self.order_steps = [0] * (MAX_ORDER + 1)
        self.newton_tol = self.newton_tolerance(rtol)
        self.order, self.n_equal_steps, self.h, self._started = order, equal_steps, float(h), started
        n = self.y.size
        self.table = np.array(table, dtype=float)
        self.D, self.E = self.table[:, :n], self.table[:, n:]
        self._jacobian, self._fresh, self._rate = jacobian, fresh, rate
        self._lu = None if inverse is None else (inverse[0], lambda b, inv=inverse[1]: inv @ b)
        self._volume, self._last, self._overflow = volume, last, overflow
        return self

    @staticmethod
    def newton_tolerance(rtol: float) -> float:
        """Newton's error is kept below 3 % of the local error scale (ode15s allows ~50 %),
        less at tight tolerances, where its errors over hundreds of steps would add up to the
        truncation error (at 3 %, t_0.7 at rtol 1e-8 lost 0.3 of its 6.7 digits)."""
        return max(10.0 * np.finfo(float).eps / rtol, min(0.03, rtol**0.25))

    def _balance(self, t: float, y: np.ndarray):
        self.nfev += 1
        return self.system.balance(t, y)

    def _change_step(self, factor: float) -> None:
        k = self.order
        ru = (rescale_matrix(k, factor) @ unit_rescale(k)).T
        self.table[: k + 1] = ru @ self.table[: k + 1]
        self.h *= factor
        self.n_equal_steps = 0

    def step(self) -> str | None:
        """One accepted step, or status ``failed`` with the reason."""
        t = self.t
        spacing = 10.0 * math.ulp(t)
        if self.h > self.t_bound - t:
            self._change_step((self.t_bound - t) / self.h)
        while True:
            if self.h < spacing:
                return self._too_small()
            k, h = self.order, self.h
            t_new = t + h
            if self.t_bound - t_new < spacing:
                t_new = self.t_bound
            n = self.y.size
            pred = self.table[: k + 1].sum(axis=0)
            alpha = ALPHA[k] if self._started else 1.0
            psis = (GAMMA[1 : k + 1] @ self.table[1 : k + 1]) / alpha
            y_pred, phi_pred, psi_y, psi = pred[:n], pred[n:], psis[:n], psis[n:]
            c = h / alpha
            scales = (self._mass_scale(phi_pred), self._scale(y_pred[self.measured]))
            converged, y_new, force = self._converging(t_new, y_pred, phi_pred, psi, psi_y, c, scales)
            if not converged and not self._fresh:  # a stale matrix: refresh it, same step
                self.newton_failures += 1
                self._jacobian = None
                converged, y_new, force = self._converging(t_new, y_pred, phi_pred, psi, psi_y, c, scales)
            if not converged:
                self.newton_failures += 1
                self._change_step(0.5)
                continue
            # The volume row of the formulas, V - V_pred + psi_V = c (sum of F), is linear in
            # V: solved exactly, with the fluxes' sum at the last iterate (zero, or the losses).
            volume = (self._volume if self.system.conserves_volume
                      else self._volume_of(phi_pred - psi) + c * self._volume_of(force))
            y_new, phi_new = self._restore_volume(t_new, y_new, volume)
            error_norm = self._error_norm(phi_new - phi_pred, y_new - y_pred, phi_new, y_new, k)
            if error_norm > 1.0:
                self.rejected_steps += 1
                self._change_step(max(MIN_FACTOR, SAFETY * error_norm ** (-1.0 / (k + 1))))
                continue
            break
        self._accept(t_new, y_new, y_new - y_pred, phi_new - phi_pred, error_norm)
        return None

    def _error_norm(self, d_phi, d_y, phi_new, y_new, k: int) -> float:
        """The local error, measured on the balanced quantities and on ``system.measured`` of y.

        Pressures are slaved to the masses once their fast modes have decayed, so they are
        not measured; positions are (a translating drop changes no mapped mass).
        """
        m = self.measured
        y_scale = self.atol + self.rtol * np.maximum(np.abs(self.D[0, m]), np.abs(y_new[m]))
        return ERROR_CONST[k] * self._norm(d_phi, d_y, (self._mass_scale(phi_new), y_scale))

    def _converging(self, t_new, y_pred, phi_pred, psi, psi_y, c, scales):
        """:meth:`_newton`, with an iterate at which the balances overflow taken as diverged
        (the step is then retried smaller, as for any Newton failure)."""
        try:
            return self._newton(t_new, y_pred, phi_pred, psi, psi_y, c, scales)
        except OVERFLOWS as exc:
            self._diverged(exc)
            return False, y_pred, None

    def _newton(self, t_new, y_pred, phi_pred, psi, psi_y, c, scales):
        """Solve the step's equations from the predictor: ``(converged, y, F at the last iterate)``.

        On differential rows the BDF formula replaces d Phi/dt by the Phi differences and
        the frame's dy/dt by the y differences: (Phi - Phi_pred + psi) + G (y - y_pred + psi_y)
        = c F, solved with the matrix Phi' + G - c F'. As in scipy's BDF the Jacobian is
        kept from step to step and refreshed only when the iteration fails; the LU is
        redone whenever c changes. Convergence is judged on the change of the balanced
        quantities, Phi' dy, and of the measured entries of y: pressure modes that carry
        almost no mass are ill-determined while they relax, and harmless. As in ode15s
        (Shampine & Reichelt 1997), the contraction rate seen with this matrix is kept, so
        that one iteration may do, and an iteration that cannot converge within
        ``NEWTON_MAXITER`` is abandoned early.
        """
        phi, frame, force = self._balance(t_new, y_pred)
        if self._jacobian is None:
            self._jacobian = self._evaluate_jacobian(t_new, y_pred)
            self.njev += 1
            self._fresh, self._lu = True, None
        mass = self._mass_matrix(frame)
        if self._lu is None or self._lu[0] != c:
            self._lu, self._rate = (c, self._factorise(mass, c)), None
            self.nlu += 1
        solve = self._lu[1]
        y = y_pred.copy()
        dy_norm_old = None
        for iteration in range(NEWTON_MAXITER):
            self.newton_iterations += 1
            dy = solve(self._residual(c, force, psi, phi, phi_pred, frame, y, y_pred, psi_y))
            dy_norm = self._norm(self._moved(mass, dy), dy, scales)
            if not math.isfinite(dy_norm):  # F was not finite
                return False, y, force
            y = y + dy
            if dy_norm < _NOISE_FLOOR * self.newton_tol:
                return True, y, force
            if dy_norm_old is None:  # the rate last seen with this matrix may vouch for one iteration
                if self._rate is not None and self._rate / (1.0 - self._rate) * dy_norm < self.first_tol * self.newton_tol:
                    return True, y, force
            else:
                rate = dy_norm / dy_norm_old
                if rate >= 1.0 or (self._fresh and rate > _STALL_RATE):
                    # Corrections that stop shrinking are round-off: at tiny steps the matrix is
                    # nearly singular in pressure modes that carry no mass; with a Jacobian of
                    # this step, whose Newton converges quadratically, they are the noise of
                    # the residual, which no iteration can remove: converged if below ode15s's
                    # Newton tolerance.
                    return dy_norm < (_ROUNDOFF_TOL if self._fresh else self.newton_tol), y, force
                self._rate = rate if self._rate is None else max(0.9 * self._rate, rate)
                error = rate / (1.0 - rate) * dy_norm
                if error < self.newton_tol:
                    return True, y, force
                if error * rate ** (NEWTON_MAXITER - 1 - iteration) > self.newton_tol:
                    return self._at_noise_floor(dy_norm), y, force  # too slow in the iterations left
            phi, frame, force = self._balance(t_new, y)
            dy_norm_old = dy_norm
        return self._at_noise_floor(dy_norm), y, force

    def _at_noise_floor(self, dy_norm: float) -> bool:
        """Whether an iteration that cannot meet ``newton_tol`` ends on an acceptable iterate.

        With a Jacobian of this step Newton contracts fast unless the residual is noise;
        under noise the ratio of successive corrections is itself noise, anywhere from 0.3
        to 2, so a stall (rate >= 1) and a slow contraction are one case: the iterate is
        accepted when its last correction is below ode15s's Newton tolerance. (The
        finite-volume runs at nu = -1, V_hat = 0.2, where one ulp of the cells moves the
        meniscus speed by 20-70 %, failed their Newton iterations 1.7 times a step when only
        a stall was accepted.) With an older Jacobian the matrix is refreshed instead.
        """
        return self._fresh and dy_norm < _ROUNDOFF_TOL

    # -- the pieces of the Newton iteration that depend on the form of the system ---------

    def _evaluate_jacobian(self, t: float, y: np.ndarray):
        return self.system.balance_jacobian(t, y)

    def _mass_matrix(self, frame: np.ndarray) -> np.ndarray:
        """How a change dy moves the balanced quantities: dPhi/dy + G."""
        return self._jacobian[0] + frame

    def _moved(self, mass: np.ndarray, dy: np.ndarray) -> np.ndarray:
        return mass @ dy

    def _factorise(self, mass: np.ndarray, c: float):
        """A solver for the Newton matrix, dPhi/dy + G - c dF/dy (dF/dy on algebraic rows)."""
        force_y = self._jacobian[1]
        matrix = np.where(self.algebraic[:, None], force_y, mass - c * force_y)
        lu, piv, info = lapack.dgetrf(matrix)
        if info < 0:
            raise ValueError(f"LAPACK getrf: argument {-info} is invalid")
        return lambda b: lapack.dgetrs(lu, piv, b)[0]

    def _residual(self, c, force, psi, phi, phi_pred, frame, y, y_pred, psi_y) -> np.ndarray:
        """The step's equations at the iterate: c F - psi - (Phi - Phi_pred) - G (y - y_pred + psi_y)."""
        residual = c * force - psi - (phi - phi_pred) - frame @ (y - y_pred + psi_y)
        residual[self.algebraic] = -force[self.algebraic]
        return residual

    def counts(self) -> dict[str, int]:
        """The work done so far, and the accepted steps at each order."""
        return {"rhs_evaluations": self.nfev, "jacobian_evaluations": self.njev,
                "lu_decompositions": self.nlu, "newton_iterations": self.newton_iterations,
                "newton_failures": self.newton_failures, "rejected_steps": self.rejected_steps,
                **{f"steps_at_order_{k}": self.order_steps[k] for k in range(1, MAX_ORDER + 1)}}

    def _accept(self, t_new, y_new, d, d_phi, error_norm) -> None:
        k = self.order
        self.order_steps[k] += 1
        self.n_equal_steps += 1
        self._fresh, self._started = False, True
        self.t, self.y = t_new, y_new
        delta = np.concatenate([d, d_phi])
        table = self.table
        table[k + 2] = delta - table[k + 1]
        table[k + 1] = delta
        table[: k + 2] = np.cumsum(table[k + 1 :: -1], axis=0)[::-1]  # table[i] += table[i + 1], i = k .. 0
        self._last = NDFDenseOutput(self.t, self.h, k, self.D[: k + 1].copy())
        if self.t >= self.t_bound:
            self.status = "finished"
            return
        if self.n_equal_steps < k + 1:
            return
        phi, y = self.E[0], self.y
        norms = [np.inf, error_norm, np.inf]
        if k > 1:
            norms[0] = self._error_norm(self.E[k], self.D[k], phi, y, k - 1)
        if k < MAX_ORDER:
            norms[2] = self._error_norm(self.E[k + 2], self.D[k + 2], phi, y, k + 1)
        with np.errstate(divide="ignore"):
            factors = np.array(norms) ** (-1.0 / np.arange(k, k + 3))
        change = int(np.argmax(factors)) - 1
        self.order = k + change
        self._change_step(min(MAX_FACTOR, SAFETY * float(np.max(factors))))

    def dense_output(self) -> NDFDenseOutput:
        return self._last
