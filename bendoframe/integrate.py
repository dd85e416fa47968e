"""The time loop: scipy's stiff solvers stepped in our own loop, with terminal events.

One solver object runs the whole interval, so its step-size and order history is never
thrown away; after each accepted step the events are checked on the step's dense output
and profiles are interpolated at the requested times.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import BDF, LSODA, Radau

from .events import Event, first_crossing, standard_events
from .interfaces import SemiDiscreteSystem
from .jacobian import GroupedJacobian
from .status import Status

METHODS = {"BDF": BDF, "Radau": Radau, "LSODA": LSODA}


@dataclass
class Trajectory:
    """What a run computed, step by step, however it ended."""

    status: Status = Status.T_END
    message: str = ""
    t: list[float] = field(default_factory=list)
    x_minus: list[float] = field(default_factory=list)
    x_plus: list[float] = field(default_factory=list)
    dx_plus: list[float] = field(default_factory=list)
    volume: list[float] = field(default_factory=list)
    min_gap: list[float] = field(default_factory=list)
    min_gap_x: list[float] = field(default_factory=list)
    profile_t: list[float] = field(default_factory=list)
    profile_h: list[np.ndarray] = field(default_factory=list)
    y_final: np.ndarray | None = None
    stats: dict[str, int] = field(default_factory=dict)
    wall_s: float = 0.0


def _record(traj: Trajectory, system: SemiDiscreteSystem, t: float, y: np.ndarray) -> None:
    xm, xp = system.menisci(y)
    gap, where = system.min_gap(y)
    traj.t.append(float(t))
    traj.x_minus.append(xm)
    traj.x_plus.append(xp)
    traj.dx_plus.append(float(np.real(system.rhs(t, y)[system.menisci_index[1]])))
    traj.volume.append(system.volume(y))
    traj.min_gap.append(gap)
    traj.min_gap_x.append(where)


def integrate(
    system: SemiDiscreteSystem,
    *,
    t_end: float,
    method: str = "BDF",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    touch_gap: float = 1e-3,
    profile_times: Sequence[float] = (),
    profile_x: np.ndarray | None = None,
    extra_events: Sequence[Event] = (),
    on_step: Callable[[float], None] | None = None,
) -> Trajectory:
    """Integrate ``system`` from t = 0 until an event fires, ``t_end``, or a failure.

    Parameters
    ----------
    method
        ``BDF`` or ``Radau`` (scipy's stiff solvers; ``LSODA`` is accepted for comparison).
    touch_gap
        ``walls_touch`` fires when the smallest half-gap on 0 <= x <= 1 falls to this.
    profile_times, profile_x
        Record h(profile_x) at these times (interpolated on the dense output).
    on_step
        Called with the time after every accepted step (progress bars).
    """
    traj = Trajectory()
    start = time.perf_counter()
    events = standard_events(system, touch_gap) + list(extra_events)
    wanted = sorted(t for t in profile_times if 0.0 <= t <= t_end)
    jac = None if system.has_jacobian else GroupedJacobian(system.rhs, system.jac_sparsity, system.complex_step)
    options = {"jac": system.jacobian if system.has_jacobian else jac}
    if method == "LSODA":
        options = {}
    solver = METHODS[method](system.rhs, 0.0, system.y0, t_end, rtol=rtol, atol=atol, **options)
    _record(traj, system, 0.0, system.y0)
    while wanted and wanted[0] <= 0.0:
        traj.profile_t.append(wanted.pop(0))
        traj.profile_h.append(system.profile(system.y0, profile_x))
    y = system.y0
    while True:
        t_old = solver.t
        try:
            message = solver.step()
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            traj.status, traj.message = Status.FAILED, f"{type(exc).__name__} at t={t_old:.6g}: {exc}"
            break
        if solver.status == "failed":
            traj.status, traj.message = Status.FAILED, f"{message} (t={solver.t:.6g})"
            break
        if not np.all(np.isfinite(solver.y)):
            traj.status, traj.message = Status.FAILED, f"the state became non-finite at t={solver.t:.6g}"
            break
        dense = solver.dense_output()
        hit = first_crossing(events, dense, t_old, solver.t, solver.y)
        t_stop = hit[1] if hit else solver.t
        while wanted and wanted[0] <= t_stop:
            t_p = wanted.pop(0)
            traj.profile_t.append(t_p)
            traj.profile_h.append(system.profile(dense(t_p), profile_x))
        y = dense(t_stop) if hit else solver.y
        _record(traj, system, t_stop, y)
        if on_step is not None:
            on_step(t_stop)
        if hit:
            traj.status = hit[0].status
            break
        if solver.status == "finished":
            traj.status = Status.T_END
            break
    traj.y_final = np.asarray(y)
    traj.stats = {
        "steps": len(traj.t) - 1,
        "rhs_evaluations": solver.nfev,
        "jacobian_evaluations": solver.njev,
        "lu_decompositions": solver.nlu,
        "rhs_evaluations_in_jacobians": (jac.evaluations * len(jac.groups)) if jac else 0,
    }
    traj.wall_s = time.perf_counter() - start
    return traj
