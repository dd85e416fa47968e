"""One figure of a run: the meniscus paths, the drop's speed, and the channel at a few times
(every drop of a train, :mod:`.train_marks`).

The speed panel is scaled to the bulk of the run (:mod:`.speed_scale`), the channel drawn
as its gap or, where that would hide it, as the strip's deflection (:mod:`.wall_view`),
with the support's clamps (:mod:`~bendoframe.results.plots.supports`); the title says how the run ended
(:mod:`.titles`). Drawn with matplotlib's object-oriented ``Figure`` on the Agg canvas (no
pyplot state, no display); the file format follows the suffix (``.png``, ``.svg``, ``.pdf``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.results.atomic_file import replacing
from bendoframe.results.plots.speed_scale import fit_speeds
from bendoframe.results.plots.supports import draw_supports, x_limits
from bendoframe.results.plots.titles import figure_title
from bendoframe.results.plots.train_marks import (
    draw_paths,
    draw_speeds,
    drop_colour,
    is_train,
    mark_events,
)
from bendoframe.results.plots.units import Axes, axes_for
from bendoframe.results.plots.wall_view import STRIP_COLOUR, WallView, wall_view
from bendoframe.results.result import Result
from bendoframe.results.result_view import Wall

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.axes import Axes as MplAxes
    from matplotlib.figure import Figure

FORMATS = (".png", ".svg", ".pdf")
DROP_COLOUR = "tab:blue"


def draw_channel(ax: MplAxes, wall: Wall, units: Axes, view: WallView) -> None:
    """The strips as ``view`` draws them and each drop shaded on its x_- <= x <= x_+ (a train's
    drops each in its colour, :func:`.train_marks.drop_colour`): between the strips in the gap
    view, across the panel in the deflection view."""
    x = wall.x * units.length
    for strip in view.strips(wall.h):
        ax.plot(x, strip, color=STRIP_COLOUR, lw=1.5)
    for drop, x_minus, x_plus in wall.drops or ((0, wall.x_minus, wall.x_plus),):
        inside = np.linspace(x_minus, x_plus, 60)
        if view.kind == "gap":
            h_in = np.interp(inside, wall.x, wall.h) * view.scale
            ax.fill_between(inside * units.length, -h_in, h_in, color=drop_colour(drop), alpha=0.55, lw=0)
        else:
            ax.fill_between(inside * units.length, 0.0, 1.0, transform=ax.get_xaxis_transform(),
                            color=drop_colour(drop), alpha=0.3, lw=0)
    ax.axhline(0.0, color="0.7", lw=0.5, ls=":")


def snapshot_times(result: Result, count: int) -> np.ndarray:
    """``count`` times evenly spaced over the run, its start and end included."""
    return np.linspace(float(result.t[0]), float(result.t[-1]), max(count, 2))


def draw(result: Result, path: str | Path | None = None, snapshots: int = 4, walls: str = "auto") -> Figure:
    """Draw ``result``; write it to ``path`` (by suffix: PNG, SVG or PDF) if given.

    Top left: x_-(t) and x_+(t) with the wetted length shaded. Top right: the speeds
    dx_+/dt (the kinematic condition, eq. S18) and dx_-/dt on the scale of the bulk of the
    run, a speed off it marked with its peak. Bottom: the channel at ``snapshots`` times
    evenly spaced over the run, the drop shaded, as ``walls`` asks (``"gap"``,
    ``"deflection"`` or ``"auto"``: :mod:`.wall_view`). A train's drops are drawn each in its
    own colour over its own life, its merges and departures marked in the top panels
    (:mod:`.train_marks`).
    """
    if path is not None and Path(path).suffix.lower() not in FORMATS:
        raise ValueError(f"{path}: a plot is {', '.join(FORMATS)} (by suffix)")
    units = axes_for(result)
    view = wall_view(result, units, walls) if result.profile_t.size else None
    n = max(snapshots, 2)
    fig = Figure(figsize=(2.4 * n, 6.0), layout="constrained")
    grid = fig.add_gridspec(2, n)
    paths = fig.add_subplot(grid[0, : n // 2])
    speed = fig.add_subplot(grid[0, n // 2:])
    scale = units.length / units.time
    if is_train(result):
        draw_paths(paths, result, units)
        draw_speeds(speed, result, units, scale)
    else:
        _single_drop(paths, speed, result, units, scale)
    fit_speeds(speed, units.speed_unit)
    if is_train(result):
        for ax in (paths, speed):
            mark_events(ax, result, units)
    paths.set(xlabel=units.time_label, ylabel=units.length_label, title="menisci")
    paths.legend(fontsize=8, loc="best")
    speed.set(xlabel=units.time_label, ylabel=f"speed ({units.speed_unit})", title="drop speed")
    speed.legend(fontsize=8, loc="best")
    if view is not None:
        for i, ts in enumerate(snapshot_times(result, n)):
            ax = fig.add_subplot(grid[1, i])
            draw_channel(ax, result.wall(float(ts)), units, view)
            draw_supports(ax, result, units, view)
            ax.set(xlim=x_limits(result, units), ylim=view.limits, xlabel=units.length_label,
                   title=units.clock(float(ts)))
            if i == 0:
                ax.set_ylabel(view.label)
    fig.suptitle(figure_title(result, units), fontsize=9)
    if path is not None:  # whole or not at all: an interrupted save leaves the old file
        with replacing(path) as tmp:
            fig.savefig(tmp, dpi=120, format=Path(path).suffix.lstrip(".").lower() or None)
    return fig


def _single_drop(paths: MplAxes, speed: MplAxes, result: Result, units: Axes, scale: float) -> None:
    """The drop's menisci and their speeds."""
    t = result.t * units.time
    paths.fill_between(t, result.x_minus * units.length, result.x_plus * units.length,
                       color=DROP_COLOUR, alpha=0.25, lw=0, label="drop")
    paths.plot(t, result.x_plus * units.length, color=DROP_COLOUR, label=r"$x_+$")
    paths.plot(t, result.x_minus * units.length, color=DROP_COLOUR, ls="--", label=r"$x_-$")
    back, front = result.speeds()
    speed.plot(t, front * scale, color="tab:red", label=r"$\dot x_+$")
    speed.plot(t, back * scale, color="tab:red", ls="--", label=r"$\dot x_-$")
