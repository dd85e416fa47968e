"""The paper's scheme at the paper's settings against the authors' code: steps and wall time.

    python tests/benchmarks/paper_cases.py --rounds 3 --json tests/benchmarks/results/paper_cases.json

Three cases of Bradley et al. (PRL 2019), finite volume with 100 cells and
rtol = atol = 1e-8 as in the authors' MATLAB code, from x_+(0) = 0.7 to x_+ = 1. Each
round runs the three cases once, interleaved, so that a slow spell of a shared machine
affects all alike; the table gives the median wall and CPU time over the rounds, the steps
and the integrator's counts (rejected steps, Newton failures, Jacobians, LU factorisations,
the steps at each order), and the ratios to the authors' ode15s figures. A run that does not
reach x_+ = 1 is listed with its status and message.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import bendoframe as bf
from bendoframe.host.manager import default_plugins

#: (nu, V_hat) -> (steps, wall seconds) of the authors' MATLAB code (ode15s, 100 cells,
#: RelTol = AbsTol = 1e-8, numerical Jacobian) run under Octave on this kind of machine:
#: "authors' MATLAB code under Octave, this machine".
AUTHORS = {(5.0, 0.3): (973, 17.5), (1.0, 0.5): (1789, 33.8), (-1.0, 0.2): (2599, 101.0)}
AUTHORS_SOURCE = "authors' MATLAB code under Octave, this machine"
CELLS, TOLERANCE, X_START = 100, 1e-8, 0.7
#: The targets: at most this many times the authors' steps, and less wall time than theirs.
STEP_RATIO_TARGET = 1.5


def scene(nu: float, volume: float):
    """The paper's setting for one case."""
    return bf.validate({
        "drop": {"volume": volume, "x_plus": X_START},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": {"name": "finite-volume", "cells": CELLS}, "rtol": TOLERANCE, "atol": TOLERANCE},
        "run": {"t_end": 1000.0},
    })


def run_once(nu: float, volume: float, plugins) -> dict:
    s = scene(nu, volume)
    w0, c0 = time.perf_counter(), time.process_time()
    result = bf.run_scene(s)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    return {"status": result.status.value, "message": result.message, "t07": result.t_X(X_START),
            "wall_s": wall, "cpu_s": cpu, "stats": dict(result.stats)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (medians over them)")
    parser.add_argument("--json", type=Path, help="write the measurements here")
    parser.add_argument("--cases", type=str, nargs="+", help="nu,V pairs (default: the three paper cases)")
    args = parser.parse_args(argv)
    cases = [tuple(float(v) for v in c.split(",")) for c in args.cases] if args.cases else list(AUTHORS)
    plugins = default_plugins()
    runs: dict[tuple, list[dict]] = {case: [] for case in cases}
    load = []
    for _ in range(args.rounds):
        for case in cases:
            runs[case].append(run_once(*case, plugins))
            load.append(_load())
    rows = []
    print(f"finite volume, {CELLS} cells, rtol = atol = {TOLERANCE:g}, x_+(0) = {X_START}; "
          f"medians of {args.rounds} interleaved rounds; authors: {AUTHORS_SOURCE}")
    print(f"{'nu':>5} {'V':>4} {'status':>11} {'t_0.7':>11} {'steps':>6} {'theirs':>6} {'ratio':>5} "
          f"{'wall s':>7} {'cpu s':>6} {'theirs':>6} {'rej':>4} {'Nfail':>5} {'J':>5} {'LU':>5} orders 1..5")
    for case, results in runs.items():
        last = results[-1]
        st = last["stats"]
        theirs = AUTHORS.get(case, (None, None))
        row = {"nu": case[0], "volume": case[1], "status": last["status"], "message": last["message"],
               "t07": last["t07"], "steps": st.get("steps"), "authors_steps": theirs[0],
               "authors_wall_s": theirs[1], "wall_s": statistics.median(r["wall_s"] for r in results),
               "cpu_s": statistics.median(r["cpu_s"] for r in results),
               "walls_s": [r["wall_s"] for r in results], "cpus_s": [r["cpu_s"] for r in results], "stats": st}
        rows.append(row)
        ratio = f"{row['steps'] / theirs[0]:5.2f}" if theirs[0] else "    -"
        t07 = f"{row['t07']:11.7f}" if row["t07"] is not None else f"{'-':>11}"
        orders = " ".join(str(st.get(f"steps_at_order_{k}", 0)) for k in range(1, 6))
        print(f"{case[0]:5g} {case[1]:4g} {row['status']:>11} {t07} {row['steps']:6d} {theirs[0] or '-':>6} {ratio} "
              f"{row['wall_s']:7.2f} {row['cpu_s']:6.2f} {theirs[1] or '-':>6} {st.get('rejected_steps', 0):4d} "
              f"{st.get('newton_failures', 0):5d} {st.get('jacobian_evaluations', 0):5d} "
              f"{st.get('lu_decompositions', 0):5d} {orders}", flush=True)
        if row["status"] != "reached_x1":
            print(f"      {row['status']}: {row['message']}")
    print(f"load average while measuring: {max(load, default=[0])}")
    if args.json:
        args.json.write_text(json.dumps({"command": "python tests/benchmarks/paper_cases.py " + " ".join(argv or sys.argv[1:]),
                                         "authors_source": AUTHORS_SOURCE, "cells": CELLS, "tolerance": TOLERANCE,
                                         "rounds": args.rounds, "rows": rows, "load_average": load}, indent=2))
    return 0


def _load() -> list[float]:
    """The machine's load average (timings on a shared machine vary)."""
    return [float(v) for v in Path("/proc/loadavg").read_text().split()[:3]]


if __name__ == "__main__":
    sys.exit(main())
