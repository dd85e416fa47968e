"""Systems written as balances, d Phi(y)/dt = F(y), some rows algebraic (0 = F(y))."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from .discretiser import SemiDiscreteSystem


class ConservativeSystem(SemiDiscreteSystem):
    """A semi-discrete system in balance form, advanced by :class:`bendoframe.dae_bdf.BalanceBDF`.

    ``Phi`` holds the conserved quantities (masses); rows flagged in ``algebraic`` are
    constraints ``F(y) = 0`` with ``Phi = 0``. A linear combination of the ``Phi`` rows
    whose ``F`` rows sum to zero identically is kept exactly by the BDF formulas, however
    nonlinear ``Phi`` is in ``y``: that is how a scheme whose unknowns are not the masses
    still conserves volume to round-off.
    """

    #: Which rows are algebraic constraints.
    algebraic: np.ndarray
    #: Entries of y whose local error the integrator measures besides the balanced rows.
    measured: tuple[int, ...] = ()
    conserves_volume = True

    @abstractmethod
    def balance(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(Phi(y), F(y))``, each with one entry per row."""

    @abstractmethod
    def balance_jacobian(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(dPhi/dy, dF/dy)`` as dense arrays."""

    def keep_volume(self, y: np.ndarray, volume: float) -> np.ndarray:
        """``y`` moved (within the integrator's tolerance) so that its drop volume is ``volume``.

        The BDF formulas keep the volume only to the Newton tolerance; the integrator calls
        this after every step so that it stays at its initial value to round-off.
        """
        return y
