"""The speed axis on the scale of the motion: the bulk of the run, what runs off it marked.

A run's speeds can span orders of magnitude. The flat initial wall is out of equilibrium and
relaxes within a tiny fraction of tau_c, its menisci at a hundred L/tau_c; a drop can dash
out of the channel at its end (a laboratory run's hundreds of mm/s after a few mm/s).
Scaled to those, the motion of the rest of the run is a flat line. So the axis holds the
bulk of the run: the band between the 5th and 95th percentiles (:data:`BULK`) of the drawn
speeds sampled evenly in time, widened by its own width on either side (:data:`WIDEN`).
Sampling in time, not by step, is what makes it robust: a spike that lasts a few per cent of
the run cannot set the scale, however many steps the integrator took in it. Where a speed
runs beyond the band the axis is cut at it, and each excursion is marked at the edge it
leaves by, with an arrow and its peak value; where none does, the axis is matplotlib's own.
"""

from __future__ import annotations

import numpy as np

from bendoframe.extras import needs

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.axes import Axes as MplAxes

#: The percentiles, over the run's time, of the band of speeds the axis is built on.
BULK = (5.0, 95.0)
#: How far beyond the band the axis reaches, in widths of the band, on either side.
WIDEN = 1.0
#: Evenly spaced times the speeds are sampled at for the percentiles.
SAMPLES = 2001
MARK_COLOUR = "0.3"

Curve = tuple[np.ndarray, np.ndarray]


def band(curves: list[Curve]) -> tuple[float, float] | None:
    """The speeds the axis holds, ``(low, high)``, from ``(t, speed)`` curves; ``None`` when
    the speeds are the same over the bulk of the run (no scale to take from them)."""
    start, end = min(t[0] for t, _ in curves), max(t[-1] for t, _ in curves)
    grid = np.linspace(start, end, SAMPLES)
    sampled = np.concatenate([np.interp(grid[(grid >= t[0]) & (grid <= t[-1])], t, v) for t, v in curves])
    if sampled.size == 0:
        return None
    low, high = np.percentile(sampled, BULK)
    width = float(high - low)
    if not width > 0.0:
        return None
    return float(low) - WIDEN * width, float(high) + WIDEN * width


def excursions(curves: list[Curve], low: float, high: float) -> list[tuple[float, float]]:
    """``(t, peak)`` of each stretch of time in which a curve runs beyond ``low`` or ``high``,
    one per stretch and side (overlapping stretches of several curves are one, its largest)."""
    found: list[tuple[int, float, float, float, float]] = []  # side, start, end, t of the peak, peak
    for t, v in curves:
        for side, beyond in ((1, v > high), (-1, v < low)):
            edges = np.flatnonzero(np.diff(np.concatenate([[0], beyond.astype(int), [0]])))
            for first, stop in zip(edges[::2], edges[1::2]):
                k = first + int(np.argmax(side * v[first:stop]))
                found.append((side, float(t[first]), float(t[stop - 1]), float(t[k]), float(v[k])))
    merged: list[tuple[int, float, float, float, float]] = []
    for mark in sorted(found):
        last = merged[-1] if merged else None
        if last is not None and last[0] == mark[0] and mark[1] <= last[2]:
            bigger = mark if mark[0] * mark[4] > last[0] * last[4] else last
            merged[-1] = (last[0], last[1], max(last[2], mark[2]), bigger[3], bigger[4])
        else:
            merged.append(mark)
    return [(t_peak, peak) for _, _, _, t_peak, peak in merged]


def fit_speeds(ax: MplAxes, unit: str) -> None:
    """Scale the speed panel ``ax`` (its lines: the speeds against time) to the bulk of the run,
    and mark what runs off it with its peak in ``unit``."""
    curves = [(np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float))
              for line in ax.lines if len(line.get_xdata()) > 1]
    curves = [(t[np.isfinite(v)], v[np.isfinite(v)]) for t, v in curves]
    curves = [(t, v) for t, v in curves if t.size > 1]
    if not curves or (held := band(curves)) is None:
        return
    low, high = held
    lowest, highest = min(float(v.min()) for _, v in curves), max(float(v.max()) for _, v in curves)
    if lowest >= low and highest <= high:
        return
    pad = 0.05 * (min(high, highest) - max(low, lowest))
    ax.set_ylim(low if lowest < low else lowest - pad, high if highest > high else highest + pad)
    start, end = ax.get_xlim()
    for t, peak in excursions(curves, low, high):
        top = peak > high
        ax.annotate(f"{peak:.3g} {unit}", xy=(t, 1.0 if top else 0.0), xycoords=("data", "axes fraction"),
                    xytext=(0, -18 if top else 18), textcoords="offset points", va="top" if top else "bottom",
                    ha="left" if t < 0.5 * (start + end) else "right", fontsize=7, color=MARK_COLOUR,
                    bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 1.0},
                    arrowprops={"arrowstyle": "->", "color": MARK_COLOUR, "lw": 0.8})
