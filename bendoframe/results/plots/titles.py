"""What a figure and an animation frame say on top: the scene's nu and V_hat, a laboratory
run's own scales, and how the run ended in words.

The words are the status's own (:meth:`~bendoframe.interfaces.status.Status.words`, which
``bendoframe run``'s summary prints too), with each end named by how the support holds it
("the drop left by the free end x = L") where the result records that.
"""

from __future__ import annotations

from textwrap import shorten

from bendoframe.interfaces.status import Status
from bendoframe.results.plots.train_marks import is_train
from bendoframe.results.plots.units import Axes
from bendoframe.results.result import Result


def scene_label(result: Result) -> str:
    """nu and V_hat (a train's: its drops and each one's V_hat); ``"run"`` if the result has neither."""
    nu = result.derived.get("bendability", result.scene.get("physics", {}).get("bendability"))
    if nu is not None and is_train(result):
        volumes = [d.get("volume") for d in result.scene.get("drops") or []]
        each = "" if result.scene.get("laboratory") or None in volumes else (
            r", $\hat V$ = " + ", ".join(f"{v:.3g}" for v in volumes))
        return rf"$\nu = {nu:.3g}$, {result.drop_x_plus.shape[1]} drops{each}"
    V = result.derived.get("relative_volume", (result.scene.get("drop") or {}).get("volume"))
    if nu is None or V is None:
        return "run"
    return rf"$\nu = {nu:.3g}$, $\hat V = {V:.3g}$"


def laboratory_line(result: Result, units: Axes) -> str:
    """A laboratory run's strip, gap, drop and capillary time (``""`` for a dimensionless run)."""
    if not units.laboratory:
        return ""
    volume = (result.scene.get("laboratory") or {}).get("drop_volume")
    drop = "" if volume is None else f", drop {volume:.3g} µL"
    return rf"L = {units.length:.3g} mm, $2H_0$ = {2 * units.gap:.3g} mm{drop}, $\tau_c$ = {units.time:.3g} s"


def ending(result: Result, units: Axes) -> str:
    """How the run ended, when, and for a failed run why: "the drop left by the free end
    x = L at t = 0.972 tau_c"."""
    ends = result.ends

    def named(end: int) -> str:
        return ("the end " if ends is None else f"the {ends[end]} end ") + units.end(end)

    words = result.status.words(named(0), named(1), "the last drop" if is_train(result) else "the drop")
    said = f"{words} at {units.clock(float(result.t[-1]))}"
    if result.status is Status.FAILED and result.message:
        said += f": {shorten(result.message, 110)}"
    return said


def figure_title(result: Result, units: Axes) -> str:
    """The summary figure's title: the scene (and a laboratory run's scales), then its end."""
    scales = laboratory_line(result, units)
    return f"{scene_label(result)}{'; ' + scales if scales else ''}\n{ending(result, units)}"


def frame_title(result: Result, units: Axes, t: float) -> str:
    """An animation frame's title: the scene and the clock."""
    return f"{scene_label(result)}    {units.clock(t)}"
