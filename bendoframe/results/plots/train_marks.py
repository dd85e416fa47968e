"""Drawing a train: each drop in its own colour, and its merges and departures marked.

A drop keeps one colour in every panel and frame, chosen by its place in the scene (drop 0
is the single drop's colour, so a train that ends as drop 0 ends in it). Each event is a
dotted vertical line in the path and speed panels with a short label at the bottom
(``0+1`` for drops 0 and 1 merging, ``1 out`` for drop 1 leaving), and a note in the
frames of an animation after it (:func:`event_note`).
"""

from __future__ import annotations

from typing import Any

from bendoframe.extras import needs
from bendoframe.results import drop_paths
from bendoframe.results.plots.units import Axes
from bendoframe.results.result import Result

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.axes import Axes as MplAxes

#: One colour per drop, by its place in the scene: the single drop's blue first; no red
#: (the speed panel's) and no grey (the strips').
DROP_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
                "tab:cyan")
EVENT_COLOUR = "0.35"


def drop_colour(drop: int) -> str:
    """The colour of drop ``drop`` (the palette repeats past eight drops)."""
    return DROP_COLOURS[drop % len(DROP_COLOURS)]


def is_train(result: Result) -> bool:
    """True when the run's scene held more than one drop."""
    return result.drop_x_plus.shape[1] > 1


def draw_paths(ax: MplAxes, result: Result, units: Axes) -> None:
    """Each drop's x_+(t) (solid) and x_-(t) (dashed) over its own life, its wetted length shaded."""
    for drop in range(result.drop_x_plus.shape[1]):
        path = drop_paths.drop_path(result, drop)
        t, colour = path.t * units.time, drop_colour(drop)
        ax.fill_between(t, path.x_minus * units.length, path.x_plus * units.length, color=colour, alpha=0.25,
                        lw=0)
        ax.plot(t, path.x_plus * units.length, color=colour, label=f"drop {drop}")
        ax.plot(t, path.x_minus * units.length, color=colour, ls="--")


def draw_speeds(ax: MplAxes, result: Result, units: Axes, scale: float) -> None:
    """Each drop's dx_+/dt (solid) and dx_-/dt (dashed) in its colour."""
    for drop in range(result.drop_x_plus.shape[1]):
        path = drop_paths.drop_path(result, drop)
        t, colour = path.t * units.time, drop_colour(drop)
        ax.plot(t, path.dx_plus * scale, color=colour, label=rf"$\dot x_+$ {drop}")
        ax.plot(t, path.dx_minus * scale, color=colour, ls="--")


def event_label(event: dict[str, Any]) -> str:
    """A short label: ``0+1`` for a merge of drops 0 and 1, ``1 out`` for drop 1 leaving."""
    drops = event["drops"]
    return f"{drops[0]}+{drops[1]}" if event["kind"] == "merged" else f"{drops[0]} out"


def mark_events(ax: MplAxes, result: Result, units: Axes) -> None:
    """A dotted vertical line at each merge and departure, labelled at the bottom of the panel."""
    for event in drop_paths.events(result):
        t = event["t"] * units.time
        ax.axvline(t, color=EVENT_COLOUR, lw=0.8, ls=":")
        ax.annotate(event_label(event), (t, 0.0), xycoords=("data", "axes fraction"), xytext=(2, 2),
                    textcoords="offset points", ha="left", va="bottom", fontsize=7, color=EVENT_COLOUR,
                    rotation=90)


def event_note(events: list[dict[str, Any]], t: float, window: float, units: Axes) -> str:
    """What happened in the ``window`` of time up to ``t``: ``drops 0 and 1 merge at t = 0.485
    tau_c``, ``drop 1 leaves by x = 1 at ...``, the latest last ('' when nothing did)."""
    notes = []
    for event in events:
        if not t - window <= event["t"] <= t:
            continue
        drops = event["drops"]
        what = (f"drops {drops[0]} and {drops[1]} merge" if event["kind"] == "merged"
                else f"drop {drops[0]} leaves by x = {event['end']}")
        notes.append(f"{what} at {units.clock(event['t'])}")
    return "; ".join(notes)
