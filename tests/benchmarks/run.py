"""Time the paper's reference run and measure the digits of t_0.7 it gets right.

    python tests/benchmarks/run.py                 # the full table (a few minutes on 2 cores)
    python tests/benchmarks/run.py --quick         # 50 and 100 cells only
    python tests/benchmarks/run.py --json out.json # also write the measurements
    python tests/benchmarks/run.py --iteration-cost  # CPU time of J, LU, rhs, solve by cell count

    python tests/benchmarks/run.py --discretiser spectral-pressure --cells 6 8 12 --rtols 1e-5 2e-6 1e-6 1e-8 --rounds 5

The scene is nu = 5, V_hat = 0.3, x_+(0) = 0.7 run until x_+ = 1, with the paper's
discretiser (``finite-volume``, conservative boundary fluxes; the scenes' default is
``spectral-pressure``) or ``--discretiser``, and BDF. For each
(cells, rtol) it reports the median wall time of ``--repeats`` runs and its interquartile
range (model assembly and integration; plugin discovery is done once, outside the timing),
the steps, the CPU time per step, t_0.7 and its significant digits against a reference.
With ``--rounds R`` the whole table is measured R times, settings interleaved, and the
medians are over all R x repeats runs: on a shared machine whose speed drifts, every
setting then sees the same slow spells.

The reference is the continuum limit ``REFERENCE_T07``: spectral-pressure at N = 12 and 16
with rtol 1e-10 (they agree to 1e-9), confirmed independently by the finite-volume values at
20..50 cells extrapolated with their n^-3, n^-4 terms (0.972072 .. 0.972077; a two-level
Richardson pair of 50 and 100 cells, used here before, gives 0.9720885, 1.5e-5 high).
``--fv-reference`` recomputes that pair. Settings that fail are listed with the reason.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import scipy.sparse as sp
from scipy.sparse.linalg import splu

import bendoframe as bf

#: Each scheme's resolution parameter.
RESOLUTION = {"finite-volume": "cells", "spectral-pressure": "degree"}
from bendoframe.host.manager import default_plugins
from bendoframe.studies.convergence.richardson import significant_digits

CELLS = (50, 100, 200, 400, 800)
RTOLS = (1e-4, 1e-5, 1e-6, 1e-7)
#: The reference pair: time-converged (rtol = REFERENCE_RTOL) t_0.7 at n and 2n cells.
#: Not finer: from 200 cells on, round-off in the meniscus speeds moves t_0.7 by more than
#: the discretisation error (docs/performance.md).
REFERENCE_CELLS = (50, 100)
REFERENCE_T07 = 0.9720733
REFERENCE_RTOL = 1e-7
ORDER = 2.0  # the scheme's spatial order (centred stencils, supplement "Numerical solution")


def scene(cells: int, rtol: float, discretiser: str = "finite-volume"):
    """The reference scene at this resolution and tolerance (atol = 1e-3 rtol: U ~ 0.3)."""
    return bf.validate({
        "drop": {"volume": 0.3, "x_plus": 0.7},
        "physics": {"bendability": 5.0},
        "numerics": {"discretiser": {"name": discretiser, RESOLUTION[discretiser]: cells}, "rtol": rtol, "atol": rtol * 1e-3},
        "run": {"t_end": 100.0},
    })


def measure(cells: int, rtol: float, repeats: int, plugins, discretiser: str = "finite-volume",
            earlier: dict | None = None) -> dict:
    """Median wall and CPU time of ``repeats`` runs (and of the ``earlier`` measurement's
    runs), with the solver's statistics and the quartiles of the wall time."""
    walls, cpus, result = [], [], None
    for _ in range(repeats):
        s = scene(cells, rtol, discretiser)
        w0, c0 = time.perf_counter(), time.process_time()
        result = bf.run_scene(s)
        cpus.append(time.process_time() - c0)
        walls.append(time.perf_counter() - w0)
    if earlier is not None:
        walls, cpus = earlier["walls_s"] + walls, earlier["cpus_s"] + cpus
    quartiles = statistics.quantiles(walls, n=4) if len(walls) > 1 else [walls[0]] * 3
    out = {"discretiser": discretiser, "cells": cells, "rtol": rtol, "status": result.status.value,
           "t07": result.t_X(0.7),
           "wall_s": statistics.median(walls), "cpu_s": statistics.median(cpus), **result.stats,
           "wall_quartiles_s": [quartiles[0], quartiles[2]], "walls_s": walls, "cpus_s": cpus,
           "volume_drift": float(result.volume[-1] / result.volume[0] - 1.0)}
    out["cpu_per_step_ms"] = 1e3 * out["cpu_s"] / max(out["steps"], 1)
    return out


def iteration_cost(cells: int, plugins, repeats: int = 20) -> dict:
    """CPU time of one full-Newton iteration's pieces at the initial state, by cell count:
    the analytic Jacobian, the LU of I - c J, one right-hand side and one solve."""
    s = scene(cells, 1e-6)
    system = plugins["discretiser"].create("finite-volume", {"cells": cells}).build(bf.build_model(s))
    y = system.y0
    J = system.jacobian(0.0, y)
    M = sp.identity(J.shape[0], format="csc") - 1e-3 * J
    lu = splu(M)
    pieces = {"jacobian": lambda: system.jacobian(0.0, y), "lu": lambda: splu(M),
              "rhs": lambda: system.rhs(0.0, y), "solve": lambda: lu.solve(y)}
    out = {"cells": cells}
    for name, call in pieces.items():
        times = []
        for _ in range(repeats):
            c0 = time.process_time()
            call()
            times.append(time.process_time() - c0)
        out[name + "_ms"] = 1e3 * statistics.median(times)
    return out


def reference(plugins) -> dict:
    """Richardson extrapolation of the time-converged t_0.7 at n and 2n cells."""
    coarse, fine = (measure(n, REFERENCE_RTOL, 1, plugins)["t07"] for n in REFERENCE_CELLS)
    ratio = (REFERENCE_CELLS[1] / REFERENCE_CELLS[0]) ** ORDER
    return {"t07": fine + (fine - coarse) / (ratio - 1.0), "coarse": coarse, "fine": fine,
            "cells": REFERENCE_CELLS, "rtol": REFERENCE_RTOL}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="50 and 100 cells only")
    parser.add_argument("--cells", type=int, nargs="+", help=f"cell counts (default {CELLS})")
    parser.add_argument("--rtols", type=float, nargs="+", help=f"tolerances (default {RTOLS})")
    parser.add_argument("--repeats", type=int, default=3, help="runs per setting and round (median)")
    parser.add_argument("--rounds", type=int, default=1,
                        help="measure the whole table this many times, settings interleaved, so that "
                             "a slow spell of a shared machine affects every setting alike")
    parser.add_argument("--json", type=Path, help="write the measurements here")
    parser.add_argument("--discretiser", default="finite-volume", help="finite-volume or spectral-pressure")
    parser.add_argument("--fv-reference", action="store_true",
                        help="recompute the finite-volume Richardson pair as the reference")
    parser.add_argument("--iteration-cost", action="store_true",
                        help="only time the pieces of one Newton iteration at each cell count")
    args = parser.parse_args(argv)
    plugins = default_plugins()
    if args.iteration_cost:
        print(f"{'cells':>5} {'J ms':>7} {'LU ms':>7} {'rhs ms':>7} {'solve ms':>8}")
        for n in args.cells or CELLS:
            c = iteration_cost(n, plugins)
            print(f"{n:5d} {c['jacobian_ms']:7.3f} {c['lu_ms']:7.3f} {c['rhs_ms']:7.3f} {c['solve_ms']:8.3f}", flush=True)
        return 0
    cells = args.cells or (CELLS[:2] if args.quick else CELLS)
    rtols = tuple(args.rtols or RTOLS)
    if args.fv_reference:
        ref = reference(plugins)
        print(f"reference t_0.7 = {ref['t07']:.8f} (Richardson from {ref['coarse']:.8f} at {REFERENCE_CELLS[0]} "
              f"and {ref['fine']:.8f} at {REFERENCE_CELLS[1]} cells, rtol {REFERENCE_RTOL:g})", flush=True)
    else:
        ref = {"t07": REFERENCE_T07, "source": "spectral-pressure N = 12, 16 at rtol 1e-10"}
        print(f"reference t_0.7 = {REFERENCE_T07:.7f} ({ref['source']})", flush=True)
    print(f"{'cells':>5} {'rtol':>6} {'wall ms':>8} {'IQR ms':>11} {'steps':>5} {'J':>4} {'ms/step':>7} "
          f"{'t_0.7':>11} {'digits':>6} {'drift':>8}")
    measured, failed = {}, []
    settings = [(n, rtol) for n in cells for rtol in rtols]
    for round_ in range(1, args.rounds + 1):
        for n, rtol in settings:
            if any(f["cells"] == n and f["rtol"] == rtol for f in failed):
                continue
            repeats = args.repeats if n <= 200 else max(1, args.repeats // 3)
            try:
                row = measure(n, rtol, repeats, plugins, args.discretiser, measured.get((n, rtol)))
            except Exception as exc:  # noqa: BLE001 - recorded, not hidden
                failed.append({"cells": n, "rtol": rtol, "reason": f"{type(exc).__name__}: {exc}"})
                continue
            if row["t07"] is None:
                failed.append({"cells": n, "rtol": rtol, "reason": f"ended {row['status']}"})
                continue
            row["digits"] = significant_digits(abs(row["t07"] - ref["t07"]), ref["t07"])
            row["rounds"] = round_
            measured[(n, rtol)] = row
            if round_ == args.rounds:
                low, high = (1e3 * q for q in row["wall_quartiles_s"])
                print(f"{n:5d} {rtol:6.0e} {1e3 * row['wall_s']:8.1f} {low:5.1f}-{high:5.1f} {row['steps']:5d} "
                      f"{row['jacobian_evaluations']:4d} {row['cpu_per_step_ms']:7.2f} {row['t07']:11.8f} "
                      f"{row['digits']:6.2f} {row['volume_drift']:8.1e}", flush=True)
            if args.json:  # after every setting: an interrupted study keeps what it measured
                _write(args.json, ref, list(measured.values()), failed)
        if round_ < args.rounds:
            print(f"round {round_} of {args.rounds} measured", flush=True)
    for f in failed:
        print(f"failed: cells={f['cells']} rtol={f['rtol']:g}: {f['reason']}")
    if args.json:
        _write(args.json, ref, list(measured.values()), failed)
    return 0


def _write(path: Path, ref: dict, rows: list[dict], failed: list[dict]) -> None:
    path.write_text(json.dumps({"reference": ref, "runs": rows, "failed": failed, "load_average": _load()}, indent=2))


def _load() -> list[float] | None:
    """The machine's load average while measuring (timings on a shared machine vary)."""
    try:
        return [float(v) for v in Path("/proc/loadavg").read_text().split()[:3]]
    except OSError:
        return None


if __name__ == "__main__":
    sys.exit(main())
