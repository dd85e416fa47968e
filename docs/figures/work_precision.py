"""The work-precision diagram of docs/accuracy.md, for the paper's reference scene.

    python docs/figures/work_precision.py            # the full study (~10 min on 2 cores)
    python docs/figures/work_precision.py --quick    # a 1-minute look (coarse grid)

Writes, next to this script, ``work_precision.png`` (the diagram), ``work_precision.csv``
and ``work_precision.json`` (every setting, including those that failed or timed out) and
``work_precision_summary.json``: the cheapest setting for 3, 4 and 6 significant digits of
t_0.7, the same from Richardson-extrapolating two runs, and the machine it ran on.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
from pathlib import Path

import bendoframe as bf
from bendoframe.studies.convergence import richardson, significant_digits, study, work_precision

HERE = Path(__file__).resolve().parent
SCENE = HERE.parents[1] / "bendoframe" / "examples" / "reference_finite_volume.toml"  # its resolution: cells
DIGITS = (3, 4, 6)
FULL = {"resolutions": [25, 35, 50, 70, 100, 140, 200], "rtols": [1e-4, 1e-5, 1e-6, 1e-7],
        "methods": ["BDF", "Radau"],
        # Radau at rtol 1e-6 keeps its temporal error near 1e-7 (it changes t_0.7 by less
        # than that from 1e-6 to 1e-7 at 25 and 35 cells), where BDF's is ~1e-5: its values
        # converge at a clean second order up to 70 cells, which the reference needs.
        "reference_series": ("finite-volume", "Radau", 1e-6),
        # extrapolate with the scheme's order, 2: the observed order of three levels moves
        # by ~0.1 with the last digits of the finest run (see docs/accuracy.md)
        "order": 2.0}
QUICK = {"resolutions": [12, 25, 50], "rtols": [1e-4, 1e-6], "methods": ["BDF"], "order": 2.0}


def extrapolated_pairs(table) -> list[dict]:
    """Richardson with the scheme's order 2 from each pair (n, 2n) of every series.

    Its cost is the two runs together; its error is measured against the table's
    reference, so only pairs coarser than the reference's finest level are used (the
    finest pair would be compared with itself).
    """
    out = []
    ref = table.reference.limit
    if ref is None:
        return out
    finest = round(1.0 / table.reference.spacings[-1])
    for s in table.series:
        rows = {r.setting.resolution: r for r in table.rows
                if r.ok and r.setting.series == (s.discretiser, s.method, s.rtol)}
        for n in sorted(rows):
            if 2 * n not in rows or 2 * n >= finest:
                continue
            a, b = rows[n], rows[2 * n]
            est = richardson([1.0 / n, 1.0 / (2 * n)], [a.value, b.value], order=2.0)
            error = abs(est.limit - ref)
            out.append({"discretiser": s.discretiser, "method": s.method, "rtol": s.rtol,
                        "cells": [n, 2 * n], "value": est.limit, "error": error,
                        "digits": significant_digits(error, ref), "wall_s": a.wall_s + b.wall_s,
                        "cpu_s": a.cpu_s + b.cpu_s, "total_s": a.total_s + b.total_s})
    return out


def summarise(table, pairs: list[dict], cost: str) -> dict:
    cheapest = {}
    for d in DIGITS:
        row = table.cheapest(d, cost)
        pair = min((p for p in pairs if p["digits"] >= d), key=lambda p: p[cost], default=None)
        cheapest[str(d)] = {
            "single_run": None if row is None else {
                "method": row.setting.method, "rtol": row.setting.rtol, "cells": row.setting.resolution,
                "value": row.value, "error": row.error, "digits": row.digits, "wall_s": row.wall_s,
                "cpu_s": row.cpu_s},
            "extrapolated_pair": pair,
        }
    return {
        "reference": {"value": table.reference.limit, "uncertainty": table.reference.uncertainty,
                      "order": table.reference.order, "observed_order": table.observed_order,
                      "series": table.reference_series,
                      "cells": [round(1.0 / h) for h in table.reference.spacings]},
        "cheapest": cheapest,
        "cost": cost,
        "omissions": [{"method": r.setting.method, "rtol": r.setting.rtol, "cells": r.setting.resolution,
                       "status": r.status, "message": r.message} for r in table.omissions],
        "machine": {"cpus": os.cpu_count(), "load_average": os.getloadavg(),
                    "python": platform.python_version(), "bendoframe": bf.__version__,
                    "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")},
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="a coarse grid, for a first look")
    p.add_argument("--budget", type=float, default=30.0, help="wall-time limit per run, s (default 30)")
    p.add_argument("--cost", choices=["wall_s", "cpu_s", "total_s"], default="cpu_s",
                   help="horizontal axis (default cpu_s: on a shared machine wall time measures the "
                        "other jobs as much as this one)")
    p.add_argument("--out", type=Path, default=HERE, help="output directory (default: next to this script)")
    args = p.parse_args(argv)
    grid = QUICK if args.quick else FULL
    table = study(bf.load_scene(SCENE), budget_s=args.budget, **grid)
    print(table.format())
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "work_precision.csv")
    table.to_json(args.out / "work_precision.json")
    work_precision(table, args.out / "work_precision.png", cost=args.cost,
                   title="reference scene (nu = 5, V = 0.3, x+(0) = 0.7): error in t_0.7 against cost")
    pairs = extrapolated_pairs(table)
    summary = summarise(table, pairs, args.cost)
    (args.out / "work_precision_summary.json").write_text(json.dumps(summary, indent=1))
    print("\nRichardson from (n, 2n), order 2:")
    for q in pairs:
        print(f"  {q['method']:<6} rtol={q['rtol']:<6g} cells {q['cells'][0]:>4}+{q['cells'][1]:<4} "
              f"t_0.7={q['value']:.8f} error={q['error']:.2e} digits={q['digits']:.1f} "
              f"wall={q['wall_s']:.2f} s cpu={q['cpu_s']:.2f} s")
    print("\ncheapest settings:")
    for d, best in summary["cheapest"].items():
        one, two = best["single_run"], best["extrapolated_pair"]
        print(f"  {d} digits: single run "
              + ("none" if one is None else f"{one['method']} rtol={one['rtol']:g} {one['cells']} cells "
                                            f"{one['wall_s']:.2f} s wall, {one['cpu_s']:.2f} s cpu")
              + "; extrapolated pair "
              + ("none" if two is None else f"{two['method']} rtol={two['rtol']:g} {two['cells']} cells "
                                            f"{two['wall_s']:.2f} s wall, {two['cpu_s']:.2f} s cpu"))
    print(f"\nload average {os.getloadavg()} on {os.cpu_count()} cpus")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
