"""The supplement's small-drop figure: nu t_0.7 against V_hat for nu = 4, ..., 9.

Left, the supplement's axes: nu t_0.7 against V_hat with the asymptote
nu t_0.7 = 6 (1 - X) / (X V_hat) = 2.5714 / V_hat (eq. E:asy_result). Right, the same
data as nu V_hat t_0.7, which must approach the constant 2.5714 as V_hat -> 0 for every
nu: the curves' convergence to the dashed line is the check of the numerics against the
asymptotics.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.figures.asymptotics import small_volume_prefactor
from bendoframe.studies.figures.common import FigureData, Settings, finish, run_grid
from bendoframe.studies.sweep import t_X_column

with needs("bendoframe.studies.figures", "figures"):
    import pandas as pd
    from matplotlib.figure import Figure

X = 0.7
FULL = {"nus": [4.0, 5.0, 6.0, 7.0, 8.0, 9.0], "volumes": [0.07, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5]}
QUICK = {"nus": [4.0, 6.0], "volumes": [0.1, 0.2]}


def make(out_dir: str | Path, settings: Settings | None = None) -> FigureData:
    """Compute and draw the figure; write ``small-volume.png``, ``.csv`` and ``.json``."""
    start = time.perf_counter()
    settings = settings or Settings()
    out_dir = Path(out_dir)
    grid = QUICK if settings.quick else FULL
    table = run_grid(
        settings.sweep_dir(out_dir, "small-volume"),
        settings,
        {"physics.bendability": grid["nus"], "drop.volume": grid["volumes"]},
        x_plus=X,
    )
    t = table[t_X_column(X)]
    data = pd.DataFrame(
        {
            "nu": table["nu"],
            "V_hat": table["V_hat"],
            "status": table["status"],
            "nu_t_07": table["nu"] * t,
            "nu_V_t_07": table["nu"] * table["V_hat"] * t,
            "volume_drift": table["volume_drift"],
            "message": table["message"],
        }
    ).sort_values(["nu", "V_hat"], ignore_index=True)
    c = small_volume_prefactor(X)

    fig = Figure(figsize=(8.0, 3.6), layout="constrained")
    left, right = fig.subplots(1, 2)
    # empty where the drop did not reach the end (walls touched), so a curve breaks there
    for nu, curve in data.groupby("nu"):
        left.plot(curve["V_hat"], curve["nu_t_07"], "-o", ms=3, label=rf"$\nu = {nu:g}$")
        right.plot(curve["V_hat"], curve["nu_V_t_07"], "-o", ms=3, label=rf"$\nu = {nu:g}$")
    vs = np.linspace(0.5 * min(grid["volumes"]), max(grid["volumes"]), 100)
    left.plot(vs, c / vs, "k--", label=rf"${c:.4f}/\hat V$")
    right.axhline(c, color="k", ls="--", label=rf"${c:.4f}$")
    left.set(xlabel=r"$\hat V$", ylabel=r"$\nu\, t_{0.7}$", yscale="log")
    right.set(
        xlabel=r"$\hat V$", ylabel=r"$\nu \hat V t_{0.7}$", xlim=(0.0, None), ylim=(0.0, 1.15 * c)
    )
    left.legend(fontsize=7)
    right.legend(fontsize=7)
    notes = {
        "x_plus0": X,
        "case_wall_s_total": float(table["wall_s"].sum()),
        "X": X,
        "asymptote": c,
        "nus": grid["nus"],
        "volumes": grid["volumes"],
    }
    return finish("small-volume", out_dir, fig, data, settings, start, notes)
