"""The default's accuracy where it is hard: the paper's map, a third of it near touching.

    python tests/benchmarks/accuracy_map.py --jobs 2 --json tests/benchmarks/results/accuracy_map.json \
        --markdown docs/figures/accuracy_map.md

1. The touching thresholds nu*(V_hat, x_+(0)): for each V_hat in 0.05 .. 0.5 and x_+(0) = 0.6,
   0.7, bisection on nu in [4, 10.5] down to a bracket of 2e-4, every run at degree 96 and
   rtol 1e-10 (its gap, at most 0.3 % off at 1e-3, moves nu* by less than 1e-4); where nothing
   touches up to 10.5 there is no threshold.
2. The points: nu uniform in [-10, 10.5] at random V_hat and x_+(0) (seeded), and, for every
   threshold, points at nu* +- delta with delta log-uniform in [1e-3, 0.2].
3. At each point the converged run and the default (the scene without [numerics]): status,
   t_0.7 (t at the end where t_0.7 is undefined), the smallest gap, and the default's own
   error estimates. The converged run is degree 96 at rtol 1e-10, checked against degree 64;
   where the two differ by more than 1e-7 in t or 1e-6 in the gap (relative), as they do once
   the gap closes below ~3e-3, it is degree 192 checked against degree 160.

The summary says, over the points: the default's largest relative errors in t and in the
gap, how often its estimates bound the true errors, and whether every status agrees with the
converged one except within 1e-3 in nu of a threshold. ``--reuse FILE`` takes the thresholds,
the points and the converged runs from an earlier ``--json`` and runs the default (and any
reference that needs the finer pair) again: for a change of the default alone.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import bendoframe as bf


def _fixed(degree: int) -> dict:
    return {"discretiser": {"name": "spectral-pressure", "degree": degree}, "rtol": 1e-10, "atol": 1e-13}


CONVERGED, CHECK = _fixed(96), _fixed(64)
FINE, FINE_CHECK = _fixed(192), _fixed(160)
AGREE_T, AGREE_GAP = 1e-7, 1e-6  # a reference and its check agree within these, relative
VOLUMES = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5]
STARTS = [0.6, 0.7]
NU_RANGE = (-10.0, 10.5)
T_END = 1e4


def scene(nu: float, volume: float, x_plus: float, numerics: dict | None = None) -> dict:
    out = {"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu}, "run": {"t_end": T_END}}
    if numerics:
        out["numerics"] = numerics
    return out


def measure(nu: float, volume: float, x_plus: float, numerics: dict | None) -> dict:
    start = time.process_time()
    result = bf.run(scene(nu, volume, x_plus, numerics))
    s = result.summary()
    i = int(np.argmin(result.min_gap))
    return {"status": s["status"], "t": s["t"], "t_07": s["t_07"], "t_07_error": s["t_07_error"],
            "min_gap": s["min_gap"], "min_gap_error": s["min_gap_error"], "warnings": s["warnings"],
            "resolution": s["resolution"], "steps": s["steps"], "cpu_s": time.process_time() - start,
            "gap_estimate_max": float(np.nanmax(np.concatenate([[0.0], result.gap_error[: i + 1]]))),
            "rates_integral": float(np.nansum(np.nan_to_num(result.rate_error[1:]) * np.diff(result.t)))}


def touches(nu: float, volume: float, x_plus: float) -> bool:
    return measure(nu, volume, x_plus, CONVERGED)["status"] == "walls_touch"


def threshold(series: tuple[float, float]) -> dict:
    """nu* for one (V_hat, x_+(0)) by bisection on converged runs, or None below 10.5."""
    volume, x_plus = series
    low, high = 4.0, NU_RANGE[1]
    if touches(low, volume, x_plus) or not touches(high, volume, x_plus):
        return {"volume": volume, "x_plus": x_plus, "threshold": None, "bracket": None}
    while high - low > 2e-4:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if touches(mid, volume, x_plus) else (mid, high)
    return {"volume": volume, "x_plus": x_plus, "threshold": 0.5 * (low + high), "bracket": [low, high]}


def agree(run: dict, check: dict) -> bool:
    """True when a reference and its check agree: the same status, t and gap within AGREE_*."""
    return (run["status"] == check["status"]
            and abs(_quantity(run) - _quantity(check)) <= AGREE_T * _quantity(run)
            and abs(run["min_gap"] - check["min_gap"]) <= AGREE_GAP * run["min_gap"])


def reference(nu: float, volume: float, x_plus: float, done: dict | None = None) -> dict:
    """The converged run and its check: degree 96 against 64 (or ``done``'s), else 192 against 160."""
    coarse = done or {"converged": measure(nu, volume, x_plus, CONVERGED),
                      "check": measure(nu, volume, x_plus, CHECK), "reference_degree": 96}
    if coarse["reference_degree"] == 192 or agree(coarse["converged"], coarse["check"]):
        return {key: coarse[key] for key in ("converged", "check", "reference_degree")}
    return {"converged": measure(nu, volume, x_plus, FINE), "check": measure(nu, volume, x_plus, FINE_CHECK),
            "reference_degree": 192}


def point(args: tuple) -> dict:
    nu, volume, x_plus, done = args
    return {"nu": nu, "volume": volume, "x_plus": x_plus, **reference(nu, volume, x_plus, done),
            "default": measure(nu, volume, x_plus, None)}


def points(thresholds: list[dict], n_random: int, per_threshold: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    out = [(float(rng.uniform(*NU_RANGE)), float(rng.choice(VOLUMES)), float(rng.choice(STARTS)))
           for _ in range(n_random)]
    out = [(nu, v, x) for nu, v, x in out if abs(nu) > 0.05]
    for th in thresholds:
        if th["threshold"] is None:
            continue
        for k in range(per_threshold):
            delta = 10 ** rng.uniform(-3, math.log10(0.2))
            nu = th["threshold"] + (delta if k % 2 else -delta)
            if nu <= NU_RANGE[1]:
                out.append((float(nu), th["volume"], th["x_plus"]))
    return out


def near_threshold(p: dict, thresholds: list[dict], width: float) -> bool:
    return any(th["threshold"] is not None and th["volume"] == p["volume"] and th["x_plus"] == p["x_plus"]
               and abs(p["nu"] - th["threshold"]) <= width for th in thresholds)


def _quantity(m: dict) -> float:
    return m["t_07"] if m["t_07"] is not None else m["t"]


def resolves_the_default(r: dict) -> bool:
    """True when a reference is known well enough to test the default's estimates: it is within
    a tenth of them of its check (where the default made them)."""
    c, d, k = r["converged"], r["default"], r["check"]
    t_ok = d["t_07_error"] is None or abs(_quantity(c) - _quantity(k)) <= 0.1 * d["t_07_error"]
    gap_ok = d["min_gap_error"] is None or abs(c["min_gap"] - k["min_gap"]) <= 0.1 * d["min_gap_error"]
    return t_ok and gap_ok


def summarise(rows: list[dict], thresholds: list[dict]) -> dict:
    near = [r for r in rows if near_threshold(r, thresholds, 0.2)]
    same, t_err, g_err, t_bound, g_bound, agreed, spread, disagree_far = [], [], [], [], [], [], [], []
    gap_spread = []
    for r in rows:
        c, d, k = r["converged"], r["default"], r["check"]
        agreed.append(agree(c, k))
        spread.append(abs(_quantity(c) - _quantity(k)) / _quantity(c))
        gap_spread.append(abs(c["min_gap"] - k["min_gap"]) / c["min_gap"])
        if c["status"] != d["status"]:
            if not near_threshold(r, thresholds, 1e-3):
                disagree_far.append((r["nu"], r["volume"], r["x_plus"], c["status"], d["status"]))
            continue
        same.append(r)
        te = abs(_quantity(d) - _quantity(c))
        ge = abs(d["min_gap"] - c["min_gap"])
        t_err.append(te / _quantity(c))
        g_err.append(ge / c["min_gap"])
        if d["t_07_error"] is not None:
            t_bound.append(te <= d["t_07_error"])
        if d["min_gap_error"] is not None and d["status"] != "walls_touch":
            g_bound.append(ge <= d["min_gap_error"])
    return {"points": len(rows), "near_threshold_0.2": len(near), "same_status": len(same),
            "status_differs_beyond_1e-3_of_a_threshold": disagree_far,
            "references_at_degree_192": sum(r["reference_degree"] == 192 for r in rows),
            "references_agreeing_with_their_check": int(np.sum(agreed)),
            "references_resolving_the_default": sum(resolves_the_default(r) for r in rows),
            "reference_t_spread_max": float(np.max(spread)), "reference_gap_spread_max": float(np.max(gap_spread)),
            "t_relative_error_max": float(np.max(t_err)), "t_relative_error_median": float(np.median(t_err)),
            "gap_relative_error_max": float(np.max(g_err)), "gap_relative_error_median": float(np.median(g_err)),
            "t_estimate_bounds": [int(np.sum(t_bound)), len(t_bound)],
            "gap_estimate_bounds": [int(np.sum(g_bound)), len(g_bound)],
            "default_cpu_s_median": float(np.median([r["default"]["cpu_s"] for r in rows])),
            "default_cpu_s_max": float(np.max([r["default"]["cpu_s"] for r in rows]))}


def markdown(summary: dict, thresholds: list[dict], command: str) -> str:
    """The summary as the Markdown docs/accuracy.md includes."""
    t_b, g_b = summary["t_estimate_bounds"], summary["gap_estimate_bounds"]
    far = summary["status_differs_beyond_1e-3_of_a_threshold"]
    rows = [
        ("points (within 0.2 in ν of a threshold)", f"{summary['points']} ({summary['near_threshold_0.2']})",
         "≥ 100 (≥ a third)"),
        ("references agreeing with their check to 1e-7 in t, 1e-6 in the gap (at degree 192 where 96 did not)",
         f"{summary['references_agreeing_with_their_check']} ({summary['references_at_degree_192']} at degree 192)",
         ""),
        ("references within a tenth of the default's estimates of their check (largest spread: t, gap)",
         (f"{summary['references_resolving_the_default']} ({summary['reference_t_spread_max']:.1e}, "
          f"{summary['reference_gap_spread_max']:.1e})"), "all"),
        ("largest relative error of t₀.₇ (median)",
         f"{summary['t_relative_error_max']:.1e} ({summary['t_relative_error_median']:.1e})", "1e-5"),
        ("largest relative error of the smallest gap (median)",
         f"{summary['gap_relative_error_max']:.1e} ({summary['gap_relative_error_median']:.1e})", "1 %"),
        ("t₀.₇'s estimate bounds its error", f"{t_b[0]} of {t_b[1]} ({t_b[0] / t_b[1]:.0%})", "95 %"),
        ("the gap's estimate bounds its error", f"{g_b[0]} of {g_b[1]} ({g_b[0] / g_b[1]:.0%})", "95 %"),
        ("statuses differing beyond 1e-3 in ν of a threshold", str(len(far)), "0"),
        ("the default's CPU time, median (largest)",
         f"{summary['default_cpu_s_median']:.2f} s ({summary['default_cpu_s_max']:.1f} s)", ""),
    ]
    lines = [f"<!-- written by `{command}` -->", "", "| over the points | measured | asked for |",
             "|---|--:|--:|", *(f"| {a} | {b} | {c} |" for a, b, c in rows),
             "", "| V̂ | ν* at x₊(0) = 0.6 | ν* at x₊(0) = 0.7 |", "|---|--:|--:|"]
    by = {(th["volume"], th["x_plus"]): th["threshold"] for th in thresholds}
    for v in VOLUMES:
        cells = [f"{by[(v, x)]:.4f}" if by.get((v, x)) is not None else "none ≤ 10.5" for x in STARTS]
        lines.append(f"| {v:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _plain(value):
    """A numpy scalar as the Python number JSON writes (counts of numpy booleans are int64)."""
    return value.item()


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--random", type=int, default=70, help="points spread over the map")
    ap.add_argument("--per-threshold", type=int, default=4, help="points near each threshold")
    ap.add_argument("--seed", type=int, default=74503)
    ap.add_argument("--json", help="write thresholds, points and the summary here")
    ap.add_argument("--markdown", help="write the summary as Markdown here")
    ap.add_argument("--from-json", help="summarise a study already written with --json instead of running one")
    ap.add_argument("--reuse", help="take thresholds, points and converged runs from this --json; run the rest")
    args = ap.parse_args(argv)
    if args.from_json:
        with open(args.from_json) as fh:
            done = json.load(fh)
        thresholds, rows, command = done["thresholds"], done["rows"], done["command"]
    else:
        command = "python tests/benchmarks/accuracy_map.py " + " ".join(argv if argv is not None else sys.argv[1:])
        with ProcessPoolExecutor(args.jobs) as pool:
            if args.reuse:
                with open(args.reuse) as fh:
                    earlier = json.load(fh)
                thresholds = earlier["thresholds"]
                todo = [(r["nu"], r["volume"], r["x_plus"], {"reference_degree": 96, **r}) for r in earlier["rows"]]
            else:
                thresholds = list(pool.map(threshold, [(v, x) for v in VOLUMES for x in STARTS]))
                print("thresholds:", [(t["volume"], t["x_plus"], t["threshold"]) for t in thresholds], flush=True)
                todo = [(*p, None) for p in points(thresholds, args.random, args.per_threshold, args.seed)]
            rows = list(pool.map(point, todo))
    summary = summarise(rows, thresholds)
    print(json.dumps(summary, indent=1, default=_plain))
    if args.json and not args.from_json:
        with open(args.json, "w") as fh:
            json.dump({"command": command, "thresholds": thresholds, "rows": rows, "summary": summary}, fh, indent=1,
                      default=_plain)
    if args.markdown:
        with open(args.markdown, "w") as fh:
            fh.write(markdown(summary, thresholds, command))


if __name__ == "__main__":
    main()
