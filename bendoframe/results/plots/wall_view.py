"""How the strips are drawn: the channel's half-gap +-h, or the strip's deflection w = h - h0
where the gap's scale would hide it.

A clamped/clamped strip bends by a few tenths of a per cent of the gap: on the +-h scale of
the gap view its strips are two straight lines. The deflection view draws instead
w = h - h0, the upper strip's deflection from the undeformed half-gap h0(x) that the result
keeps (the geometry's own: 1 for a parallel channel; the lower strip is its mirror image),
multiplied by a power of ten stated on the axis, e.g. "w = h - h0 (x 10^-3)". The drop's
wetted interval is shaded across the panel.

``walls="auto"`` chooses: the deflection view when the largest |w| over the kept profiles is
below :data:`SMALL` (5 %) of the undeformed half-gap there, and not zero (a channel that does
not bend shows its gap); the gap view otherwise. ``"gap"`` or ``"deflection"`` forces either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bendoframe.results.plots.units import Axes
from bendoframe.results.result import Result

VIEWS = ("auto", "gap", "deflection")
STRIP_COLOUR = "0.15"
#: The largest |w| / h0 drawn as a deflection when the view is chosen automatically.
SMALL = 0.05
#: Room above and below the drawn strips, as a fraction of what they span.
MARGIN = 0.15


@dataclass(frozen=True)
class WallView:
    """One way of drawing the strips: the y each strip is drawn at, the axis label and limits."""

    kind: str  # "gap" or "deflection"
    #: Drawn units per model unit of h (a gap's, or a deflection's with its power of ten).
    scale: float
    label: str
    limits: tuple[float, float]
    #: The undeformed half-gap h0 on the profiles' points.
    h0: np.ndarray

    def strips(self, h: np.ndarray) -> list[np.ndarray]:
        """The drawn y of each strip for the half-gap ``h``: ``[+h, -h]``, or ``[w]``."""
        if self.kind == "gap":
            return [h * self.scale, -h * self.scale]
        return [(h - self.h0) * self.scale]


def wall_view(result: Result, units: Axes, walls: str = "auto") -> WallView:
    """The view ``walls`` asks for (``"auto"``: by the rule above) of a run that kept profiles."""
    if walls not in VIEWS:
        raise ValueError(f"walls: one of {', '.join(VIEWS)} (got {walls!r})")
    h, h0 = result.profile_h, result.profile_h0
    w = h - h0
    relative = float(np.max(np.abs(w) / h0))
    if walls == "auto":
        walls = "deflection" if 0.0 < relative < SMALL else "gap"
    if walls == "gap":
        top = float(np.max(h)) * units.gap * (1.0 + MARGIN)
        return WallView("gap", units.gap, units.gap_label, (-top, top), h0)
    largest = float(np.max(np.abs(w)))
    power = math.floor(math.log10(largest * units.gap)) if largest > 0.0 else 0
    scale = units.gap / 10.0**power
    low, high = min(0.0, float(w.min())) * scale, max(0.0, float(w.max())) * scale
    pad = MARGIN * (high - low) or 1.0
    return WallView("deflection", scale, deflection_label(power, units.gap_unit), (low - pad, high + pad), h0)


def deflection_label(power: int, unit: str) -> str:
    """``$w = h - h_0$ ($\\times 10^{-3}$)``, with the unit of a laboratory run (``mm``)."""
    scale = [rf"$\times 10^{{{power}}}$"] if power else []
    shown = " ".join(scale + ([unit] if unit else []))
    return r"$w = h - h_0$" + (f" ({shown})" if shown else "")
