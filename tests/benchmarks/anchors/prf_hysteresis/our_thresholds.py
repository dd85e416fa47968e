"""Our code on the authors' Fig. 11 criterion: escape iff x_+ = 1 is reached by t_end.

Their bisection (``Generate_numerics_data_Fig11.m``) counts a run that is still going at
t = t_end as trapped. This brackets, for a few (lambda, nu), the x_+(0) at which our
spectral-pressure runs (12 points, rtol 1e-6) first reach the end by t_end = 10, beside
their value and the quasi-static escape position x_+*.

Usage::

    python tests/benchmarks/anchors/prf_hysteresis/our_thresholds.py \
        --out tests/benchmarks/results/prf_fig11_thresholds.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

from table import write_table  # this folder's helper (the scripts run from here)

import bendoframe as bf
from bendoframe.studies.figures.trapping import escape_position
from bendoframe.studies.trapping import VOLUME, authors_scene

#: (lambda, nu, their escape x_+(0) from Data/numerics_comparison_data.mat)
CASES = (
    (0.02, 2.0, 0.8025),
    (0.02, 3.0, 0.68832031),
    (0.02, 5.0, 0.555625),
    (0.04, 3.0, 0.79324219),
    (0.06, 4.0, 0.7778125),
    (0.1, 5.0, 0.78089844),
)


def reaches_end(lam: float, nu: float, x0: float, t_end: float) -> bool:
    r = bf.run_scene(bf.validate(authors_scene(x0, nu, lam, t_end)))
    return r.status is bf.Status.REACHED_X1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--xtol", type=float, default=2.5e-3)
    args = ap.parse_args(argv)
    rows = []
    for lam, nu, theirs in CASES:
        star = escape_position(nu, lam, 1e-4)
        # their bracket: from just above V_hat (trapped) to the end; start 0.1 below x_+*
        # (beyond x_+* nothing rests, but a drop released below it may still escape)
        lo, hi = max(VOLUME + 0.01, star - 0.1), 0.99
        if reaches_end(lam, nu, lo, args.t_end):
            raise SystemExit(f"lambda = {lam}, nu = {nu}: escapes already from x_+(0) = {lo}")
        while hi - lo > args.xtol:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if reaches_end(lam, nu, mid, args.t_end) else (mid, hi)
        rows.append(
            {
                "lambda": lam,
                "nu": nu,
                "t_end": args.t_end,
                "our_escape_lo": round(lo, 5),
                "our_escape_hi": round(hi, 5),
                "their_escape_x_plus0": theirs,
                "x_plus_star": round(star, 5),
            }
        )
        print(rows[-1], flush=True)
    write_table(args.out, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
