"""Trapping by contact-angle hysteresis (Bradley, Hewitt & Vella, PRF 6, 114003, 2021):
maps of where a drop released from rest ends, over (x_+(0), nu) and over (x_+(0), lambda).

The authors' law: a meniscus advances at p_a = -nu / h and recedes at
p_r = -nu (1 + lambda) / h (in the ``hysteresis`` plugin: theta_r = 0 and
theta_a = theta_ref = arccos(1 / (1 + lambda))). Each case runs on the spectral-pressure
scheme (degree 12, rtol 1e-6 unless set) to ``T_END``; its end is ``pinned`` (trapped,
coloured by the final x_+), ``reached_x1`` (escaped) or ``t_end`` (still moving).

Over each map the quasi-static escape position is drawn: the largest x_+ at which any
drop of this volume can rest with both menisci pinned
(:func:`bendoframe.studies.trapping.largest_resting_front`). A trapped drop must end at or below
it, and a drop released beyond it cannot stop.
"""

from __future__ import annotations

import copy
import itertools
import math
import time
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.host.manager import default_plugins
from bendoframe.scenes.runner import build_model
from bendoframe.scenes.scene_io import validate
from bendoframe.studies.figures.common import FigureData, Settings, finish
from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep
from bendoframe.studies.trapping import largest_resting_front
from bendoframe.studies.trapping.authors import NUMERICS, VOLUME, authors_law, authors_scene

with needs("bendoframe.studies.figures", "figures"):
    import pandas as pd
    from matplotlib.figure import Figure

NU = 2.0  # the lambda map's bendability
LAMBDA = 0.02  # the nu map's hysteresis
T_END = 100.0
FULL = {
    "x_plus0": [float(v) for v in np.round(np.arange(0.3, 0.951, 0.05), 3)],
    "nus": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
    "lambdas": [0.01, 0.02, 0.03, 0.05, 0.07, 0.1],
    "t_end": T_END,
    "xtol": 1e-4,
}
QUICK = {"x_plus0": [0.7, 0.85], "nus": [2.0], "lambdas": [0.02], "t_end": 10.0, "xtol": 1e-3}


def _scene(settings: Settings, t_end: float) -> dict:
    """The authors' scene on their scheme (:data:`NUMERICS`), at the degree and rtol asked for."""
    rtol = settings.rtol or NUMERICS["rtol"]
    numerics = {**copy.deepcopy(NUMERICS), "rtol": rtol, "atol": rtol * 1e-3}
    if settings.resolution:
        numerics["discretiser"]["degree"] = settings.resolution
    return authors_scene(0.7, NU, LAMBDA, t_end, numerics)


def _sweep(
    directory: Path, settings: Settings, rows: list[tuple[float, float, float]], t_end: float
) -> pd.DataFrame:
    """Run the cases ``(x_+(0), nu, lambda)`` (in lock-step axes) as one sweep."""
    laws = [authors_law(lam) for _, _, lam in rows]
    spec = SweepSpec(
        base=_scene(settings, t_end),
        axes={
            "drop.x_plus": [r[0] for r in rows],
            "physics.bendability": [r[1] for r in rows],
            "physics.wetting.theta_advancing": [w["theta_advancing"] for w in laws],
            "physics.wetting.theta_ref": [w["theta_ref"] for w in laws],
        },
        combine="zip",
        t_X=[0.9],  # not used here; a sweep records some t_X
        max_wall_s=settings.max_wall_s,
        output=directory,
    )
    run_sweep(spec, jobs=settings.jobs, scheduler=settings.scheduler, progress=settings.progress,
              plugin_modules=settings.plugin_modules, batch=settings.batch)
    table = load_results(directory)
    table["lambda"] = [
        round(1.0 / math.cos(math.radians(t)) - 1.0, 12)
        for t in table["physics.wetting.theta_advancing"]
    ]
    return table


def escape_position(nu: float, lam: float, xtol: float) -> float:
    """The quasi-static escape position x_+* for (nu, lambda) at ``VOLUME``."""
    scene = _scene(Settings(), T_END)
    scene["physics"] = {"bendability": nu, "wetting": authors_law(lam)}
    model = build_model(validate(scene, default_plugins()))  # built-in support and law
    return largest_resting_front(
        model.conditions, model.wetting, nu, VOLUME, VOLUME + 1e-3, xtol=xtol
    )


def _panel(ax, table: pd.DataFrame, y: str, curve: pd.DataFrame, label: str) -> None:
    trapped = table[table["status"] == "pinned"]
    moving = table[table["status"] == "t_end"]
    escaped = table[table["status"] == "reached_x1"]
    other = table[~table["status"].isin(["pinned", "t_end", "reached_x1"])]
    sc = ax.scatter(
        trapped["x_plus0"],
        trapped[y],
        c=trapped["x_plus_final"],
        vmin=VOLUME,
        vmax=1.0,
        s=40,
        edgecolors="k",
        label="trapped (colour: final $x_+$)",
    )
    ax.scatter(
        escaped["x_plus0"], escaped[y], marker="^", c="w", edgecolors="k", s=40, label="escaped"
    )
    ax.scatter(
        moving["x_plus0"],
        moving[y],
        marker="s",
        c="0.7",
        edgecolors="k",
        s=30,
        label=r"moving at $t_{end}$",
    )
    ax.scatter(other["x_plus0"], other[y], marker="x", c="r", label="touched / failed")
    ax.plot(curve["x_plus_star"], curve[y], "k--", label=r"quasi-static $x_+^*$")
    ax.set(xlabel=r"$x_+(0)$", ylabel=label, xlim=(VOLUME, 1.0))
    return sc


def make(out_dir: str | Path, settings: Settings | None = None) -> FigureData:
    """Compute and draw the two maps; write ``trapping.png``, ``.csv`` and ``.json``."""
    start = time.perf_counter()
    settings = settings or Settings()
    out_dir = Path(out_dir)
    grid = QUICK if settings.quick else FULL
    rows = [(x, nu, LAMBDA) for x, nu in itertools.product(grid["x_plus0"], grid["nus"])]
    rows += [
        (x, NU, lam)
        for x, lam in itertools.product(grid["x_plus0"], grid["lambdas"])
        if (x, NU, lam) not in rows
    ]
    table = _sweep(settings.sweep_dir(out_dir, "trapping"), settings, rows, grid["t_end"])
    data = pd.DataFrame(
        {
            "x_plus0": table["x_plus0"],
            "nu": table["nu"],
            "lambda": table["lambda"],
            "V_hat": table["V_hat"],
            "status": table["status"],
            "t_final": table["t_final"],
            "x_minus_final": table["x_minus_final"],
            "x_plus_final": table["x_plus_final"],
            "volume_drift": table["volume_drift"],
            "message": table["message"],
        }
    ).sort_values(["lambda", "nu", "x_plus0"], ignore_index=True)
    nu_curve = pd.DataFrame(
        {
            "nu": grid["nus"],
            "lambda": LAMBDA,
            "x_plus_star": [escape_position(nu, LAMBDA, grid["xtol"]) for nu in grid["nus"]],
        }
    )
    lam_curve = pd.DataFrame(
        {
            "nu": NU,
            "lambda": grid["lambdas"],
            "x_plus_star": [escape_position(NU, lam, grid["xtol"]) for lam in grid["lambdas"]],
        }
    )
    on_nu = np.isclose(data["lambda"], LAMBDA)
    on_lam = np.isclose(data["nu"], NU)

    fig = Figure(figsize=(8.0, 4.0), layout="constrained")
    left, right = fig.subplots(1, 2)
    sc = _panel(left, data[on_nu], "nu", nu_curve, r"$\nu$")
    left.set_title(rf"$\lambda = {LAMBDA:g}$, $\hat V = {VOLUME:g}$", fontsize=9)
    _panel(right, data[on_lam], "lambda", lam_curve, r"$\lambda$")
    right.set_title(rf"$\nu = {NU:g}$, $\hat V = {VOLUME:g}$", fontsize=9)
    fig.colorbar(sc, ax=right, label=r"final $x_+$ (trapped)")
    handles, labels = left.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=7)
    curves = pd.concat([nu_curve, lam_curve], ignore_index=True)
    notes = {
        # the scheme actually used (settings.describe() reports the PRL figures' defaults)
        "discretiser": "spectral-pressure",
        "degree": settings.resolution or NUMERICS["discretiser"]["degree"],
        "rtol_used": settings.rtol or 1e-6,
        "volume": VOLUME,
        "t_end": grid["t_end"],
        "nu_map_lambda": LAMBDA,
        "lambda_map_nu": NU,
        "x_plus_star": curves.to_dict(orient="records"),
    }
    return finish("trapping", out_dir, fig, data, settings, start, notes, extra={"escape": curves})
