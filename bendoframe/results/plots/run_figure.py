"""One figure of a run: the meniscus paths, the drop's speed, and the channel at a few times
(every drop of a train, :mod:`.train_marks`).

Drawn with matplotlib's object-oriented ``Figure`` on the Agg canvas (no pyplot state, no
display); the file format follows the suffix (``.png``, ``.svg``, ``.pdf``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.results.plots.train_marks import (
    draw_paths,
    draw_speeds,
    drop_colour,
    is_train,
    mark_events,
)
from bendoframe.results.plots.units import Axes, axes_for
from bendoframe.results.result import Result
from bendoframe.results.result_view import Wall

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.axes import Axes as MplAxes
    from matplotlib.figure import Figure

FORMATS = (".png", ".svg", ".pdf")
DROP_COLOUR = "tab:blue"
STRIP_COLOUR = "0.15"


def draw_channel(ax: MplAxes, wall: Wall, units: Axes) -> None:
    """Both strips at +-h(x) and each drop shaded between them on its x_- <= x <= x_+ (a
    train's drops each in its colour, :func:`.train_marks.drop_colour`)."""
    x, h = wall.x * units.length, wall.h * units.gap
    ax.plot(x, h, color=STRIP_COLOUR, lw=1.5)
    ax.plot(x, -h, color=STRIP_COLOUR, lw=1.5)
    for drop, x_minus, x_plus in wall.drops or ((0, wall.x_minus, wall.x_plus),):
        inside = np.linspace(x_minus, x_plus, 60)
        h_in = np.interp(inside, wall.x, wall.h) * units.gap
        ax.fill_between(inside * units.length, -h_in, h_in, color=drop_colour(drop), alpha=0.55, lw=0)
    ax.axhline(0.0, color="0.7", lw=0.5, ls=":")


def snapshot_times(result: Result, count: int) -> np.ndarray:
    """``count`` times evenly spaced over the run, its start and end included."""
    return np.linspace(float(result.t[0]), float(result.t[-1]), max(count, 2))


def draw(result: Result, path: str | Path | None = None, snapshots: int = 4) -> Figure:
    """Draw ``result``; write it to ``path`` (by suffix: PNG, SVG or PDF) if given.

    Top left: x_-(t) and x_+(t) with the wetted length shaded. Top right: the speeds
    dx_+/dt (the kinematic condition, eq. S18) and dx_-/dt. Bottom: the channel at ``snapshots`` times
    evenly spaced over the run, the drop shaded. A train's drops are drawn each in its own
    colour over its own life, its merges and departures marked in the top panels
    (:mod:`.train_marks`).
    """
    if path is not None and Path(path).suffix.lower() not in FORMATS:
        raise ValueError(f"{path}: a plot is {', '.join(FORMATS)} (by suffix)")
    units = axes_for(result)
    n = max(snapshots, 2)
    fig = Figure(figsize=(2.4 * n, 6.0), layout="constrained")
    grid = fig.add_gridspec(2, n)
    paths = fig.add_subplot(grid[0, : n // 2])
    speed = fig.add_subplot(grid[0, n // 2:])
    scale = units.length / units.time
    if is_train(result):
        draw_paths(paths, result, units)
        times, speeds = draw_speeds(speed, result, units, scale)
        for ax in (paths, speed):
            mark_events(ax, result, units)
    else:
        times, speeds = _single_drop(paths, speed, result, units, scale)
    paths.set(xlabel=units.time_label, ylabel=units.length_label, title="menisci")
    paths.legend(fontsize=8, loc="best")
    unit = "mm/s" if units.time_unit == "s" else r"$L/\tau_c$"
    speed.set(xlabel=units.time_label, ylabel=f"speed ({unit})", title="drop speed")
    _clip_start(speed, times, speeds)
    speed.legend(fontsize=8, loc="best")
    if result.profile_t.size:
        gmax = float(np.max(result.profile_h)) * units.gap * 1.08
        for i, ts in enumerate(snapshot_times(result, n)):
            ax = fig.add_subplot(grid[1, i])
            draw_channel(ax, result.wall(float(ts)), units)
            ax.set(ylim=(-gmax, gmax), xlabel=units.length_label, title=units.clock(float(ts)))
            if i == 0:
                ax.set_ylabel(units.gap_label)
    status = result.status.value + (f" ({result.message})" if result.message else "")
    fig.suptitle(f"{_scene_label(result)}: {status}", fontsize=9)
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def _single_drop(paths: MplAxes, speed: MplAxes, result: Result, units: Axes,
                 scale: float) -> tuple[np.ndarray, np.ndarray]:
    """The drop's menisci and their speeds; the speeds drawn and their times."""
    t = result.t * units.time
    paths.fill_between(t, result.x_minus * units.length, result.x_plus * units.length,
                       color=DROP_COLOUR, alpha=0.25, lw=0, label="drop")
    paths.plot(t, result.x_plus * units.length, color=DROP_COLOUR, label=r"$x_+$")
    paths.plot(t, result.x_minus * units.length, color=DROP_COLOUR, ls="--", label=r"$x_-$")
    back, front = result.speeds()
    speed.plot(t, front * scale, color="tab:red", label=r"$\dot x_+$")
    speed.plot(t, back * scale, color="tab:red", ls="--", label=r"$\dot x_-$")
    return np.concatenate([result.t, result.t]), np.concatenate([front, back]) * scale


def _clip_start(ax: MplAxes, t: np.ndarray, values: np.ndarray) -> None:
    """Scale the speed axis to the run after its first 5 %: the flat initial wall is out
    of equilibrium, and its brief transient would otherwise flatten the rest (``t``: the
    time of each value, model units)."""
    late = t >= t.min() + 0.05 * (t.max() - t.min())
    if late.sum() < 2:
        return
    lo, hi = float(values[late].min()), float(values[late].max())
    pad = 0.15 * (hi - lo) or 0.1 * abs(hi) or 1.0
    if values.min() < lo - pad or values.max() > hi + pad:
        ax.set_ylim(lo - pad, hi + pad)
        ax.annotate("start off scale", (0.99, 0.97), xycoords="axes fraction", ha="right", va="top",
                    fontsize=7, color="0.4")


def _scene_label(result: Result) -> str:
    nu = result.derived.get("bendability", result.scene.get("physics", {}).get("bendability"))
    if nu is not None and is_train(result):
        return rf"$\nu = {nu:.3g}$, {result.drop_x_plus.shape[1]} drops"
    V = result.derived.get("relative_volume", (result.scene.get("drop") or {}).get("volume"))
    if nu is None or V is None:
        return "run"
    return rf"$\nu = {nu:.3g}$, $\hat V = {V:.3g}$"
