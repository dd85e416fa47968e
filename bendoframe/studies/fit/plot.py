"""Figures of a fit (matplotlib, the ``plots`` extra): the track against the best-fit
model with the residuals below, and a corner plot of a posterior sample."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.fit.fit_track import TrackFit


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


def plot_corner(samples: np.ndarray, keys: list[str], path: str | Path, truths: np.ndarray | None = None) -> Path:
    """Histograms of each parameter on the diagonal, 2-D histograms of each pair below it."""
    plt = _pyplot()
    k = samples.shape[1]
    fig, axes = plt.subplots(k, k, figsize=(2.4 * k + 0.6, 2.4 * k + 0.6), squeeze=False)
    for i in range(k):
        for j in range(k):
            ax = axes[i, j]
            if j > i:
                ax.set_visible(False)
                continue
            if i == j:
                ax.hist(samples[:, i], bins=30, color="C0", histtype="stepfilled", alpha=0.7)
                ax.set_yticks([])
            else:
                ax.hist2d(samples[:, j], samples[:, i], bins=30, cmap="Blues")
                if truths is not None:
                    ax.plot(truths[j], truths[i], "+", color="C3", ms=10)
            if truths is not None and i == j:
                ax.axvline(truths[i], color="C3")
            if i == k - 1:
                ax.set_xlabel(keys[j], fontsize="small")
            else:
                ax.set_xticklabels([])
            if j == 0 and i > 0:
                ax.set_ylabel(keys[i], fontsize="small")
            elif j > 0:
                ax.set_yticklabels([])
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
