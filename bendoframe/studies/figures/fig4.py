"""Fig. 4 of the paper: the map of t_0.7 / tau_c over (nu, V_hat), and where walls touch.

The map is computed from x_+(0) = 0.7 for nu in [-10, 10] (nu = 0 is a rigid channel:
the drop never moves, t_0.7 is infinite and the column is left blank). Cells where the
run does not reach the end (walls touch, or failed) are blank too.

The touching curve is for x_+(0) = 0.6, as in the paper's caption: for each V_hat, the
bendability nu*(V_hat) above which the free ends of the wetted strips touch (the run ends
``walls_touch``) is bracketed by bisection on 0 < nu <= nu_max. nu = 0 cannot touch (the
strips do not bend); a V_hat that does not touch at nu_max has no point on the curve.
Each bisection level is one sweep over all V_hat, so the levels run in parallel and a
rerun resumes; the map and the levels share one pool of workers
(:mod:`~bendoframe.studies.sweep.kept_workers`). Bisection assumes touching is monotone in
nu at fixed V_hat.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.figures.common import FigureData, Settings, finish, run_grid
from bendoframe.studies.sweep import t_X_column
from bendoframe.studies.sweep.kept_workers import workers_kept

with needs("bendoframe.studies.figures", "figures"):
    import pandas as pd
    from matplotlib.colors import ListedColormap, LogNorm
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

X = 0.7
TOUCH_X_PLUS0 = 0.6
FULL = {
    "nus": [float(v) for v in range(-10, 11) if v != 0],
    "volumes": [float(v) for v in np.round(np.linspace(0.1, 0.55, 10), 3)],
    "touch_volumes": [float(v) for v in np.round(np.linspace(0.1, 0.55, 10), 3)],
    "nu_max": 10.0,
    # bisection on (0, 10] to brackets of 10 / 2^10 = 0.0098 in nu: the curve to 0.01, each case
    # at the default accuracy, which resolves the gap at the threshold to 1e-3 of it
    "levels": 10,
}
QUICK = {
    "nus": [-1.0, -0.5, 0.5, 1.0],
    "volumes": [0.3],
    "touch_volumes": [0.4],
    "nu_max": 10.0,
    "levels": 1,
}


def cell_edges(centres: list[float], half_width: float) -> np.ndarray:
    """Edges of map cells around sorted ``centres``: midpoints, and half a spacing (or
    ``half_width`` for a single value) beyond the ends."""
    c = np.asarray(centres, dtype=float)
    if c.size == 1:
        return np.array([c[0] - half_width, c[0] + half_width])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def touching_curve(
    out_dir: Path, settings: Settings, volumes: list[float], nu_max: float, levels: int
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Bracket nu*(V_hat) for x_+(0) = 0.6; (curve, every case run)."""
    lo = {V: 0.0 for V in volumes}
    hi: dict[float, float | None] = {V: nu_max for V in volumes}
    note = {V: "" for V in volumes}
    runs = []
    active = list(volumes)
    for level in range(levels + 1):
        if not active:
            break
        trial = {V: hi[V] if level == 0 else 0.5 * (lo[V] + hi[V]) for V in active}
        table = run_grid(
            settings.sweep_dir(out_dir, f"fig4-touch-{level}"),
            settings,
            {"drop.volume": active, "physics.bendability": [trial[V] for V in active]},
            x_plus=TOUCH_X_PLUS0,
            combine="zip",
        )
        table["level"] = level
        runs.append(table)
        still = []
        for _, row in table.iterrows():
            V, status = row["V_hat"], row["status"]
            V = min(active, key=lambda a: abs(a - V))  # the axis value, free of round-off
            if status == "walls_touch":
                hi[V] = trial[V]
            elif status in ("reached_x1", "reached_x0", "t_end"):
                if level == 0:
                    hi[V], note[V] = None, f"no touching for nu <= {nu_max:g}"
                else:
                    lo[V] = trial[V]
            else:  # failed: the bracket cannot be trusted beyond this level
                note[V] = f"level {level}: {status}: {row['message']}"
                continue
            if hi[V] is not None:
                still.append(V)
        active = still
    curve = pd.DataFrame(
        {
            "V_hat": volumes,
            "nu_low": [lo[V] if hi[V] is not None else math.nan for V in volumes],
            "nu_high": [hi[V] if hi[V] is not None else math.nan for V in volumes],
            "note": [note[V] for V in volumes],
        }
    )
    curve["nu_touch"] = 0.5 * (curve["nu_low"] + curve["nu_high"])
    return curve, pd.concat(runs, ignore_index=True)


def make(out_dir: str | Path, settings: Settings | None = None) -> FigureData:
    """Compute and draw fig. 4; write ``fig4.png``, ``fig4.csv``, ``fig4-touch.csv``, ``fig4.json``."""
    start = time.perf_counter()
    settings = settings or Settings()
    out_dir = Path(out_dir)
    grid = QUICK if settings.quick else FULL
    with workers_kept():  # the map and every level of the bisection on the same workers
        table = run_grid(
            settings.sweep_dir(out_dir, "fig4"),
            settings,
            {"drop.volume": grid["volumes"], "physics.bendability": grid["nus"]},
            x_plus=X,
        )
        curve, touch_runs = touching_curve(
            out_dir, settings, grid["touch_volumes"], grid["nu_max"], grid["levels"]
        )
    data = map_data(table)
    fig = draw(data, curve, nus=sorted({*grid["nus"], 0.0}), volumes=sorted(grid["volumes"]))
    notes = {
        "x_plus0": X,
        "case_wall_s_total": float(table["wall_s"].sum() + touch_runs["wall_s"].sum()),
        "touch_x_plus0": TOUCH_X_PLUS0,
        "nu_max": grid["nu_max"],
        "bisection_levels": grid["levels"],
        "touch_bracket_width": grid["nu_max"] / 2 ** grid["levels"],
        "touch_cases": len(touch_runs),
    }
    extra = {
        "touch": curve,
        "touch-runs": touch_runs[
            ["level", "V_hat", "nu", "status", "min_gap", "touch_t", "touch_x", "message"]
        ],
    }
    return finish("fig4", out_dir, fig, data, settings, start, notes, extra)


def map_data(table: pd.DataFrame) -> pd.DataFrame:
    """The map's cases as the figure's table: t_0.7, the narrowest gap and how each ended."""
    return pd.DataFrame(
        {
            "nu": table["nu"],
            "V_hat": table["V_hat"],
            "status": table["status"],
            "t_07": table[t_X_column(X)],
            "min_gap": table["min_gap"],
            "min_gap_t": table["min_gap_t"],
            "volume_drift": table["volume_drift"],
            "message": table["message"],
        }
    ).sort_values(["V_hat", "nu"], ignore_index=True)


def draw(data: pd.DataFrame, curve: pd.DataFrame, nus: list[float], volumes: list[float]) -> Figure:
    """The map of t_0.7 over (V_hat, nu), the cells whose walls touched first shaded, and
    the touching curve for x_+(0) = 0.6 with its bisection brackets as error bars.

    ``nus`` includes the rigid row nu = 0, which has no case and is drawn blank.
    """
    # As in the paper: V_hat across, nu up, so the touching curve is the upper one.
    field = data.pivot_table(index="nu", columns="V_hat", values="t_07", aggfunc="first")
    field = field.reindex(index=nus, columns=volumes)
    fig = Figure(figsize=(5.6, 4.2), layout="constrained")
    ax = fig.add_subplot()
    values = np.ma.masked_invalid(field.to_numpy(dtype=float))
    mesh = ax.pcolormesh(
        cell_edges(volumes, 0.05),
        cell_edges(nus, 0.5),
        values,
        cmap="viridis",
        norm=LogNorm() if values.count() else None,
    )
    fig.colorbar(mesh, ax=ax, label=r"$t_{0.7}/\tau_c$")
    # the cells whose walls touched before the drop reached the end, shaded and named
    status = data.pivot_table(index="nu", columns="V_hat", values="status", aggfunc="first")
    touched = status.reindex(index=nus, columns=volumes).eq("walls_touch").to_numpy()
    ax.pcolormesh(
        cell_edges(volumes, 0.05),
        cell_edges(nus, 0.5),
        np.ma.masked_where(~touched, np.ones(touched.shape)),
        cmap=ListedColormap(["0.8"]),
        hatch="//",
        edgecolor="0.55",
        lw=0,
    )
    ok = curve.dropna(subset=["nu_touch"])
    ax.errorbar(
        ok["V_hat"],
        ok["nu_touch"],
        yerr=0.5 * (ok["nu_high"] - ok["nu_low"]),
        fmt="k-",
        lw=2,
        capsize=2,
        label=rf"walls touch, $x_+(0) = {TOUCH_X_PLUS0}$",
    )
    ax.set(xlabel=r"$\hat V$", ylabel=r"$\nu$", title=r"Fig. 4: $t_{0.7}/\tau_c$, $x_+(0) = 0.7$")
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Patch(facecolor="0.8", edgecolor="0.55", hatch="//",
                         label=rf"walls touch first, $x_+(0) = {X}$"))
    handles.append(Patch(facecolor="white", edgecolor="0.55", label=r"blank: $\nu = 0$ (rigid) or failed"))
    # below the axes, so that no cell of the map is hidden
    fig.legend(handles=handles, fontsize=7, loc="outside lower center", ncols=2, frameon=False)
    return fig
