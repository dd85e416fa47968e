"""Figure: where a drop goes in a linearly tapered channel, over (nu, alpha) (docs/plugins/linear-taper.md).

A drop of V_hat = 0.2 starts at x_+(0) = 0.6 between clamped/free strips with
h0 = 1 + alpha x. Each point of the (nu, alpha) grid is one full-model run (finite volume,
16 cells, rtol 1e-6); the left panel shows how it ended, the right one the time it took to
reach either end. The dashed line is the small-drop (point-force) model's boundary between
"free end" and "clamp", from the same start.

Run from the repository root::

    python docs/figures/taper_map.py           # the full grid (21 x 21 runs, ~20-40 min)
    python docs/figures/taper_map.py --quick   # a coarse grid (10 x 9 runs, a few minutes)

Writes ``taper_map.png`` and ``taper_map.json`` (every run: nu, alpha, status, time, wall
time, and the message of any failed run) next to this script.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap

import bendoframe as bf

VOLUME, X_PLUS = 0.2, 0.6
OUTCOMES = ["reached_x0", "reached_x1", "walls_touch", "t_end", "failed"]
COLOURS = ["#2c7bb6", "#d7191c", "#fdae61", "#bbbbbb", "#000000"]
HERE = Path(__file__).resolve().parent


def grid(quick: bool) -> tuple[np.ndarray, np.ndarray]:
    """nu in [-10, 10] without 0 (a taper needs the sign of cos(theta)), alpha in [-0.5, 0.5]."""
    if quick:
        nu = np.array([-10, -7.5, -5, -2.5, -1, 1, 2.5, 5, 7.5, 10], dtype=float)
        return nu, np.linspace(-0.5, 0.5, 9)
    nu = np.concatenate([-np.linspace(10, 0.5, 10), [-0.25, 0.25], np.linspace(0.5, 10, 10)])
    return nu, np.linspace(-0.5, 0.5, 21)


def scene(nu: float, alpha: float, discretiser: str) -> bf.Scene:
    return bf.validate(
        {
            "channel": {"geometry": {"name": "linear-taper", "alpha": float(alpha)}},
            "drop": {"volume": VOLUME, "x_plus": X_PLUS},
            "physics": {"bendability": float(nu)},
            "numerics": {"discretiser": {"name": "finite-volume", "cells": 16} if discretiser == "finite-volume" else discretiser,
                         "rtol": 1e-6, "atol": 1e-9},
            "run": {"t_end": 1000.0},
        }
    )


def run(nu: float, alpha: float, discretiser: str = "finite-volume") -> dict:
    """One run, summarised; a failure is recorded with its message, never dropped."""
    start = time.perf_counter()
    try:
        r = bf.run_scene(scene(nu, alpha, discretiser))
        status, message, t = r.status.value, r.message, float(r.t[-1])
    except Exception as exc:  # noqa: BLE001 -- a sweep records every failure and goes on
        status, message, t = "failed", f"{type(exc).__name__}: {exc}", float("nan")
    return {
        "nu": float(nu),
        "alpha": float(alpha),
        "status": status,
        "t": t,
        "message": message,
        "wall_s": time.perf_counter() - start,
    }


def point_force_boundary(nus: np.ndarray) -> list[tuple[float, float]]:
    """The alpha at which the small-drop model switches between free end and clamp, per nu."""
    out = []
    for nu in nus:
        # the competing side: alpha > 0 for wetting, alpha < 0 for non-wetting drops
        sign = 1.0 if nu > 0 else -1.0
        lo, hi = 0.0, 0.5  # |alpha|: lo goes to the end, hi to the clamp
        if run(nu, sign * hi, "point-force")["status"] != "reached_x0":
            continue
        for _ in range(20):
            mid = 0.5 * (lo + hi)
            if run(nu, sign * mid, "point-force")["status"] == "reached_x1":
                lo = mid
            else:
                hi = mid
        out.append((float(nu), sign * 0.5 * (lo + hi)))
    return out


def plot(runs: list[dict], nus: np.ndarray, alphas: np.ndarray, boundary, quick: bool) -> Path:
    index = {(r["nu"], r["alpha"]): r for r in runs}
    code = np.array([[OUTCOMES.index(index[(n, a)]["status"]) for n in nus] for a in alphas])
    times = np.array(
        [
            [index[(n, a)]["t"] if index[(n, a)]["status"] in OUTCOMES[:2] else np.nan for n in nus]
            for a in alphas
        ]
    )
    edges = lambda v: np.concatenate(
        [[v[0] - (v[1] - v[0]) / 2], (v[1:] + v[:-1]) / 2, [v[-1] + (v[-1] - v[-2]) / 2]]
    )
    X, Y = edges(nus), edges(alphas)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    cmap = ListedColormap(COLOURS)
    left.pcolormesh(
        X, Y, code, cmap=cmap, norm=BoundaryNorm(np.arange(-0.5, len(OUTCOMES)), cmap.N)
    )
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in COLOURS]
    present = sorted(set(code.ravel()))
    left.legend(
        [handles[i] for i in present], [OUTCOMES[i] for i in present], fontsize=8, loc="lower left"
    )
    mesh = right.pcolormesh(X, Y, np.log10(times), cmap="viridis")
    fig.colorbar(mesh, ax=right, label=r"$\log_{10} t$ to reach the end or the clamp")
    for ax in (left, right):
        if boundary:
            b = np.array(boundary)
            for side in (b[:, 0] > 0, b[:, 0] < 0):
                ax.plot(b[side, 0], b[side, 1], "w--", lw=1.5)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.axvline(0.0, color="k", lw=0.5)
        ax.set_xlabel(r"bendability $\nu$")
    left.set_ylabel(r"taper $\alpha$ ($h_0 = 1 + \alpha x$)")
    grid_note = " (coarse --quick grid)" if quick else ""
    left.set_title(rf"outcome, $\hat V$ = {VOLUME}, $x_+(0)$ = {X_PLUS}{grid_note}", fontsize=9)
    right.set_title("time; dashed: point-force model's boundary", fontsize=9)
    fig.tight_layout()
    out = HERE / "taper_map.png"
    fig.savefig(out, dpi=120)
    return out


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick", action="store_true", help="a coarse grid that runs in a few minutes"
    )
    args = parser.parse_args(argv)
    nus, alphas = grid(args.quick)
    runs = [run(n, a) for a in alphas for n in nus]
    boundary = point_force_boundary(nus)
    (HERE / "taper_map.json").write_text(
        json.dumps(
            {
                "volume": VOLUME,
                "x_plus0": X_PLUS,
                "quick": args.quick,
                "runs": runs,
                "point_force_boundary": boundary,
                "failed": [r for r in runs if r["status"] == "failed"],
            },
            indent=1,
        )
    )
    return plot(runs, nus, alphas, boundary, args.quick)


if __name__ == "__main__":
    print(main())
