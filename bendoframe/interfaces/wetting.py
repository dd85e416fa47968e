"""Wetting laws: the capillary pressure imposed at each meniscus."""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from enum import Enum
from typing import ClassVar

import numpy as np

from bendoframe.interfaces.params import Plugin


class MeniscusMode(str, Enum):
    """How a meniscus with contact-angle hysteresis behaves now."""

    ADVANCING = "advancing"  # moving out of the drop, at the advancing angle
    RECEDING = "receding"  # moving into the drop, at the receding angle
    PINNED = "pinned"  # held still; its angle lies between the two


class Side(str, Enum):
    """Which meniscus: ``minus`` faces the clamp (x_-), ``plus`` the free end (x_+)."""

    MINUS = "minus"
    PLUS = "plus"


@dataclass(frozen=True)
class MeniscusState:
    """What a wetting law may look at: the meniscus, the local gap and slope, the time.

    ``mode`` is the meniscus's pinning state for a law that has one
    (:class:`~bendoframe.interfaces.pinning.PinningLaw`), else ``None``.
    """

    side: Side
    x: float
    h: float
    h_x: float
    t: float
    bendability: float
    mode: MeniscusMode | None = None


class WettingLaw(Plugin):
    """The pressure condition at a meniscus (supplement eq. S17: w_xxxx = -nu / h)."""

    #: True when :meth:`pressures` accepts ``bendability`` as an array, one per row (rows of
    #: many runs of different nu evaluated at once); False: one float for all the rows.
    batched: ClassVar[bool] = False

    @abstractmethod
    def pressure(self, state: MeniscusState) -> float:
        """The dimensionless pressure ``w_xxxx`` just inside the drop at this meniscus.

        Pressures are scaled with B H0 / L^4, so equal, constant contact angles give
        ``-state.bendability / state.h``.
        """

    def pressures(self, side: Side, t: np.ndarray, x: np.ndarray, h: np.ndarray, h_x: np.ndarray,
                  bendability: float | np.ndarray, mode: MeniscusMode | None = None) -> np.ndarray:
        """:meth:`pressure` at several states of one meniscus (the stages of a Radau step, a
        Jacobian's complex steps): ``t``, ``x``, ``h``, ``h_x`` are arrays of one length, real
        or complex; ``bendability`` is one float, or an array of their length where the law
        is :attr:`batched`. The default builds each :class:`MeniscusState`; a law that is a
        formula in them may evaluate it on the arrays."""
        rows = zip(*(np.asarray(a).tolist() for a in (t, x, h, h_x)))  # Python scalars: faster laws
        return np.array([self.pressure(MeniscusState(side=side, x=xk, h=hk, h_x=sk, t=tk,
                                                     bendability=bendability, mode=mode))
                         for tk, xk, hk, sk in rows])
