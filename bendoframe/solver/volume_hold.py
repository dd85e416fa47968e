"""Putting a drop's volume back after a step, for the integrators of systems in balance form.

Their formulas are linear in the balanced quantities Phi, so the volume (the sum of
``system.volume_rows`` of Phi) obeys a formula linear in itself and is kept to the Newton
tolerance; after each step it is put where that formula puts it, to round-off.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

_COMPLEX_STEP = 1e-30
_RESTORE_MAXITER = 10  # volume corrections along a stale slope, while the defect shrinks


def moved_by_complex_step(masses: Callable, k: int, volume_of: Callable, t, y: np.ndarray,
                          volume) -> tuple[np.ndarray, np.ndarray] | None:
    """``(y', Phi(y'))`` with y'_k moved so that ``volume_of(Phi)`` is ``volume``: one evaluation
    ``masses(t, y + i eps e_k)`` gives Phi(y) (its real part, exact to round-off) and the slope
    d Phi/dy_k, and since the volume is linear in Phi, one Newton step along it is exact (the
    defect is ~1e-10). ``y`` is one state (n,) or a stack of them (B, n), ``volume`` alike;
    ``None`` if ``masses`` gives none (a batch whose every case raised)."""
    yc = y.astype(complex)
    yc[..., k] += 1j * _COMPLEX_STEP
    both = masses(t, yc)
    if both is None:
        return None
    phi, column = both.real, both.imag / _COMPLEX_STEP
    delta = np.asarray((volume - volume_of(phi)) / volume_of(column))
    y = y.copy()
    y[..., k] += delta
    return y, phi + column * delta[..., None]


def held(system, t: float, y: np.ndarray, volume: float) -> np.ndarray:
    """``y`` with its volume put back, as :meth:`HoldsVolume._restore_volume` does for a system
    with a closed form or a complex step (what a batch's case has)."""
    closed = system.holding(t, y, volume)
    if closed is not None:
        return closed[0]
    rows = np.flatnonzero(~np.asarray(system.algebraic)) if system.volume_rows is None else system.volume_rows
    return moved_by_complex_step(system.masses, system.volume_coordinate, lambda phi: float(phi[rows].sum()),
                                 t, y, volume)[0]


class HoldsVolume:
    """The volume's exact row for an integrator with ``system``, ``algebraic``, ``t``, the
    initial ``_volume`` and its latest ``_jacobian = (dPhi/dy, dF/dy)``."""

    def _volume_of(self, phi: np.ndarray) -> float:
        rows = self.system.volume_rows
        return float(phi[~self.algebraic].sum() if rows is None else phi[rows].sum())

    def _restore_volume(self, t: float, y: np.ndarray, volume: float) -> tuple[np.ndarray, np.ndarray]:
        """The formulas keep the volume only to the Newton tolerance: put it at ``volume``, by
        the system's own closed form (:meth:`BalanceSystem.holding`) or by moving
        ``system.volume_coordinate``: by one complex step where the system allows it
        (:func:`moved_by_complex_step`), else along the latest Jacobian's slope, repeated while
        the defect shrinks."""
        system = self.system
        held = system.holding(t, y, volume)
        if held is not None:
            return held
        k = system.volume_coordinate
        if k is None:
            return y, system.masses(t, y)
        if system.complex_step:
            return moved_by_complex_step(system.masses, k, self._volume_of, t, y, volume)
        y = y.copy()
        slope = self._volume_of(self._jacobian[0][:, k])
        phi = system.masses(t, y)
        defect = volume - self._volume_of(phi)
        for _ in range(_RESTORE_MAXITER):
            trial = y.copy()
            trial[k] += defect / slope
            phi_trial = system.masses(t, trial)
            defect_trial = volume - self._volume_of(phi_trial)
            if abs(defect_trial) >= abs(defect):
                break
            y, phi, defect = trial, phi_trial, defect_trial
        return y, phi

    def project(self, y: np.ndarray) -> np.ndarray:
        """``y`` (an interpolated state, whose volume is off by the interpolation error,
        ~1e-6) moved onto the initial volume, if nothing leaves."""
        if not self.system.conserves_volume:
            return y
        for _ in range(3):
            y, _ = self._restore_volume(self.t, y, self._volume)
        return y
