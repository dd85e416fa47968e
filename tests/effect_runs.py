"""Small runs shared by the effect and hysteresis tests (25 cells, rtol 1e-5: ~1 s each)."""

from __future__ import annotations

import copy

import numpy as np

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings
from bendoframe.toolkit.jacobian import GroupedJacobian

#: The paper's reference drop (nu = 5, V = 0.3, x_+(0) = 0.7), coarse and quick.
REFERENCE = {
    "drop": {"volume": 0.3, "x_plus": 0.7},
    "physics": {"bendability": 5.0},
    # zero flux at the meniscus faces: the volume changes only by the effects' budget
    "numerics": {"discretiser": {"name": "finite-volume", "cells": 25, "boundary_flux": "conservative"},
                 "rtol": 1e-5, "atol": 1e-9},
}


def scene(
    physics: dict | None = None,
    drop: dict | None = None,
    numerics: dict | None = None,
    run: dict | None = None,
) -> bf.Scene:
    """The reference scene with some sections updated."""
    data = copy.deepcopy(REFERENCE)
    for key, extra in (("physics", physics), ("drop", drop), ("numerics", numerics), ("run", run)):
        if extra:
            data.setdefault(key, {}).update(extra)
    return bf.validate(data)


def run(**sections) -> bf.Result:
    """Run the reference scene with some sections updated."""
    return bf.run_scene(scene(**sections))


def trajectory_with_grouped_jacobian(sc: bf.Scene, with_system: bool = False):
    """Integrate ``sc`` with the complex-step grouped Jacobian, whatever the system prefers.

    A model with effects or a pinning law is integrated with this Jacobian; the paper's
    model may use an analytic one, which changes the Newton iterates at the level of the
    Newton tolerance. Comparing both with the same Jacobian isolates the effect's terms.
    """
    plugins = default_plugins()
    model = bf.build_model(sc)
    num = sc.numerics
    system = plugins["discretiser"].create(num.discretiser.name, num.discretiser.params).build(model)
    if hasattr(system, "_jacobian"):
        system._jacobian = GroupedJacobian(system.rhs, system.jac_sparsity, complex_step=True)
    traj = integrate(system, RunSettings(t_end=sc.run.t_end, method=num.method, rtol=num.rtol, atol=num.atol))
    return (system, traj) if with_system else traj


def speed(t: np.ndarray, x: np.ndarray) -> float:
    """The least-squares slope dx/dt of a path that should be straight."""
    return float(np.polyfit(t, x, 1)[0])
