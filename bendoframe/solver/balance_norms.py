"""How the integrators of systems in balance form measure a change: on the balanced rows
(masses) and on the entries of y the system names (``system.measured``)."""

from __future__ import annotations

import math

import numpy as np


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x * x)))


class BalanceNorms:
    """Scales and norms for an integrator with ``rtol``, ``atol``, ``algebraic``, the
    differential rows ``_rows``, ``measured`` and ``_norm_size`` (their count together)."""

    def _measure_on(self, system, rtol: float, atol: float) -> None:
        """Take the tolerances and the rows the norms read from ``system``."""
        self.rtol, self.atol = rtol, atol
        self.algebraic = np.asarray(system.algebraic, dtype=bool)
        self._rows = np.flatnonzero(~self.algebraic)
        self.measured = np.asarray(system.measured, dtype=int)
        self._n_rows = self._rows.size
        self._norm_size = self._n_rows + self.measured.size

    def retune(self, rtol: float, atol: float) -> None:
        """Go on at other tolerances (the integrator's ``newton_tolerance`` follows them)."""
        self.rtol, self.atol = rtol, atol
        self.newton_tol = self.newton_tolerance(rtol)

    def _scale(self, y: np.ndarray) -> np.ndarray:
        return self.atol + self.rtol * np.abs(y)

    def _mass_scale(self, phi: np.ndarray) -> float:
        """One scale for all balanced rows, relative to their mean size: the masses near a
        meniscus are small (short quadrature weights) but not less important."""
        return self.atol + self.rtol * float(np.abs(phi[self._rows]).sum()) / self._n_rows

    def _norm(self, masses: np.ndarray, y: np.ndarray, scales: tuple[float, np.ndarray]) -> float:
        """RMS of the balanced rows of ``masses`` over the mass scale and of the measured
        entries of ``y`` over theirs (``scales``)."""
        m, v = masses[self._rows], y[self.measured] / scales[1]
        return math.sqrt((m @ m / scales[0] ** 2 + v @ v) / self._norm_size)

    def _first_step(self) -> float:
        """The step over which the initial balance would change Phi by one unit of its
        tolerance (the steps grow from there)."""
        phi, _, force = self._balance(self.t, self.y)
        rate = _rms(force[~self.algebraic] / self._mass_scale(phi))
        span = abs(self.t_bound - self.t)
        return span if rate == 0.0 else min(span, 1.0 / rate)
