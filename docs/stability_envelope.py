"""Run every hard case of docs/stability.md and print its row of the envelope table.

    python docs/stability_envelope.py            # the quick cases (~1 min on one core)
    python docs/stability_envelope.py --slow     # also 1600 cells and V = 0.01 at 30 cells
    python docs/stability_envelope.py --noise    # the round-off law: dx_+/dt noise from one ulp

Each row: the case, its status and message, the time reached, accepted steps, wall time
and the relative volume drift. The same cases are regression tests in
tests/physics/test_hard_cases.py.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings


def scene(nu=5.0, volume=0.3, x_plus=0.7, cells=30, rtol=1e-5, t_end=1e7, support="clamped-free",
          max_steps=100_000):
    return {
        "channel": {"support": support},
        "drop": {"volume": volume, "x_plus": x_plus},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": "finite-volume", "cells": cells, "rtol": rtol, "atol": 1e-9,
                     "max_steps": max_steps},
        "run": {"t_end": t_end},
    }


QUICK = {
    "reference (nu 5, V 0.3, 30 cells)": scene(),
    "tiny drop V = 0.01 (8 cells)": scene(volume=0.01, cells=8),
    "tiny drop V = 0.005 (8 cells)": scene(volume=0.005, cells=8),
    "against the clamp x_-(0) = 1e-3": scene(x_plus=0.301, t_end=20.0),
    "nu = 50 (20 cells)": scene(nu=50.0, cells=20),
    "nu = 50 (40 cells)": scene(nu=50.0, cells=40),
    "nu = 50 (80 cells)": scene(nu=50.0, cells=80),
    "nu = -50": scene(nu=-50.0),
    "nu = 1e-4 (8 cells, rtol 1e-6)": scene(nu=1e-4, cells=8, rtol=1e-6),
    "nu = -1e-4 (8 cells, rtol 1e-6)": scene(nu=-1e-4, cells=8, rtol=1e-6),
    "coarsest grid, 8 cells": scene(cells=8),
    "16 cells": scene(cells=16),
    "32 cells": scene(cells=32),
}
SLOW = {
    "tiny drop V = 0.01 (30 cells)": scene(volume=0.01, cells=30),
    # the fine grids grind on at tiny steps: a step budget ends them with a status
    "fine grid, 400 cells (rtol 1e-6, max_steps 3000)": scene(cells=400, rtol=1e-6, max_steps=3000),
    "fine grid, 1600 cells (rtol 1e-6, max_steps 3000)": scene(cells=1600, rtol=1e-6, max_steps=3000),
}


def row(name: str, data: dict) -> str:
    start = time.perf_counter()
    result = bf.run_scene(bf.validate(data))
    wall = time.perf_counter() - start
    s = result.summary()
    extra = f"touch at x = {s['min_gap_x']:.3g}" if result.status == bf.Status.WALLS_TOUCH else ""
    t07 = f"{s['t_07']:.5g}" if s["t_07"] is not None else "-"
    return (f"| {name} | `{s['status']}` {result.message} {extra} | {s['t']:.4g} | {t07} | "
            f"{s['steps']} | {wall:.2f} | {s['volume_drift']:.1e} |")


def clamped_clamped_row(x_plus: float) -> str:
    data = scene(volume=0.3, x_plus=x_plus, cells=20, support="clamped-clamped")
    system = default_plugins()["discretiser"].create("finite-volume", {"cells": 20}).build(bf.build_model(bf.validate(data)))
    start = time.perf_counter()
    traj = integrate(system, RunSettings(t_end=1e4, rtol=1e-5, atol=1e-9))
    wall = time.perf_counter() - start
    middle = 0.5 * (np.array(traj.x_minus) + np.array(traj.x_plus))
    volume = np.array(traj.volume)
    drift = float(np.max(np.abs(volume / volume[0] - 1)))
    return (f"| clamped-clamped from x_+(0) = {x_plus} to t = 1e4 (20 cells) | `{traj.status.value}` "
            f"{traj.message} final middle - 1/2 = {middle[-1] - 0.5:.1e} | {traj.t[-1]:.4g} | - | "
            f"{traj.stats['steps']} | {wall:.2f} | {drift:.1e} |")


def noise_table() -> None:
    """Perturb U by one ulp at random and measure the spread of dx_+/dt (at t = 0)."""
    rng = np.random.default_rng(0)
    print("| V | cells | l/n | noise in dx+/dt | noise / (|nu| V X^2 / 6) |")
    print("|---|---|---|---|---|")
    for volume in (0.3, 0.1, 0.03, 0.01):
        for cells in (8, 30, 100, 400, 1600):
            model = bf.build_model(bf.validate(scene(volume=volume, cells=cells)))
            system = default_plugins()["discretiser"].create("finite-volume", {"cells": cells}).build(model)
            y, n = system.y0, cells
            f0 = system.rhs(0.0, y)[-1]
            spread = []
            for _ in range(20):
                z = y.copy()
                z[:n] *= 1 + 2.2e-16 * rng.standard_normal(n)
                spread.append(system.rhs(0.0, z)[-1] - f0)
            noise = float(np.std(spread))
            speed = 5.0 * volume * 0.7**2 / 6
            print(f"| {volume} | {cells} | {volume / cells:.1e} | {noise:.1e} | {noise / speed:.1e} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--slow", action="store_true", help="also the slow cases")
    parser.add_argument("--noise", action="store_true", help="print the round-off table only")
    args = parser.parse_args()
    if args.noise:
        noise_table()
        return
    print("| case | status | t reached | t_0.7 | steps | wall s | volume drift |")
    print("|---|---|---|---|---|---|---|")
    cases = {**QUICK, **(SLOW if args.slow else {})}
    for name, data in cases.items():
        print(row(name, data), flush=True)
    if "clamped-clamped" in default_plugins()["support"]:
        for x_plus in (0.65, 0.8):
            print(clamped_clamped_row(x_plus), flush=True)


if __name__ == "__main__":
    main()
