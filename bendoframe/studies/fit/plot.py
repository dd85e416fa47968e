"""Figures of a fit (matplotlib, the ``plots`` extra): the track against the best-fit
model with the residuals below, and a corner plot of a posterior sample."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.ndimage import gaussian_filter

from bendoframe.extras import needs
from bendoframe.studies.fit.fit_track import TrackFit
from bendoframe.studies.fit.posterior_summary import LEVELS, credible_intervals


def _pyplot():
    with needs("a fit's plots (bendoframe fit --plot, --corner)", "plots"):
        import matplotlib

        matplotlib.use("Agg")  # files only: no display is needed or wanted
        import matplotlib.pyplot as plt

    return plt


def plot_fit(fits: list[TrackFit], path: str | Path) -> Path:
    """Data, best-fit model path (dense) and residuals of each track, in the track's units."""
    plt = _pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 1]})
    for i, f in enumerate(fits):
        colour = f"C{i % 10}"
        tr, pred = f.track, f.prediction
        label = tr.name if len(fits) > 1 else "measured"
        top.errorbar(tr.t, tr.x_plus, yerr=tr.sigma_plus, fmt="o", ms=3, color=colour, label=f"{label} $x_+$")
        if tr.x_minus is not None:
            top.errorbar(tr.t, tr.x_minus, yerr=tr.sigma_minus, fmt="s", ms=3, mfc="none", color=colour,
                         label=f"{label} $x_-$")
        if pred.result is not None:
            res = pred.result
            t_dense = pred.track_time(res.t)
            top.plot(t_dense, res.x_plus * pred.length_factor, "-", color=colour, lw=1.2,
                     label="best fit" if i == 0 else None)
            if tr.x_minus is not None:
                top.plot(t_dense, res.x_minus * pred.length_factor, "--", color=colour, lw=1.0)
        n = tr.t.size
        bottom.plot(tr.t, f.residuals[:n], "o", ms=3, color=colour)
        if tr.x_minus is not None:
            bottom.plot(tr.t, f.residuals[n:], "s", ms=3, mfc="none", color=colour)
    time_unit, length_unit = fits[0].model.units
    top.set_ylabel(f"meniscus position ({length_unit})")
    top.legend(fontsize="small")
    bottom.axhline(0.0, color="k", lw=0.8)
    bottom.set_xlabel(f"t ({time_unit})")
    bottom.set_ylabel("residual" + (" / $\\sigma$" if fits[0].track.has_uncertainties else f" ({length_unit})"))
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_corner(samples: np.ndarray, keys: list[str], path: str | Path, best: np.ndarray | None = None) -> Path:
    """Histograms of each parameter on the diagonal, 2-D histograms of each pair below it.

    The diagonal marks the median (solid), the equal-tailed 68 % (dashed) and 95 % (dotted)
    credible intervals and titles each parameter with its median and 68 % errors; the
    pairs show the regions of highest density that hold 68 % and 95 % of the samples.
    ``best`` (the least-squares fit) is marked in red on every panel.
    """
    plt = _pyplot()
    median, intervals = credible_intervals(samples)
    k = samples.shape[1]
    fig, axes = plt.subplots(k, k, figsize=(2.6 * k + 0.6, 2.6 * k + 0.6), squeeze=False)
    for i in range(k):
        for j in range(k):
            ax = axes[i, j]
            if j > i:
                ax.set_visible(False)
                continue
            if i == j:
                ax.hist(samples[:, i], bins=30, color="C0", histtype="stepfilled", alpha=0.6)
                ax.axvline(median[i], color="k", lw=1.2, label="median")
                for level, style in zip(LEVELS, _STYLES):
                    for n, v in enumerate(intervals[level][i]):
                        ax.axvline(v, color="k", lw=1.0, ls=style,
                                   label=f"{round(100 * level)} % interval" if n == 0 else None)
                lo, hi = intervals[LEVELS[0]][i]
                ax.set_title(f"{keys[i]}\n{_with_errors(median[i], median[i] - lo, hi - median[i])}",
                             fontsize="small")
                ax.set_yticks([])
                if best is not None:
                    ax.axvline(best[i], color="C3", lw=1.2, label="best fit")
            else:
                counts, xe, ye, _ = ax.hist2d(samples[:, j], samples[:, i], bins=30, cmap="Blues")
                # the regions of the histogram smoothed over a bin (corner.py's `smooth`):
                # the raw counts of a few thousand samples would give ragged islands
                density = gaussian_filter(counts, 1.0)
                ax.contour(0.5 * (xe[1:] + xe[:-1]), 0.5 * (ye[1:] + ye[:-1]), density.T,
                           levels=_density_levels(density), colors="k", linewidths=1.0,
                           linestyles=_STYLES[::-1])
                if best is not None:
                    ax.plot(best[j], best[i], "+", color="C3", ms=10, mew=1.5)
            if i == k - 1:
                ax.set_xlabel(keys[j], fontsize="small")
            else:
                ax.set_xticklabels([])
            if j == 0 and i > 0:
                ax.set_ylabel(keys[i], fontsize="small")
            elif j > 0:
                ax.set_yticklabels([])
    fig.tight_layout()
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if k > 1:  # in the empty upper right
        fig.legend(handles, labels, fontsize="small", loc="upper right", bbox_to_anchor=(0.97, 0.97),
                   frameon=False)
    else:  # beside the one panel
        axes[0, 0].legend(handles, labels, fontsize="small", loc="center left", bbox_to_anchor=(1.02, 0.5),
                          frameon=False)
    path = Path(path)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


#: Line styles of the 68 % and 95 % intervals.
_STYLES = ("--", ":")


def _density_levels(density: np.ndarray) -> list[float]:
    """The densities above which the densest bins hold 95 % and 68 % of the samples (rising)."""
    flat = np.sort(density.ravel())[::-1]
    held = np.cumsum(flat) / flat.sum()
    levels = [flat[min(np.searchsorted(held, level), flat.size - 1)] for level in LEVELS[::-1]]
    # contour needs rising levels: a sample so narrow that both fall on one density gets one line
    return levels if levels[0] < levels[1] else [levels[1]]


def _with_errors(value: float, minus: float, plus: float) -> str:
    """``value^{+plus}_{-minus}`` in mathtext, all to the smaller error's second significant digit."""
    smallest = min(minus, plus)
    if not smallest > 0:  # a sample without spread on one side
        return f"${value:.6g}^{{+{plus:.2g}}}_{{-{minus:.2g}}}$"
    digits = max(0, 1 - math.floor(math.log10(smallest)))
    return f"${value:.{digits}f}^{{+{plus:.{digits}f}}}_{{-{minus:.{digits}f}}}$"
