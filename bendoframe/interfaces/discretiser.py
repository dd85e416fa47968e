"""Discretisers: turn the moving-boundary problem into an ODE system dy/dt = f(t, y)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from bendoframe.interfaces.capabilities import Capabilities
from bendoframe.interfaces.params import Plugin
from bendoframe.interfaces.wetting import MeniscusMode, Side

if TYPE_CHECKING:
    import scipy.sparse as sp

    from bendoframe.interfaces.model import Model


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
    #: The weights w of a volume that is linear in the state, V = w @ y (``None``: not
    #: linear). The integrator then puts V where its formulas put it after each step, by
    #: the smallest change that does, along w: Newton's solves keep it only to their
    #: round-off, which grows with the step's stiffness.
    volume_weights: np.ndarray | None = None
    #: Where x_- and x_+ sit in the state vector (for the meniscus speed).
    menisci_index: tuple[int, int] = (-2, -1)
    #: How the system is written, which decides the integrator that advances it: ``"ode"``
    #: (dy/dt = rhs) or ``"balance"`` (:class:`~bendoframe.interfaces.balance.BalanceSystem`).
    form: str = "ode"
    #: The meniscus modes at t = 0, which a run records as its first state changes: set by
    #: :meth:`~bendoframe.interfaces.pinnable.PinnableSystem.start_pinning`, empty otherwise.
    initial_modes: Mapping[Side, MeniscusMode] = MappingProxyType({})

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
        """Non-terminal events out of the present discrete state (:class:`~bendoframe.interfaces.events.Switch`)."""
        return []

    def extra_events(self) -> list:
        """Terminal events the model's effects or wetting law add (:class:`~bendoframe.interfaces.events.Event`)."""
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

    def profiles(self, states: np.ndarray, x: np.ndarray) -> np.ndarray:
        """:meth:`profile` of each row of ``states``: (states, len(x)). A system may evaluate
        them together (a run's kept wall profiles are evaluated at its end)."""
        return np.array([self.profile(y, x) for y in states]).reshape(len(states), np.size(x))

    @abstractmethod
    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        """The smallest half-gap anywhere on 0 <= x <= 1, and where it is."""


class Discretiser(Plugin):
    """Builds a :class:`SemiDiscreteSystem` for a model at a given resolution.

    Besides :meth:`build`, a scheme declares what a scene gets when its ``[numerics]``
    leaves a setting out (``default_cells``, ``default_method``, ``default_rtol``,
    ``default_atol``: a tolerance means what it means for one integrator), the
    resolutions and tolerances a convergence study climbs (``ladder_cells``,
    ``ladder_rtols``), and, in :meth:`check_settings`, the settings it cannot meet in
    double precision, refused before any integration starts.
    """

    #: The fewest cells (or modes) the scheme accepts.
    min_cells: int = 1
    #: ``numerics.cells`` when a scene does not give it.
    default_cells: int = 50
    #: ``numerics.method`` when a scene does not give it: the integrator the default
    #: tolerances are chosen for.
    default_method: str = "BDF"
    #: ``numerics.rtol`` and ``numerics.atol`` when a scene does not give them.
    default_rtol: float = 1e-6
    default_atol: float = 1e-9
    #: The resolutions a convergence study runs by default, coarse to fine, and the
    #: tolerances it runs them at (the tightest first: the reference's), with the subset
    #: ``--quick`` runs.
    ladder_cells: tuple[int, ...] = (25, 50, 100)
    ladder_rtols: tuple[float, ...] = (1e-8, 1e-6)
    quick_cells: tuple[int, ...] = (25, 50)
    #: How the error falls with the resolution n: ``"algebraic"`` (error ~ n^-p, the
    #: observed order p is reported) or ``"geometric"`` (error ~ 10^(-r n), the rate r in
    #: digits per unit of n is reported).
    convergence: str = "algebraic"
    #: The physics the scheme carries besides the paper's model (default: none of it).
    capabilities: Capabilities = Capabilities()
    #: The most cells (or modes) the scheme accepts: past it the memory or the round-off
    #: makes the run useless. Every scheme should say; the default only bounds the memory.
    max_cells: int = 100_000

    @abstractmethod
    def build(self, model: Model, cells: int) -> SemiDiscreteSystem:
        """The ODE system for ``model`` with ``cells`` degrees of freedom in the drop."""

    def check_settings(self, model: Model, cells: int, rtol: float, atol: float) -> str | None:
        """Why the scheme cannot meet these settings, or ``None`` when it can.

        Called before :meth:`build`; the message becomes a scene error, so it should name
        the field (``numerics.cells``, ``numerics.rtol``, ``physics.bendability``, ...),
        the limit and the remedy. The default refuses only tolerances below what double
        precision resolves (:func:`tolerance_refusal`).
        """
        return tolerance_refusal(rtol, atol)


#: The tightest relative tolerance any scheme is asked for by default: 450 units of round-off. Below
#: it the error estimate of every step is noise and a BDF step size collapses.
MIN_RTOL = 1e-13


def tolerance_refusal(rtol: float, atol: float, min_rtol: float = MIN_RTOL,
                      min_atol: float | None = None) -> str | None:
    """The refusal of tolerances below ``min_rtol`` (and ``min_atol``, default
    ``min_rtol`` times the unit state), or ``None``."""
    if rtol < min_rtol:
        return (f"numerics.rtol = {rtol:g} is below what double precision resolves for this scheme "
                f"(rtol >= {min_rtol:.2g}); loosen numerics.rtol")
    floor = min_rtol * 1e-3 if min_atol is None else min_atol
    if atol < floor:
        return (f"numerics.atol = {atol:g} is below what double precision resolves for this scheme "
                f"(atol >= {floor:.2g}); loosen numerics.atol")
    return None
