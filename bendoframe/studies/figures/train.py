"""Drop trains: how much sooner two drops leave the paper's strip together than each alone, and
how long mirrored drops between clamps take to meet.

(a) Two equal drops on the clamped/free strip at nu = 5, the front one starting with its front
at x = 0.75, the rear one a distance s behind (between the fronts): the gain of each,
1 - (its time in the train) / (its time alone), the front drop's time being when it leaves
(x_+ = 1) and the rear drop's when it follows. Full model (solid) for V_hat = 0.1, 0.05, 0.025
and the small-drop asymptote, the point-force train (dashed; with equal drops its gains depend
on the positions only). (b) The same against the rear drop's volume over the front one's, at
s = 0.3. (c) Two equal drops between clamps, mirrored about x = 1/2 a distance s apart: the
time until they meet, as |nu| V_hat t, full and point-force.

In the small-drop limit a cantilever's slope grows toward its free end under every load, so
each drop is helped by the others: the rear one's load tilts the strip beyond it, the front
one's tilts it under the rear one (docs/trains-model.md). The front drop's gain vanishes as the
rear drop moves back toward the clamp, where its load hardly bends the strip; the rear drop's
does not, since the front one tilts the strip under it in proportion to its distance from the
clamp, which is also how fast it goes alone. Close drops of the full model may merge (marked):
then both "leave" when the merged drop does.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.figures.common import FigureData, Settings, finish
from bendoframe.studies.figures.train_runs import Case, run_cases

with needs("bendoframe.studies.figures", "figures"):
    import pandas as pd
    from matplotlib.figure import Figure

NU = 5.0
FRONT = 0.75
POINT_FORCE = "point-force"
FULL = {"volumes": [0.1, 0.05, 0.025], "distances": [0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6],
        "ratios": [0.25, 0.5, 1.0, 2.0, 4.0], "ratio_volume": 0.05, "ratio_distance": 0.3,
        "clamped_volumes": [0.1, 0.05], "clamped_distances": [0.2, 0.3, 0.4, 0.5, 0.6]}
QUICK = {"volumes": [0.1, 0.05], "distances": [0.15, 0.35, 0.6], "ratios": [0.5, 2.0], "ratio_volume": 0.05,
         "ratio_distance": 0.3, "clamped_volumes": [0.1, 0.05], "clamped_distances": [0.3, 0.5]}


def _pairs(grid: dict) -> list[tuple[str, float, float, float]]:
    """(panel, rear volume, front volume, distance between the fronts) of every pair on the free strip."""
    out = [("separation", v, v, d) for v in grid["volumes"] for d in grid["distances"]]
    v, d = grid["ratio_volume"], grid["ratio_distance"]
    return out + [("ratio", r * v, v, d) for r in grid["ratios"]]


def _mirrored(v: float, s: float) -> tuple[tuple[float, float], ...]:
    """Two drops of length v centred at 1/2 -+ s/2."""
    return ((v, 0.5 - 0.5 * s + 0.5 * v), (v, 0.5 + 0.5 * s + 0.5 * v))


def _time_alone(outcome: dict) -> float:
    return outcome["t_end"] if outcome["status"] == "reached_x1" else np.nan


def _times_in_train(outcome: dict) -> tuple[float, float, bool]:
    """When the front drop (label 1) leaves and the rear one (label 0) follows; whether they merged."""
    if outcome["status"] != "reached_x1":
        return np.nan, np.nan, False
    merged = any(kind == "merged" for kind, _, _ in outcome["events"])
    left = [t for kind, drops, t in outcome["events"] if kind == "left" and drops == (1,)]
    return (left[0] if left else outcome["t_end"]), outcome["t_end"], merged


def _free_strip_table(grid: dict, schemes: list[tuple[str, int | None, float | None]], settings: Settings):
    """Every pair and every drop alone on the free strip, by every scheme: the table of gains."""
    pairs = _pairs(grid)
    singles = sorted({(v_r, FRONT - d) for _, v_r, _, d in pairs} | {(v_f, FRONT) for _, _, v_f, _ in pairs})
    cases = [Case("clamped-free", ((v_r, FRONT - d), (v_f, FRONT)), *scheme, bendability=NU)
             for scheme in schemes for _, v_r, v_f, d in pairs]
    cases += [Case("clamped-free", (single,), *scheme, bendability=NU) for scheme in schemes for single in singles]
    outcomes = dict(zip(cases, run_cases(cases, settings.jobs, settings.plugin_modules, settings.max_wall_s, settings.batch)))
    rows = []
    for name, resolution, rtol in schemes:
        def alone(drop, name=name, resolution=resolution, rtol=rtol):
            return _time_alone(outcomes[Case("clamped-free", (drop,), name, resolution, rtol, NU)])

        for panel, v_r, v_f, d in pairs:
            train = outcomes[Case("clamped-free", ((v_r, FRONT - d), (v_f, FRONT)), name, resolution, rtol, NU)]
            t_front, t_rear, merged = _times_in_train(train)
            t_front_alone, t_rear_alone = alone((v_f, FRONT)), alone((v_r, FRONT - d))
            rows.append({"panel": panel, "scheme": name, "V_rear": v_r, "V_front": v_f, "distance": d,
                         "ratio": v_r / v_f, "t_front": t_front, "t_rear": t_rear, "t_front_alone": t_front_alone,
                         "t_rear_alone": t_rear_alone, "gain_front": 1.0 - t_front / t_front_alone,
                         "gain_rear": 1.0 - t_rear / t_rear_alone, "merged": merged,
                         "status": train["status"], "message": train["message"], "wall_s": train["wall_s"]})
    return pd.DataFrame(rows)


def _clamped_table(grid: dict, schemes, settings: Settings) -> pd.DataFrame:
    """Mirrored pairs between clamps: when they meet."""
    keys = [(v, s) for v in grid["clamped_volumes"] for s in grid["clamped_distances"]]
    cases = [Case("clamped-clamped", _mirrored(v, s), *scheme, bendability=NU) for scheme in schemes for v, s in keys]
    outcomes = run_cases(cases, settings.jobs, settings.plugin_modules, settings.max_wall_s, settings.batch)
    rows = []
    for case, outcome in zip(cases, outcomes):
        met = [t for kind, _, t in outcome["events"] if kind == "merged"]
        v, front = case.drops[1]
        t = met[0] if met else np.nan
        rows.append({"scheme": case.scheme, "V_hat": v, "distance": round(2 * (front - 0.5 * v - 0.5), 12),
                     "t_merge": t, "nu_V_t_merge": abs(NU) * v * t, "status": outcome["status"],
                     "message": outcome["message"], "wall_s": outcome["wall_s"]})
    return pd.DataFrame(rows)


def _draw(table: pd.DataFrame, clamped: pd.DataFrame, full_name: str) -> Figure:
    fig = Figure(figsize=(12.0, 3.8), layout="constrained")
    ax_s, ax_r, ax_c = fig.subplots(1, 3)
    colours = {v: f"C{i}" for i, v in enumerate(sorted(set(table["V_front"]) | set(clamped["V_hat"]), reverse=True))}
    separation = table[table["panel"] == "separation"]
    for v, rows in separation[separation["scheme"] == full_name].groupby("V_front"):
        rows = rows.sort_values("distance")
        ax_s.plot(rows["distance"], rows["gain_front"], "-o", ms=3, color=colours[v], label=rf"front, $\hat V = {v:g}$")
        ax_s.plot(rows["distance"], rows["gain_rear"], "-s", ms=3, mfc="none", color=colours[v], label=rf"rear, $\hat V = {v:g}$")
        merged = rows[rows["merged"]]
        ax_s.plot(merged["distance"], merged["gain_front"], "kx", ms=6, label="merged" if v == separation["V_front"].max() else None)
    small = separation[separation["scheme"] == POINT_FORCE].sort_values("distance")
    small = small[small["V_front"] == small["V_front"].min()]
    ax_s.plot(small["distance"], small["gain_front"], "k--", label=r"$\hat V \ll 1$: front")
    ax_s.plot(small["distance"], small["gain_rear"], "k:", label=r"$\hat V \ll 1$: rear")
    ax_s.set(xlabel="distance between the fronts $s$", ylabel="gain $1 - t_{train}/t_{alone}$",
             title=rf"(a) two equal drops, front at {FRONT:g}, $\nu = {NU:g}$")
    ax_s.legend(fontsize=6)
    ratio = table[table["panel"] == "ratio"]
    for name, style in ((full_name, "-"), (POINT_FORCE, "--")):
        rows = ratio[ratio["scheme"] == name].sort_values("ratio")
        ax_r.plot(rows["ratio"], rows["gain_front"], style + "o", ms=3, color="C0", label=f"front, {name}")
        ax_r.plot(rows["ratio"], rows["gain_rear"], style + "s", ms=3, mfc="none", color="C1", label=f"rear, {name}")
    ax_r.set_xscale("log")
    ax_r.set_xticks(sorted(set(ratio["ratio"])), [f"{r:g}" for r in sorted(set(ratio["ratio"]))])
    ax_r.minorticks_off()
    ax_r.set(xlabel=r"$\hat V_{rear} / \hat V_{front}$", ylabel="gain",
             title=rf"(b) $\hat V_{{front}} = {ratio['V_front'].iloc[0]:g}$, $s = {ratio['distance'].iloc[0]:g}$")
    ax_r.legend(fontsize=6)
    for (name, v), rows in clamped.groupby(["scheme", "V_hat"]):
        rows = rows.sort_values("distance")
        ax_c.plot(rows["distance"], rows["nu_V_t_merge"], "-o" if name == full_name else "--", ms=3, color=colours[v],
                  label=rf"{name}, $\hat V = {v:g}$")
    ax_c.set(xlabel="distance between the centres $s$", ylabel=r"$|\nu| \hat V\, t_{meet}$",
             title="(c) mirrored drops between clamps")
    ax_c.legend(fontsize=6)
    return fig


def make(out_dir: str | Path, settings: Settings | None = None) -> FigureData:
    """Compute and draw the figure; write ``train.png``, ``train.csv``, ``train-clamped.csv`` and
    ``train.json`` in ``out_dir``."""
    start = time.perf_counter()
    settings = settings or Settings()
    out_dir = Path(out_dir)
    grid = QUICK if settings.quick else FULL
    full_name = settings.scheme().name
    schemes = [(full_name, settings.resolution_asked, settings.tolerance), (POINT_FORCE, None, None)]
    table = _free_strip_table(grid, schemes, settings)
    clamped = _clamped_table(grid, schemes, settings)
    fig = _draw(table, clamped, full_name)
    notes = {"bendability": NU, "front_x_plus0": FRONT, "case_wall_s_total": float(table["wall_s"].sum()
                                                                                 + clamped["wall_s"].sum()),
             "grid": grid, "clamped_statuses": clamped["status"].value_counts().to_dict()}
    return finish("train", out_dir, fig, table, settings, start, notes, {"clamped": clamped})
