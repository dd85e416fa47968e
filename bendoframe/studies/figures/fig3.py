"""Fig. 3 of the paper: t_0.7 / tau_c against 1 / (|nu| V_hat) on log axes.

Numerical curves for V_hat = 0.2, 0.3, 0.4, 0.5 (x_+(0) = 0.7), the small-V_hat
asymptote t_0.7 = 2.5714 / (|nu| V_hat) (eq. 7; supplement eq. E:asy_result), and
optionally laboratory points from a CSV file (see :func:`read_laboratory_points`).
Cases whose walls touch never reach the end and are left off the curves (they stay in
the data file with their status).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.scenes.laboratory import Laboratory
from bendoframe.studies.figures.asymptotics import small_volume_prefactor, small_volume_t_X
from bendoframe.studies.figures.common import FigureData, Settings, finish, run_grid
from bendoframe.studies.sweep import t_X_column

with needs("bendoframe.studies.figures", "figures"):
    import pandas as pd
    from matplotlib.figure import Figure

X = 0.7
FULL = {"volumes": [0.2, 0.3, 0.4, 0.5], "nus": [float(v) for v in np.geomspace(0.25, 10.0, 12)]}
QUICK = {"volumes": [0.2, 0.5], "nus": [1.0, 4.0]}
_LAB_FIELDS = tuple(f for f in Laboratory.model_fields if f != "drop_length")


def read_laboratory_points(path: str | Path) -> pd.DataFrame:
    """Laboratory t_0.7 as points of fig. 3: columns ``abscissa`` = 1/(|nu| V_hat), ``t_07``.

    The CSV holds either dimensionless columns ``nu, V_hat, t_07`` (t_0.7 / tau_c), or the
    :class:`~bendoframe.scenes.laboratory.Laboratory` fields (SI units, drop volume in uL, angle
    in degrees) and the measured ``t_07_s`` in seconds, from which nu, V_hat and tau_c
    (column ``tau_c_s``) are derived as in the paper. An optional ``label`` column groups
    the points.
    """
    raw = pd.read_csv(path)
    if {"nu", "V_hat", "t_07"} <= set(raw.columns):
        out = raw[["nu", "V_hat", "t_07"]].astype(float)
    elif set(_LAB_FIELDS) | {"t_07_s"} <= set(raw.columns):
        rows = []
        for i, row in raw.iterrows():
            try:
                lab = Laboratory(**{k: float(row[k]) for k in _LAB_FIELDS})
            except ValueError as exc:
                raise ValueError(f"{path}: row {i + 1}: {exc}") from None
            rows.append(
                {
                    "nu": lab.bendability,
                    "V_hat": lab.relative_volume,
                    "t_07": float(row["t_07_s"]) / lab.capillary_time,
                    "tau_c_s": lab.capillary_time,
                }
            )
        out = pd.DataFrame(rows, columns=["nu", "V_hat", "t_07", "tau_c_s"])
    else:
        raise ValueError(
            f"{path}: a laboratory CSV has columns nu, V_hat, t_07 (dimensionless) or "
            f"{', '.join(_LAB_FIELDS)}, t_07_s (SI); got {', '.join(raw.columns)}"
        )
    out["abscissa"] = 1.0 / (out["nu"].abs() * out["V_hat"])
    out["label"] = raw["label"].astype(str) if "label" in raw else "experiment"
    return out


def _one_channel(points: pd.DataFrame | None) -> float | None:
    """tau_c in seconds when every laboratory point shares one channel (and so one tau_c)."""
    if points is None or "tau_c_s" not in points or points["tau_c_s"].isna().any():
        return None
    tau = points["tau_c_s"].to_numpy(dtype=float)
    return float(tau[0]) if np.allclose(tau, tau[0], rtol=1e-9, atol=0.0) else None


def make(
    out_dir: str | Path, settings: Settings | None = None, lab: str | Path | None = None
) -> FigureData:
    """Compute and draw fig. 3; write ``fig3.png``, ``fig3.csv`` and ``fig3.json`` in ``out_dir``."""
    start = time.perf_counter()
    settings = settings or Settings()
    out_dir = Path(out_dir)
    grid = QUICK if settings.quick else FULL
    points = read_laboratory_points(lab) if lab is not None else None
    table = run_grid(
        settings.sweep_dir(out_dir, "fig3"),
        settings,
        {"drop.volume": grid["volumes"], "physics.bendability": grid["nus"]},
        x_plus=0.7,
    )
    col = t_X_column(X)
    data = pd.DataFrame(
        {
            "V_hat": table["V_hat"],
            "nu": table["nu"],
            "status": table["status"],
            "abscissa": 1.0 / (table["nu"].abs() * table["V_hat"]),
            "t_07": table[col],
            "t_07_small_volume": small_volume_t_X(X, table["nu"], table["V_hat"]),
            "volume_drift": table["volume_drift"],
            "message": table["message"],
        }
    ).sort_values(["V_hat", "abscissa"], ignore_index=True)

    fig = Figure(figsize=(5.2, 4.0), layout="constrained")
    ax = fig.add_subplot()
    # t_07 is empty where the drop did not reach the end, so a curve breaks there
    for V, curve in data.groupby("V_hat"):
        ax.plot(curve["abscissa"], curve["t_07"], "-o", ms=3, label=rf"$\hat V = {V:g}$")
    xs = np.geomspace(data["abscissa"].min() / 2, data["abscissa"].max() * 2, 50)
    ax.plot(
        xs, small_volume_prefactor(X) * xs, "k--", label=r"$\hat V \ll 1$: $6(1-X)/(X|\nu|\hat V)$"
    )
    if points is not None:
        for label, group in points.groupby("label"):
            ax.plot(group["abscissa"], group["t_07"], "s", ms=4, mfc="none", label=label)
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=r"$1/(|\nu|\hat V)$",
        ylabel=r"$t_{0.7}/\tau_c$",
        title=r"Fig. 3: $x_+(0) = 0.7$",
    )
    ax.legend(fontsize=7)
    tau = _one_channel(points)
    if tau is not None:  # one laboratory channel: its seconds on the right
        seconds = ax.secondary_yaxis("right", functions=(lambda t: t * tau, lambda s: s / tau))
        seconds.set_ylabel(rf"$t_{{0.7}}$ (s), $\tau_c = {tau:.3g}$ s")
    extra = {"laboratory": points} if points is not None else {}
    notes = {
        "x_plus0": 0.7,
        "case_wall_s_total": float(table["wall_s"].sum()),
        "X": X,
        "volumes": grid["volumes"],
        "nus": grid["nus"],
    }
    return finish("fig3", out_dir, fig, data, settings, start, notes, extra)
