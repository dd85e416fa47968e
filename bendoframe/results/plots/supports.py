"""The support drawn at the strip's ends: a hatched block where the strip is clamped, a
triangle where it is pinned (held in place, free to turn), nothing at a free or sliding end.

How each end is held comes from the result (:attr:`Result.ends`, the support's own
conditions as the run recorded them), never assumed: the paper's strip has its clamp at
x = 0, a clamped/clamped strip one at each end, a mirrored strip its clamp at x = L. A file
written before the ends were recorded is drawn without marks.
"""

from __future__ import annotations

from bendoframe.extras import needs
from bendoframe.results.plots.units import Axes
from bendoframe.results.plots.wall_view import STRIP_COLOUR, WallView
from bendoframe.results.result import Result

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.axes import Axes as MplAxes
    from matplotlib.patches import Rectangle

#: Room beyond a held end for its mark, as a fraction of the strip's length.
BEYOND = 0.04
#: A mark's height, as a fraction of the panel's.
HEIGHT = 0.1
MARKS = {"clamped", "pinned"}


def held_ends(result: Result) -> list[tuple[int, str]]:
    """``(end, kind)`` of each end drawn with a mark: 0 or 1, ``"clamped"`` or ``"pinned"``."""
    return [(end, kind) for end, kind in enumerate(result.ends or ()) if kind in MARKS]


def x_limits(result: Result, units: Axes) -> tuple[float, float]:
    """The strip's length, with room beyond each held end for its mark."""
    held = {end for end, _ in held_ends(result)}
    room = BEYOND * units.length
    return (-room if 0 in held else 0.0, units.length + (room if 1 in held else 0.0))


def draw_supports(ax: MplAxes, result: Result, units: Axes, view: WallView) -> None:
    """A mark at each held end of each drawn strip, where the undeformed strip ends (a held
    end does not move); each mark's ``gid`` is ``"clamp"`` or ``"pin"``."""
    room = BEYOND * units.length
    bottom, top = view.limits
    size = HEIGHT * (top - bottom)
    for end, kind in held_ends(result):
        x = end * units.length
        for strip in view.strips(view.h0):
            y = float(strip[0 if end == 0 else -1])
            if kind == "clamped":
                ax.add_patch(Rectangle((x - room if end == 0 else x, y - size / 2), room, size, hatch="////",
                                       facecolor="white", edgecolor=STRIP_COLOUR, lw=0.8, gid="clamp"))
            else:  # a pin: a triangle on the strip's outer side
                ax.plot([x], [y], ls="none", marker="v" if y > 0 else "^", ms=8, mfc="white",
                        mec=STRIP_COLOUR, gid="pin")
