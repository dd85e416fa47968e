"""The paper's scheme against the authors' code, both run here, interleaved: steps, CPU, t_0.7.

    python tests/benchmarks/paper_cases.py \
        --mirror /work/.mirror/alextbradley+Contact-angle-hysteresis-PRF/repo \
        --scratch /work/scratch/paper_cases --json tests/benchmarks/results/paper_cases.json

Cases of Bradley et al. (PRL 2019) from x_+(0) = 0.7 to x_+ = 1, ode15s / BDF at
rtol = atol = 1e-8. Theirs: their MATLAB ``fout``, ``EventsFcn`` and automatic-differentiation
Jacobian from a local git mirror of alextbradley/Contact-angle-hysteresis-PRF, exported at
run time to a scratch directory (never into this repository) by the PRF anchor's
:func:`run_octave.export` and run under GNU Octave by ``prf_end_time.m`` (pinning events
masked, the end event at x_+ = 1). Ours: ``finite-volume`` at the same cells. Each round runs
every (case, cells) pair, ours then theirs, so that a slow spell of the shared machine
affects both; a run of theirs past ``--timeout`` seconds is reported as not finished.

Needs ``octave-cli`` (Debian package ``octave``); without it this script says so and exits 0
having run nothing (the default test suite never needs Octave).
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import bendoframe as bf
from bendoframe.host.manager import default_plugins

ANCHOR = Path(__file__).resolve().parent / "anchors" / "prf_hysteresis"
sys.path.insert(0, str(ANCHOR))
import run_octave  # the PRF anchor's export of their code, next to this file

CASES = ((5.0, 0.3), (1.0, 0.5), (-1.0, 0.2))
#: their published settings: RelTol = AbsTol = 1e-8 (``--tolerance`` sets both codes' tolerances)
TOLERANCE, X_START = 1e-8, 0.7
#: The continuum t_0.7 of each case: spectral-pressure at these degrees, rtol 1e-10 (the two
#: agree to ~1e-10 on these cases; docs/performance.md, "The reference value").
CONTINUUM_DEGREES = (12, 16)


def _scene(nu: float, volume: float, discretiser: dict, tolerance: float):
    return bf.validate({
        "drop": {"volume": volume, "x_plus": X_START},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": discretiser, "rtol": tolerance, "atol": tolerance},
        "run": {"t_end": 1000.0},
    })


def continuum(nu: float, volume: float) -> dict:
    """t_0.7 by spectral-pressure at the two degrees; the finer is the value compared with."""
    values = [bf.run_scene(_scene(nu, volume, {"name": "spectral-pressure", "degree": d}, 1e-10)).t_X(X_START)
              for d in CONTINUUM_DEGREES]
    return {"t07": values[-1], "degrees": list(CONTINUUM_DEGREES), "values": values}


def ours(nu: float, volume: float, cells: int, tolerance: float = TOLERANCE) -> dict:
    scene = _scene(nu, volume, {"name": "finite-volume", "cells": cells}, tolerance)
    c0 = time.process_time()
    result = bf.run_scene(scene)
    cpu = time.process_time() - c0
    return {"status": result.status.value, "t07": result.t_X(X_START), "steps": result.stats.get("steps"), "cpu_s": cpu}


def theirs(code: Path, nu: float, volume: float, cells: int, scratch: Path, timeout: float,
           tolerance: float = TOLERANCE, slope: bool = False) -> dict:
    """Their run; with ``slope``, ode15s is given the initial slope (below 1e-8 Octave's IDA
    stops at t = 0 without it; at 1e-8 it moves their t_0.7 by ~3e-6)."""
    out = scratch / f"theirs_{nu:g}_{volume:g}_{cells}_{tolerance:g}.txt"
    out.unlink(missing_ok=True)
    call = (f"prf_end_time('{code}', {nu}, {volume}, {X_START}, {cells}, 1000, '{out}', {tolerance}, "
            f"{'true' if slope else 'false'})")
    try:
        proc = subprocess.run(["octave-cli", "--no-gui", "--quiet", "--eval", f"addpath('{ANCHOR}'); {call}"],
                              capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        return {"status": f"did not finish in {timeout:g} s"}
    if not out.exists():
        lines = [line for line in (proc.stdout + proc.stderr).splitlines() if "error" in line.lower()]
        return {"status": "failed", "message": lines[0] if lines else f"exit {proc.returncode}"}
    values = dict(line.split(" ", 1) for line in out.read_text().splitlines())
    reached = values["event"].strip() == "5"
    return {"status": "reached_x1" if reached else f"event {values['event'].strip()}",
            "t07": float(values["t_end"]) if reached else None, "steps": int(values["steps"]),
            "cpu_s": float(values["cpu_s"])}


def rhs_agreement(code: Path, nu: float, cells: int, scratch: Path) -> float:
    """max |ours - theirs| / max |theirs| of the two right-hand sides at one deflected state
    (their ``fout``, unmodified, evaluated by Octave)."""
    model = bf.build_model(_scene(nu, 0.3, {"name": "finite-volume", "cells": cells}, TOLERANCE))
    system = default_plugins()["discretiser"].create("finite-volume", {"cells": cells}).build(model)
    z = (np.arange(cells) + 0.5) / cells
    length, x_minus = 0.32, 0.41
    h = 1.0 + 0.05 * np.sin(np.pi * z) + 0.01 * np.cos(2 * np.pi * z + 0.3) - 0.02 * z
    y = np.concatenate([length * h, [x_minus, x_minus + length]])
    state, out = scratch / "rhs_state.txt", scratch / "rhs_theirs.txt"
    np.savetxt(state, y, fmt="%.17g")
    script = (f"addpath('{code}'); y = load('{state}'); f = fout(0, y, {cells}, {nu}, [2 2], 0); "
              f"fid = fopen('{out}', 'w'); fprintf(fid, '%.17g\\n', f); fclose(fid);")
    subprocess.run(["octave-cli", "--no-gui", "--quiet", "--eval", script], capture_output=True, check=True)
    theirs_f = np.loadtxt(out)
    return float(np.max(np.abs(system.rhs(0.0, y) - theirs_f)) / np.max(np.abs(theirs_f)))


def octave_version() -> str:
    out = subprocess.run(["octave-cli", "--version"], capture_output=True, text=True, check=True).stdout
    return out.splitlines()[0]


def _median(runs: list[dict], key: str):
    values = [r[key] for r in runs if r.get(key) is not None]
    return statistics.median(values) if values else None


def summary(case: tuple, cells: int, mine: list[dict], authors: list[dict], exact: float) -> dict:
    row = {"nu": case[0], "volume": case[1], "cells": cells, "continuum_t07": exact}
    for who, runs in (("ours", mine), ("theirs", authors)):
        last = runs[-1]
        row[who] = {"status": last["status"], "t07": last.get("t07"), "steps": last.get("steps"),
                    "cpu_s": _median(runs, "cpu_s"), "cpus_s": [r.get("cpu_s") for r in runs],
                    "message": last.get("message", "")}
        row[who]["error"] = last["t07"] - exact if last.get("t07") is not None else None
    t_ours, t_theirs = row["ours"]["t07"], row["theirs"]["t07"]
    row["relative_difference"] = (t_ours - t_theirs) / t_theirs if t_ours and t_theirs else None
    return row


def _cell(value, fmt: str, width: int) -> str:
    if value is None:
        return f"{'-':>{width}}"
    return f"{value:+{width}{fmt}}" if fmt.endswith("e") else f"{value:{width}{fmt}}"


def print_row(row: dict) -> None:
    parts = [f"{row['nu']:4g} {row['volume']:4g} {row['cells']:5d}"]
    for who in ("ours", "theirs"):
        r = row[who]
        parts.append(f"{_cell(r['t07'], '.7f', 10)} {_cell(r['error'], '.1e', 8)} {_cell(r['steps'], 'd', 5)} "
                     f"{_cell(r['cpu_s'], '.2f', 6)}")
    parts.append(_cell(row["relative_difference"], ".1e", 8))
    print(" | ".join(parts), flush=True)
    for who in ("ours", "theirs"):
        if row[who]["status"] != "reached_x1":
            print(f"      {who}: {row[who]['status']} {row[who]['message']}".rstrip(), flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mirror", type=Path, required=True, help="git dir of the authors' repository")
    parser.add_argument("--scratch", type=Path, required=True, help="scratch directory (outside the repo)")
    parser.add_argument("--cells", type=int, nargs="+", default=[50, 100])
    parser.add_argument("--cases", type=str, nargs="+", help="nu,V pairs (default: the three paper cases)")
    parser.add_argument("--rounds", type=int, default=1, help="interleaved rounds (CPU medians over them)")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds before a run of theirs is stopped")
    parser.add_argument("--tolerance", type=float, default=TOLERANCE, help="rtol = atol of both codes")
    parser.add_argument("--initial-slope", action="store_true",
                        help="give their ode15s the initial slope (needed below 1e-8)")
    parser.add_argument("--json", type=Path, help="write the measurements here")
    args = parser.parse_args(argv)
    if shutil.which("octave-cli") is None:
        print("paper_cases: octave-cli not found; install GNU Octave (Debian: apt-get install octave). Nothing run.")
        return 0
    cases = [tuple(float(v) for v in c.split(",")) for c in args.cases] if args.cases else list(CASES)
    code = run_octave.export(args.mirror, args.scratch, "as-is")  # their files, unmodified
    header = {"octave": octave_version(), "their_commit": run_octave.commit_of(args.mirror),
              "tolerance": args.tolerance, "initial_slope": args.initial_slope, "x_plus0": X_START,
              "rounds": args.rounds, "timeout_s": args.timeout}
    print(f"{header['octave']}; the authors' code at commit {header['their_commit']}; rtol = atol = {args.tolerance:g}"
          f"{' (theirs given the initial slope)' if args.initial_slope else ''}; "
          f"CPU seconds (medians of {args.rounds} interleaved rounds); error against the continuum t_0.7")
    header["rhs_relative_difference"] = {str(n): rhs_agreement(code, 5.0, n, args.scratch) for n in args.cells}
    print("right-hand sides at one deflected state (nu = 5): max |ours - theirs| / max |theirs| = "
          + ", ".join(f"{v:.1e} ({n} cells)" for n, v in header["rhs_relative_difference"].items()))
    pairs = [(case, cells) for case in cases for cells in args.cells]
    runs = {pair: ([], []) for pair in pairs}
    load = []
    for _ in range(args.rounds):
        for case, cells in pairs:
            runs[(case, cells)][0].append(ours(*case, cells, args.tolerance))
            runs[(case, cells)][1].append(theirs(code, *case, cells, args.scratch, args.timeout,
                                                 args.tolerance, args.initial_slope))
            load.append([float(v) for v in Path("/proc/loadavg").read_text().split()[:3]])
    exact = {case: continuum(*case) for case in cases}
    for case, value in exact.items():
        print(f"continuum nu = {case[0]:g}, V = {case[1]:g}: t_0.7 = {value['t07']:.9f} (spectral-pressure N = "
              f"{', '.join(map(str, value['degrees']))}: {', '.join(f'{v:.10f}' for v in value['values'])})")
    rows = [summary(case, cells, *runs[(case, cells)], exact[case]["t07"]) for case, cells in pairs]
    print(f"{'nu':>4} {'V':>4} {'cells':>5} | {'ours t_0.7':>10} {'error':>8} {'steps':>5} {'cpu s':>6} | "
          f"{'their t_0.7':>10} {'error':>8} {'steps':>5} {'cpu s':>6} | ours/theirs - 1")
    for row in rows:
        print_row(row)
    print(f"load average while measuring (max): {max(load)}")
    if args.json:
        args.json.write_text(json.dumps({"command": "python tests/benchmarks/paper_cases.py "
                                         + " ".join(argv if argv is not None else sys.argv[1:]),
                                         **header, "continuum": {f"{c[0]:g},{c[1]:g}": v for c, v in exact.items()},
                                         "rows": rows, "load_average": load}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
