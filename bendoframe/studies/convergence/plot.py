"""The work-precision diagram: error against wall time, log axes, one line per series.

A series is one discretiser with one integrator at one tolerance, its points the scheme's
resolutions (cells, degrees); colour tells discretiser and integrator apart, the marker the
tolerance. The
right-hand axis reads the error as significant digits of the reference. Drawn with
matplotlib's object-oriented ``Figure`` on the Agg canvas: no pyplot state, no display.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.convergence.richardson import magnitude
from bendoframe.studies.convergence.table import ConvergenceTable

with needs("bendoframe.studies.convergence.work_precision", "convergence"):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import NullLocator

_MARKERS = "osD^vP*X<>"


_COSTS = {"wall_s": "wall time per run (s)", "cpu_s": "CPU time per run (s)",
          "total_s": "wall time per run, with set-up (s)"}


def work_precision(
    table: ConvergenceTable,
    path: str | Path | None = None,
    title: str | None = None,
    cost: str = "wall_s",
) -> Figure:
    """Draw ``table`` as a work-precision diagram; write a PNG to ``path`` if given.

    ``cost`` is the row attribute on the horizontal axis: ``wall_s`` (the integration, as
    ``bendoframe run`` reports it), ``total_s`` (with building the system) or ``cpu_s``.

    Points with zero error (a setting equal to a given reference) cannot sit on a log axis
    and are left out; failed settings are counted in the title (``title``, if given, is
    put above that line). Each point is labelled with its resolution, and the legend says
    in brackets what that resolution is (``degree``, ``cells``).
    """
    if cost not in _COSTS:
        raise ValueError(f"cost must be one of {', '.join(_COSTS)}, got {cost!r}")
    fig = Figure(figsize=(7.0, 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.set_xscale("log")
    ax.set_yscale("log")
    pairs = sorted({(r.setting.discretiser, r.setting.method) for r in table.rows})
    rtols = sorted({r.setting.rtol for r in table.rows}, reverse=True)
    markers = {pair: _MARKERS[k % len(_MARKERS)] for k, pair in enumerate(pairs)}
    colour = 0
    for pair in pairs:
        for rtol in rtols:
            pts = sorted(
                (r.setting.resolution, getattr(r, cost), r.error) for r in table.rows
                if (r.setting.discretiser, r.setting.method) == pair and r.setting.rtol == rtol
                and r.ok and r.error is not None and r.error > 0.0
            )
            if not pts:
                continue
            n, spent, err = zip(*pts)
            c = f"C{colour % 10}"
            colour += 1
            ax.plot(spent, err, marker=markers[pair], color=c, lw=1.2, ms=5,
                    label=f"{pair[0]} {pair[1]} rtol={rtol:.0e} ({table.resolution_name((*pair, rtol))})")
            for k, cost_k, err_k in zip(n, spent, err):
                ax.annotate(str(k), (cost_k, err_k), textcoords="offset points", xytext=(4, 3),
                            fontsize=6, color=c)
    ref = table.reference
    if ref.limit is not None and ref.uncertainty:
        ax.axhline(ref.uncertainty, color="0.5", ls=":", lw=1.0, label="reference uncertainty")
    ax.set_xlabel(_COSTS[cost])
    ax.set_ylabel(f"error in {table.label}" + (" (max norm)" if np.ndim(ref.limit) else ""))
    order = "" if table.observed_order is None else f", observed order {table.observed_order:.2f}"
    omitted = f"; {len(table.omissions)} of {len(table.rows)} settings omitted" if table.omissions else ""
    described = f"work-precision: {table.label}{order}{omitted}"
    ax.set_title(f"{title}\n{described}" if title else described, fontsize=9)
    ax.grid(True, which="major", alpha=0.3)
    if ax.lines:
        ax.legend(fontsize=7, loc="best")
    if ref.limit is not None and magnitude(ref.limit) > 0.0:
        _digits_axis(ax, magnitude(ref.limit))
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=150)
    return fig


def _digits_axis(ax, scale: float) -> None:
    """A right-hand axis in significant digits: d = floor(log10 |q|) + 1 - log10(2 error)."""
    e = math.floor(math.log10(scale)) + 1

    def to_digits(err):
        return e - np.log10(2.0 * np.maximum(err, 1e-300))

    def to_error(d):
        return 0.5 * 10.0 ** (e - np.asarray(d, dtype=float))

    axis = ax.secondary_yaxis("right", functions=(to_digits, to_error))
    low, high = sorted(to_digits(np.array(ax.get_ylim())))
    whole = np.arange(math.ceil(low), math.floor(high) + 1)
    ticks = whole if whole.size >= 2 else np.round(np.linspace(low, high, 4), 1)
    axis.set_yticks(ticks, [f"{d:g}" for d in ticks])
    axis.yaxis.set_minor_locator(NullLocator())
    axis.set_ylabel("significant digits")
