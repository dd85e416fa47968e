"""Beam supports: the conditions at the two ends of the strip.

A support is linear conditions on the deflection ``w = h - h0`` and its first three
derivatives at ``x = 0`` and at ``x = 1``: ``A @ (w, w', w'', w''') = r`` with ``A`` of
shape (2, 4) at each end. The core transports them to the menisci (see
:mod:`bendoframe.toolkit.matching`); a support never writes the dry-region cubics itself.
"""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass, field

import numpy as np

from bendoframe.interfaces.params import Plugin, PluginConfigError


@dataclass(frozen=True)
class EndConditions:
    """Two linear conditions ``matrix @ (w, w_x, w_xx, w_xxx) = rhs`` at one end of the strip."""

    matrix: np.ndarray
    rhs: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def __post_init__(self) -> None:
        matrix = np.asarray(self.matrix, dtype=float)
        rhs = np.asarray(self.rhs, dtype=float)
        if matrix.shape != (2, 4) or rhs.shape != (2,):
            raise ValueError("an end has two conditions on (w, w_x, w_xx, w_xxx): matrix (2, 4), rhs (2,)")
        if np.linalg.matrix_rank(matrix) != 2:
            raise ValueError("the two conditions at an end must be independent")
        object.__setattr__(self, "matrix", matrix)
        object.__setattr__(self, "rhs", rhs)

    @property
    def kind(self) -> str:
        """How the end is held, from what its conditions fix: ``"clamped"`` (the deflection w and
        the slope w_x), ``"pinned"`` (w, not w_x), ``"sliding"`` (w_x, not w) or ``"free"`` (neither)."""
        fixes = [np.linalg.matrix_rank(np.vstack([self.matrix, row])) == 2 for row in (DEFLECTION, SLOPE)]
        return {(True, True): "clamped", (True, False): "pinned", (False, True): "sliding"}.get(
            tuple(fixes), "free")


@dataclass(frozen=True)
class SupportConditions:
    """The conditions at the clamp side ``x = 0`` and at the far end ``x = 1``."""

    at_0: EndConditions
    at_1: EndConditions

    @property
    def ends(self) -> tuple[str, str]:
        """How the strip is held at x = 0 and at x = 1 (:attr:`EndConditions.kind`)."""
        return self.at_0.kind, self.at_1.kind


#: Carries a cubic's (w, w', w'', w''') at x = 0 to their values at x = 1 (the Taylor matrix).
_TAYLOR_0_TO_1 = np.array(
    [[1.0, 1.0, 0.5, 1.0 / 6.0], [0.0, 1.0, 1.0, 0.5], [0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 0.0, 1.0]]
)


def check_well_posed(support: SupportConditions) -> None:
    """Raise :class:`PluginConfigError` if the unloaded strip is not pinned down (a rigid-body motion is free).

    The cubic ``w`` on 0 <= x <= 1 with the four end conditions and no load must be unique.
    """
    system = np.vstack([support.at_0.matrix, support.at_1.matrix @ _TAYLOR_0_TO_1])
    if np.linalg.matrix_rank(system) < 4:
        raise PluginConfigError(
            "the end conditions leave the unloaded strip free to move as a rigid body "
            "(the four conditions on the cubic w(x) are not independent)"
        )


class BeamSupport(Plugin):
    """How the strip is held at x = 0 and x = 1 (the paper: clamped at 0, free at 1).

    The conditions are all a support says: where a drop goes (out by either end, or to rest)
    is the model's doing, found by the run."""

    @abstractmethod
    def conditions(self) -> SupportConditions:
        """Linear conditions on (w, w_x, w_xx, w_xxx) at both ends."""


# The four rows an end condition is usually built from.
DEFLECTION, SLOPE, MOMENT, SHEAR = np.eye(4)
