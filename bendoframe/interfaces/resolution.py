"""Systems that can change their resolution during a run, and their own error estimate.

A scheme whose error falls with its resolution (the spectral-pressure degree) can say, in
any state, how far its rates and its narrowest gap are from the converged ones
(:class:`SpatialError`), and rebuild itself at another resolution with the same physical
state (:meth:`Resolvable.at_resolution`). The solver uses both to choose the resolution by
error control (:mod:`bendoframe.solver.resolution_control`) and to report the error of what
a run measures.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from bendoframe.interfaces.system import System


@dataclass(frozen=True)
class SpatialError:
    """A system's estimate of its own spatial error in one state.

    Parameters
    ----------
    rates
        The relative error of the meniscus speeds (eq. S18), against the drop's speed: what
        the menisci's paths, and so t_X, inherit.
    gap
        The relative error of the smallest half-gap.
    decay
        By what factor the error falls for one more unit of resolution (below 1; near 1 where
        convergence is slow), so that the resolution a target needs can be estimated.
    """

    rates: float
    gap: float
    decay: float

    @property
    def largest(self) -> float:
        """The larger of the two relative errors."""
        return max(self.rates, self.gap)


class Resolvable:
    """A mixin for a system whose resolution can change during a run (a system with it is
    also a :class:`~bendoframe.interfaces.system.System`)."""

    #: The smallest and largest resolution the scheme accepts.
    resolution_range: tuple[int, int]

    def coarsest_above(self, n: float) -> int:
        """The coarsest resolution the scheme offers at or above ``n`` (a scheme with a ladder
        of its own, whose maps are built once per rung, overrides this)."""
        low, high = self.resolution_range
        return int(min(high, max(low, -(-n // 1))))

    def finest_below(self, n: float) -> int:
        """The finest resolution the scheme offers at or below ``n``."""
        low, high = self.resolution_range
        return int(min(high, max(low, n // 1)))

    @abstractmethod
    def spatial_error(self, t: float, y: np.ndarray) -> SpatialError | None:
        """How far the rates and the narrowest gap of the state ``y`` are from their converged
        values, from what the scheme has at hand (no second run); ``None`` at a resolution too
        coarse to say."""

    @abstractmethod
    def at_resolution(self, t: float, y: np.ndarray, resolution: int) -> tuple[System, np.ndarray]:
        """The same model at ``resolution`` and the state ``y`` carried into it: the menisci
        where they are, the drop's volume exactly, the discrete state (meniscus modes) kept."""

    def cases_spatial_errors(self, systems: Sequence[Resolvable], t: np.ndarray,
                             y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`spatial_error` of each case, ``systems[b]`` at ``(t[b], y[b])``, as arrays
        ``(rates[B], gap[B], decay[B], made[B])``: ``made[b]`` is False where the estimate is
        ``None`` (its rates, gap and decay are NaN there). The default loops over the cases;
        called on the first case, all of one layout."""
        out = np.full((3, len(systems)), np.nan)
        made = np.zeros(len(systems), dtype=bool)
        for b, (system, tb, yb) in enumerate(zip(systems, t, y)):
            error = system.spatial_error(float(tb), yb)
            if error is not None:
                out[:, b] = error.rates, error.gap, error.decay
                made[b] = True
        return out[0], out[1], out[2], made
