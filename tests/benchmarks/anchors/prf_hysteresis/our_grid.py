"""Our runs on the grid the authors' code is run on under Octave (run_octave.py).

nu = 2, V_hat = 0.2, t_end = 10, x_+(0) in {0.7, 0.77, 0.8, 0.85, 0.9} and lambda in
{0.01, 0.02, 0.05}, on the spectral-pressure scheme (12 points, rtol 1e-6) and the
finite-volume scheme (50 cells, rtol 1e-8, as their 50 cells and RelTol 1e-8). Each end
state is put through the quasi-static check: ``rest_state`` says whether the final
configuration is a rest state (both pressures in their windows, to 1e-4 |nu|), and
``x_plus_star`` is the largest front position at which any drop can rest.

Usage::

    python tests/benchmarks/anchors/prf_hysteresis/our_grid.py --schemes spectral-pressure \
        --out tests/benchmarks/results/prf_ours_grid.csv
    python tests/benchmarks/anchors/prf_hysteresis/our_grid.py --schemes finite-volume --lambdas 0.02 \
        --out tests/benchmarks/results/prf_ours_grid_fv.csv
"""

from __future__ import annotations

import argparse
import itertools
import time
from pathlib import Path

from table import write_table  # this folder's helper (the scripts run from here)

import bendoframe as bf
from bendoframe.scenes.runner import build_model
from bendoframe.studies.figures.trapping import escape_position
from bendoframe.studies.trapping import VOLUME, rest_state
from bendoframe.studies.trapping.authors import NUMERICS, authors_scene

NU = 2.0
SCHEMES = {
    "spectral-pressure": NUMERICS,
    "finite-volume": {"discretiser": {"name": "finite-volume", "cells": 50}, "rtol": 1e-8, "atol": 1e-10},
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--schemes", nargs="+", default=list(SCHEMES), choices=list(SCHEMES))
    ap.add_argument("--lambdas", nargs="+", type=float, default=[0.01, 0.02, 0.05])
    args = ap.parse_args(argv)
    rows = []
    for lam in args.lambdas:
        star = escape_position(NU, lam, 1e-5)
        for scheme, x0 in itertools.product(args.schemes, (0.7, 0.77, 0.8, 0.85, 0.9)):
            scene = bf.validate(authors_scene(x0, NU, lam, 10.0, SCHEMES[scheme]))
            start = time.perf_counter()
            r = bf.run_scene(scene)
            wall = time.perf_counter() - start
            model = build_model(scene)
            s = rest_state(model.conditions, model.wetting, NU, VOLUME, r.x_minus[-1], r.x_plus[-1])
            front = [c for c in r.state_changes if c["side"] == "plus" and c["after"] == "pinned"]
            rows.append(
                {
                    "scheme": scheme,
                    "lambda": lam,
                    "x_plus0": x0,
                    "status": r.status.value,
                    "t_final": f"{r.t[-1]:.6g}",
                    "x_minus": f"{r.x_minus[-1]:.7f}",
                    "x_plus": f"{r.x_plus[-1]:.7f}",
                    "front_pins_at": f"{front[0]['t']:.6g}" if front else "",
                    "end_is_rest_state": bool(min(s.margins) >= -1e-4 * NU),
                    "x_plus_star": f"{star:.5f}",
                    "wall_s": f"{wall:.1f}",
                }
            )
            print(rows[-1], flush=True)
    write_table(args.out, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
