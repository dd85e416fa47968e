"""Systems: what a discretiser builds from a model, and what the solver and a result read.

A system is a state vector's layout and the maps from a state back to the physics: the
menisci, their speeds, the drop volume and the wall on the whole strip. How it evolves is
written in one of two forms, each its own subclass: an ODE ``dy/dt = f(t, y)``
(:class:`~bendoframe.interfaces.ode.OdeSystem`) or balances ``d Phi(y)/dt + G dy/dt = F(y)``
with algebraic rows (:class:`~bendoframe.interfaces.balance.BalanceSystem`). The solver picks
the integrator from the form; nothing else about a system is visible to it.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from bendoframe.interfaces.status import Status
from bendoframe.interfaces.wetting import MeniscusMode, Side

if TYPE_CHECKING:
    from bendoframe.interfaces.model import Model


class System(ABC):
    """One model discretised: its initial state and the maps from a state to the physics."""

    #: The model the system discretises (its plugins, bendability and drop).
    model: Model
    #: The value of the scheme's resolution parameter this system was built at (``None``
    #: for a scheme without one); a :class:`~bendoframe.interfaces.resolution.Resolvable`
    #: system may be rebuilt at another during a run.
    resolution: int | None = None
    #: How the evolution is written (``"ode"`` or ``"balance"``): set by the form's subclass.
    form: ClassVar[str]
    #: True when the semi-discrete equations keep the drop volume exactly (eq. S18 summed
    #: over the drop): any drift is then round-off, and the solver may stop a run whose
    #: drift grows (``numerics.max_volume_drift``).
    conserves_volume: bool = False
    #: For a system that does not conserve it: the relative volume drift its semi-discrete
    #: equations make by themselves over a run, beyond the integration error (the
    #: supplement's finite-volume fluxes through the meniscus faces: O(dz^2)).
    volume_leak: float = 0.0
    #: The meniscus modes at t = 0, which a run records as its first state changes: set by
    #: :meth:`~bendoframe.interfaces.pinnable.PinnableSystem.start_pinning`, empty otherwise.
    initial_modes: Mapping[Side, MeniscusMode] = MappingProxyType({})

    @property
    @abstractmethod
    def y0(self) -> np.ndarray:
        """The state at t = 0 (eq. S19: the walls flat, the menisci at x_-(0) and x_+(0))."""

    @abstractmethod
    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        """The meniscus positions (x_-, x_+)."""

    @abstractmethod
    def meniscus_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        """(dx_-/dt, dx_+/dt): the kinematic condition, eq. S18 (E:KBC)."""

    @abstractmethod
    def volume(self, y: np.ndarray) -> float:
        """The drop volume, the integral of h over x_- < x < x_+ (eq. S18 conserves it)."""

    @abstractmethod
    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        """The half-gap h at positions ``x`` on the whole strip 0 <= x <= 1: the drop's
        solution and the dry cubics beyond it (eqs. S12, S14, S16)."""

    def profiles(self, states: np.ndarray, x: np.ndarray) -> np.ndarray:
        """:meth:`profile` of each row of ``states``: (states, len(x)). A system may evaluate
        them together (a run's kept wall profiles are evaluated at its end)."""
        return np.array([self.profile(y, x) for y in states]).reshape(len(states), np.size(x))

    @abstractmethod
    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        """The smallest half-gap anywhere on 0 <= x <= 1, and where it is."""

    def rest_status(self) -> Status:
        """The status a run ends with once the drop is at rest (``equilibrium``; a system whose
        wetting law holds a meniscus pinned says ``pinned``: the drop is trapped by hysteresis)."""
        return Status.EQUILIBRIUM

    #: The drops the system carries, by their place in the scene's list (``(0,)``: one drop).
    labels: tuple[int, ...] = (0,)

    def drop_menisci(self, y: np.ndarray) -> np.ndarray:
        """(x_-, x_+) of every drop, one row each in the order of :attr:`labels` (one drop: its
        :meth:`menisci`). A train's :meth:`menisci` are its outermost two."""
        return np.array([self.menisci(y)], dtype=float)

    def drop_speeds(self, t: float, y: np.ndarray) -> np.ndarray:
        """(dx_-/dt, dx_+/dt) of every drop, as :meth:`drop_menisci`."""
        return np.array([[float(np.real(v)) for v in self.meniscus_speeds(t, y)]])

    def drop_volumes(self, y: np.ndarray) -> np.ndarray:
        """Every drop's volume, as :meth:`drop_menisci` (one drop: its :meth:`volume`)."""
        return np.array([self.volume(y)])

    def transitions(self) -> list:
        """Where the run goes on in another system: drops merging, a drop leaving
        (:class:`~bendoframe.interfaces.events.Transition`; none for one drop)."""
        return []

    def switches(self) -> list:
        """Non-terminal events out of the present discrete state (:class:`~bendoframe.interfaces.events.Switch`)."""
        return []

    def extra_events(self) -> list:
        """Terminal events the model's effects or wetting law add (:class:`~bendoframe.interfaces.events.Event`)."""
        return []
