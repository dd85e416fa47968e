"""The spectral-pressure scheme: its error against the degree N, and the small-drop limit.

    python docs/figures/spectral_pressure.py      # writes spectral_pressure.png and .csv here

Left: |t_0.7(N) - t_0.7(16)| for the reference scene (nu = 5, V_hat = 0.3, x_+(0) = 0.7)
at rtol 1e-10, against N, with the finite-volume scheme's error at n cells for scale.
Right: |nu| V_hat t_0.7 against V_hat for nu = 2, 5, -2 from the full model, with the
quadratic through V = 0.005, 0.01, 0.02 extrapolated to V = 0 and the point-force limit
6 (1 - X) / X = 18/7 (eq. S45).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

import bendoframe as bf

HERE = Path(__file__).resolve().parent
DEGREES = (4, 5, 6, 7, 8, 10, 12, 16)
VOLUMES = (0.005, 0.01, 0.02, 0.05, 0.1)
NUS = (2.0, 5.0, -2.0)
FV_CONTINUUM = 0.972075  # finite-volume extrapolation from 20..50 cells (docs/accuracy.md)


def t07(volume: float, nu: float, degree: int, rtol: float) -> float:
    scene = bf.validate({
        "drop": {"volume": volume, "x_plus": 0.7}, "physics": {"bendability": nu},
        "numerics": {"discretiser": {"name": "spectral-pressure", "degree": degree}, "rtol": rtol, "atol": rtol * 1e-3},
        "run": {"t_end": 1e5},
    })
    return bf.run_scene(scene).t_X(0.7)


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    values = {n: t07(0.3, 5.0, n, 1e-10) for n in DEGREES}
    errors = {n: abs(values[n] - values[DEGREES[-1]]) for n in DEGREES[:-1]}
    scaled = {nu: [abs(nu) * v * t07(v, nu, 8, 1e-8) for v in VOLUMES] for nu in NUS}
    with open(HERE / "spectral_pressure.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["quantity", "nu", "N_or_V", "value"])
        out.writerows(["t07", 5.0, n, f"{values[n]:.10f}"] for n in DEGREES)
        for nu in NUS:
            out.writerows(["nu_V_t07", nu, v, f"{s:.8f}"] for v, s in zip(VOLUMES, scaled[nu]))
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    left.semilogy(list(errors), list(errors.values()), "o-", label="spectral-pressure, degree N")
    cells = np.array([20, 40, 80])
    left.semilogy(cells / 10, 1.37 / cells**2, "s--", label="finite-volume, n = 10 N cells (1.37/n²)")
    left.set_xlabel("N (or n / 10)")
    left.set_ylabel("error in t₀.₇")
    left.legend()
    left.set_title("reference scene, rtol 1e-10")
    v = np.array(VOLUMES)
    for nu in NUS:
        fit = np.polyfit(v[:3], scaled[nu][:3], 2)
        line = right.plot(v, scaled[nu], "o", label=f"ν = {nu:g}: extrapolated {fit[-1]:.5f}")[0]
        grid = np.linspace(0.0, 0.02, 50)
        right.plot(grid, np.polyval(fit, grid), "-", color=line.get_color())
    right.axhline(18 / 7, color="k", lw=0.8, ls=":", label="6(1 − X)/X = 2.57143")
    right.set_xlabel("V̂")
    right.set_ylabel("|ν| V̂ t₀.₇")
    right.set_xlim(0.0, 0.105)
    right.legend(fontsize=8)
    right.set_title("small drops, full model (N = 8)")
    fig.tight_layout()
    fig.savefig(HERE / "spectral_pressure.png", dpi=120)
    for n in DEGREES:
        print(f"N = {n:2d}: t_0.7 = {values[n]:.10f}")
    for nu in NUS:
        print(f"nu = {nu:g}: " + ", ".join(f"{s:.6f}" for s in scaled[nu]))


if __name__ == "__main__":
    main()
