"""How much rounding the state perturbs the front speed, against the cell count.

    python docs/figures/roundoff_noise.py

The flux of eq. (E:Qflux) holds the fifth z-derivative of U, and the cell update takes
one more difference: rounding errors of relative size eps in U reach dU/dt multiplied by
about n^6, and the kinematic condition (E:NumEq2) carries n^5 of them into dx_+/dt. For
each n this runs the reference scene to t = T at rtol 1e-6, rounds the state randomly at
the level of machine epsilon, and prints how much dx_+/dt changes relative to its value.
When that noise nears the integrator's tolerance, the stiff solver can no longer meet
it and its step size collapses (docs/accuracy.md). Writes ``roundoff_noise.csv`` here.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

import bendoframe as bf
from bendoframe.scenes.runner import build_model
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings

HERE = Path(__file__).resolve().parent
SCENE = HERE.parents[1] / "bendoframe" / "examples" / "reference_finite_volume.toml"
CELLS = (20, 40, 80, 160, 320)
T = 0.02  # early in the run, before the finest meshes fail (160 cells fail near t = 0.06)
SAMPLES = 20


def front_speed_noise(cells: int, rng: np.random.Generator) -> dict[str, float]:
    """The relative change of dx_+/dt when the state at t = T is rounded at eps."""
    scene = bf.load_scene(SCENE, [f"numerics.discretiser.cells={cells}"])
    system = scene.numerics.discretiser.create().build(build_model(scene))
    traj = integrate(system, RunSettings(t_end=T, rtol=1e-6, atol=1e-9))
    y = traj.y_final
    i = system.menisci_index[1]
    speed = system.rhs(T, y)[i]
    eps = np.finfo(float).eps
    changes = [system.rhs(T, y * (1.0 + eps * rng.uniform(-1.0, 1.0, y.size)))[i] - speed
               for _ in range(SAMPLES)]
    return {"cells": cells, "status": traj.status.value, "dx_plus_dt": float(speed),
            "noise": float(np.std(changes)), "relative_noise": float(np.std(changes) / abs(speed))}


def main() -> int:
    rng = np.random.default_rng(20191)
    rows = [front_speed_noise(n, rng) for n in CELLS]
    with open(HERE / "roundoff_noise.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"{'cells':>6} {'status':<8} {'dx+/dt':>12} {'noise':>10} {'relative':>10} {'growth':>7}")
    for k, r in enumerate(rows):
        growth = "" if k == 0 else f"{np.log2(r['noise'] / rows[k - 1]['noise']):7.2f}"
        print(f"{r['cells']:>6} {r['status']:<8} {r['dx_plus_dt']:>12.6g} {r['noise']:>10.2e} "
              f"{r['relative_noise']:>10.2e} {growth}")
    print("growth: log2 of the noise ratio per doubling of the cells (the power of n)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
