"""Where a run stops being right as the drop shortens: the measurement behind the smallest
drop a scene may give (``POSITION_MARGIN`` in bendoframe/interfaces/discretiser.py).

    python tests/benchmarks/smallest_drop.py

The reference channel (nu = 5, clamped-free, parallel) from x_+(0) = 0.7 and 0.2, run to
t = 200 past the volume check (the system is built and integrated directly), at the
default tolerances of spectral-pressure (rtol 1e-5, atol 1e-8) and at rtol 1e-8, atol 1e-11.
For a short drop x_+ advances like V_hat (the small-drop law, dx_+/dt = |nu| V x_+^2 / 6),
so the displacement over V_hat tends to a limit; the table gives it at both tolerances, the
relative difference, and V_hat in units of atol + rtol (the error a step allows a meniscus).
A run that ends ``equilibrium`` within its first steps has not measured the motion: the
mean-speed secant of a drop starting from flat walls is below ``run.equilibrium_speed`` over
the first tiny step (seen at the tight tolerances, whose first step is short).
"""

from __future__ import annotations

from dataclasses import replace

import bendoframe as bf
from bendoframe.scenes.runner import build_system, resolution_control, run_settings
from bendoframe.solver.integrate import integrate

VOLUMES = (1e-2, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6, 1e-7)
LOOSE, TIGHT = (1e-5, 1e-8), (1e-8, 1e-11)


def displacement(volume: float, x_plus: float, rtol: float, atol: float) -> tuple[str, float]:
    """The run's status and (x_+(end) - x_+(0)) / V_hat."""
    scene = bf.validate({"drop": {"volume": x_plus / 2, "x_plus": x_plus}, "physics": {"bendability": 5.0},
                         "run": {"t_end": 200.0, "profiles": 0, "max_wall_s": 120.0}})
    model = bf.build_model(scene)
    model = replace(model, volume=volume)  # past the scene's check: the point is to find where it belongs
    system = build_system(scene, model)
    traj = integrate(system, replace(run_settings(scene), rtol=rtol, atol=atol),
                     resolution=resolution_control(scene, system))
    return traj.status.value, (traj.x_plus[-1] - x_plus) / volume


def main() -> None:
    print(f"{'x_+(0)':>6} {'V_hat':>7} {'V/(atol+rtol)':>13} {'default':>12} {'dx/V':>9} "
          f"{'tight':>12} {'dx/V':>11} {'rel diff':>9}")
    for x_plus in (0.7, 0.2):
        for volume in VOLUMES:
            status, loose = displacement(volume, x_plus, *LOOSE)
            tight_status, tight = displacement(volume, x_plus, *TIGHT)
            diff = abs(loose - tight) / abs(tight) if tight else float("inf")
            print(f"{x_plus:>6} {volume:>7.0e} {volume / sum(LOOSE):>13.3g} {status:>12} {loose:>9.6g} "
                  f"{tight_status:>12} {tight:>11.6g} {diff:>9.1e}", flush=True)


if __name__ == "__main__":
    main()
