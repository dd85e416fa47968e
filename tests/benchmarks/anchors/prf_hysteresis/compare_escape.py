"""The authors' escape positions against the quasi-static bound, on their own grid.

Reads two of their data files from a local git mirror of
alextbradley/Contact-angle-hysteresis-PRF (never copied into this repository):
``Data/numerics_comparison_data.mat`` (their Fig. 11 points: the x_+(0) above which their
dynamic code lets the drop escape, by bisection to 5e-3, V_hat = 0.2) and
``Data/V_pt2.mat`` (their equilibria, "Set 2": the equilibrium x_+ on a (lambda_e, nu)
grid). For each (lambda, nu) it writes both with this package's quasi-static escape
position x_+* (:func:`bendoframe.studies.trapping.largest_resting_front`): no drop of this
volume rests with its front beyond x_+*, so a drop released from rest beyond it cannot be
trapped (its front only advances).

Usage::

    python tests/benchmarks/anchors/prf_hysteresis/compare_escape.py \
        --mirror /work/.mirror/alextbradley+Contact-angle-hysteresis-PRF/repo \
        --out tests/benchmarks/results/prf_escape_vs_quasi_static.csv
"""

from __future__ import annotations

import argparse
import io
import subprocess
from pathlib import Path

import numpy as np
import scipy.io
from table import write_table  # this folder's helper (the scripts run from here)

from bendoframe.studies.figures.trapping import VOLUME, escape_position


def mat(mirror: Path, path: str) -> dict:
    blob = subprocess.run(
        ["git", "--git-dir", str(mirror), "show", f"HEAD:{path}"], check=True, capture_output=True
    ).stdout
    return scipy.io.loadmat(io.BytesIO(blob))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mirror", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--xtol", type=float, default=1e-4)
    args = ap.parse_args(argv)
    numerics = mat(args.mirror, "Data/numerics_comparison_data.mat")
    equilibria = mat(args.mirror, "Data/V_pt2.mat")
    if abs(float(numerics["V"].item()) - VOLUME) > 1e-12:
        raise SystemExit(f"their numerics are for V = {float(numerics['V'])}, not {VOLUME}")
    lambdas = numerics["hysparmax_out"].ravel()
    nus = numerics["nu_out"].ravel()
    escape = numerics["xu0_escape"]
    le2, nu2, xu2 = equilibria["lambda_e2"].ravel(), equilibria["nu2"].ravel(), equilibria["xu2"]
    rows = []
    for i, lam in enumerate(lambdas):
        for j, nu in enumerate(nus):
            k, m = int(np.argmin(abs(le2 - lam))), int(np.argmin(abs(nu2 - nu)))
            ours = escape_position(float(nu), float(lam), args.xtol)
            theirs = float(escape[i, j])
            rows.append(
                {
                    "lambda": round(float(lam), 6),
                    "nu": float(nu),
                    "their_escape_x_plus0": theirs,
                    "their_equilibrium_x_plus": float(xu2[k, m]),
                    "their_equilibrium_at": f"lambda_e={le2[k]:.5f} nu={nu2[m]:.3f}",
                    "our_x_plus_star": ours,
                    "their_escape_minus_x_plus_star": theirs - ours if np.isfinite(theirs) else "",
                }
            )
            print(rows[-1], flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_table(args.out, rows, "inf: their bisection found no escape below 0.95")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
