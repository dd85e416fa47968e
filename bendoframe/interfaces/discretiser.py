"""Discretisers: turn the moving-boundary problem into an ODE system dy/dt = f(t, y)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from .params import Plugin

if TYPE_CHECKING:
    from ..model import Model


class SemiDiscreteSystem(ABC):
    """An ODE system for one model, plus the maps back to physical quantities.

    The integrator sees only ``y0``, ``rhs``, ``jacobian`` and ``jac_sparsity``; the rest
    turns a state vector into what a researcher asks for.
    """

    #: The initial state.
    y0: np.ndarray
    #: Which entries of the Jacobian may be non-zero (``None``: treat it as dense).
    jac_sparsity: sp.spmatrix | None = None
    #: True when ``rhs`` is holomorphic and accepts complex ``y``: the Jacobian is then
    #: differentiated by complex step, exact to round-off; otherwise by central differences.
    complex_step: bool = False
    #: True when the semi-discrete system keeps the drop volume exactly (a linear invariant):
    #: any drift is then round-off, and the integrator may stop a run whose drift grows.
    conserves_volume: bool = False
    #: Where x_- and x_+ sit in the state vector (for the meniscus speed).
    menisci_index: tuple[int, int] = (-2, -1)

    @abstractmethod
    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt."""

    def jacobian(self, t: float, y: np.ndarray) -> sp.spmatrix | np.ndarray | None:
        """The Jacobian df/dy, or ``None`` to let the integrator difference ``rhs``."""
        return None

    def meniscus_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        """(dx_-/dt, dx_+/dt) in the state ``y``."""
        f = self.rhs(t, y)
        return f[self.menisci_index[0]], f[self.menisci_index[1]]

    @property
    def has_jacobian(self) -> bool:
        """True when :meth:`jacobian` is analytic."""
        return type(self).jacobian is not SemiDiscreteSystem.jacobian

    def switches(self) -> list:
        """Non-terminal events out of the present discrete state (:mod:`bendoframe.switching`)."""
        return []

    def extra_events(self) -> list:
        """Terminal events the model's effects or wetting law add (:class:`bendoframe.events.Event`)."""
        return []

    @abstractmethod
    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        """The meniscus positions (x_-, x_+)."""

    @abstractmethod
    def volume(self, y: np.ndarray) -> float:
        """The drop volume, the integral of h over x_- < x < x_+ (eq. S18 conserves it)."""

    @abstractmethod
    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        """The half-gap h at positions ``x`` on the whole strip 0 <= x <= 1."""

    @abstractmethod
    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        """The smallest half-gap anywhere on 0 <= x <= 1, and where it is."""


class Discretiser(Plugin):
    """Builds a :class:`SemiDiscreteSystem` for a model at a given resolution."""

    #: The fewest cells (or modes) the scheme accepts.
    min_cells: int = 1
    #: The most cells (or modes) the scheme accepts: past it the memory or the round-off
    #: makes the run useless. Every scheme should say; the default only bounds the memory.
    max_cells: int = 100_000

    @abstractmethod
    def build(self, model: Model, cells: int) -> SemiDiscreteSystem:
        """The ODE system for ``model`` with ``cells`` degrees of freedom in the drop."""
