"""The time loop: scipy's stiff solvers stepped in our own loop, with terminal events.

One solver object runs the whole interval, so its step-size and order history is never
thrown away; after each accepted step the events are checked on the step's dense output
and wall profiles are kept evenly spaced over the run (:mod:`.profile_record`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import LSODA, Radau

from .dae_bdf import BalanceBDF
from .events import Event, first_crossing, standard_events
from .fresh_bdf import NEWTON_MAXITER, FreshJacobianBDF
from .interfaces import SemiDiscreteSystem
from .interfaces.conservative import ConservativeSystem
from .jacobian import GroupedJacobian
from .profile_record import ProfileRecord
from .status import Status
from .switching import ChatteringError, Switching

METHODS = {"BDF": FreshJacobianBDF, "Radau": Radau, "LSODA": LSODA}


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
    y_final: np.ndarray | None = None
    state_changes: list[dict] = field(default_factory=list)
    stats: dict[str, int] = field(default_factory=dict)
    wall_s: float = 0.0


def _record(traj: Trajectory, system: SemiDiscreteSystem, t: float, y: np.ndarray) -> None:
    xm, xp = system.menisci(y)
    gap, where = system.min_gap(y)
    traj.t.append(float(t))
    traj.x_minus.append(xm)
    traj.x_plus.append(xp)
    traj.dx_plus.append(float(np.real(system.meniscus_speeds(t, y)[1])))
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
    profiles: ProfileRecord | None = None,
    extra_events: Sequence[Event] = (),
    on_step: Callable[[float], None] | None = None,
    on_front: Callable[[float, float], None] | None = None,
    max_steps: int | None = None,
    max_volume_drift: float | None = None,
) -> Trajectory:
    """Integrate ``system`` from t = 0 until an event fires, ``t_end``, or a failure.

    Parameters
    ----------
    method
        ``BDF`` (scipy's NDF formulas with a Jacobian refreshed within every step,
        :class:`~bendoframe.fresh_bdf.FreshJacobianBDF`) or ``Radau`` (scipy's);
        ``LSODA`` is accepted for comparison.
    touch_gap
        ``walls_touch`` fires when the smallest half-gap on 0 <= x <= 1 falls to this.
    profiles
        Keeps wall profiles spread evenly over the run, from the accepted states
        (:mod:`bendoframe.profile_record`); finished when the run ends.
    on_step
        Called with the time after every accepted step (watchdogs).
    on_front
        Called with the time and x_+ after every accepted step (progress bars).
    max_steps
        End with ``failed`` after this many accepted steps (``None``: no limit), so a run
        whose steps collapse under round-off ends with a status instead of grinding on.
    max_volume_drift
        For a system that conserves volume exactly (``system.conserves_volume``), end with
        ``failed`` once the relative drift exceeds this: the drift is then round-off in the
        Newton solves, and the path past it cannot be trusted (``None``: no check).
    """
    traj = Trajectory()
    start = time.perf_counter()
    events = standard_events(system, touch_gap) + list(extra_events) + system.extra_events()
    # State changes (issue 7): None unless the system has switches (a pinning wetting law).
    switching = Switching(system) if system.switches() else None
    retired = []  # solvers replaced at a state change, for the statistics
    if isinstance(system, ConservativeSystem):  # a DAE in balance form: its own BDF
        if method != "BDF":
            raise ValueError(f"numerics.method: a system in balance form is advanced by BDF only, not {method!r}")
        jac = None
        solver = BalanceBDF(system, 0.0, system.y0, t_end, rtol=rtol, atol=atol)
    else:
        jac = None if system.has_jacobian else GroupedJacobian(system.rhs, system.jac_sparsity, system.complex_step)
        options = {"jac": system.jacobian if system.has_jacobian else jac}
        if method == "BDF":  # full Newton with an analytic Jacobian; J at the predictor otherwise
            options["refreshes"] = NEWTON_MAXITER if system.has_jacobian else 0
        if method == "LSODA":
            options = {}
        solver = METHODS[method](system.rhs, 0.0, system.y0, t_end, rtol=rtol, atol=atol, **options)
    _record(traj, system, 0.0, system.y0)
    profiles = profiles or ProfileRecord(system, 0, np.empty(0), t_end)
    profiles.step(0.0, system.y0)
    y = system.y0
    while True:
        t_old = solver.t
        try:
            message = solver.step()
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            traj.status, traj.message = Status.FAILED, f"{type(exc).__name__} at t={t_old:.6g}: {exc}"
            break
        except RuntimeError as exc:  # scipy's sparse LU: "Factor is exactly singular"
            if isinstance(exc, (NotImplementedError, RecursionError)):  # bugs, not numerics
                raise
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
        if switching is not None:  # -- state changes: the run goes on past them --------
            t_from, restart = t_old, False
            try:
                while not restart and (found := switching.first(dense, t_from, t_stop)) is not None:
                    t_from = found[1]
                    profiles.flush()  # a profile may depend on the modes about to change
                    restart = switching.apply(*found)
            except ChatteringError as exc:
                traj.status, traj.message = Status.FAILED, str(exc)
                break
            if restart:
                y = dense(t_from)
                if isinstance(solver, BalanceBDF):  # the interpolant keeps volume only to its error
                    y = solver.project(y)
                _record(traj, system, t_from, y)
                profiles.step(t_from, y)
                retired.append(solver)
                if isinstance(system, ConservativeSystem):  # the modes change which rows are algebraic
                    solver = BalanceBDF(system, t_from, y, t_end, rtol=rtol, atol=atol)
                else:
                    solver = METHODS[method](system.rhs, t_from, y, t_end, rtol=rtol, atol=atol, **options)
                events = standard_events(system, touch_gap) + list(extra_events) + system.extra_events()
                continue
        y_new = dense(t_stop) if hit else solver.y
        if hit and isinstance(solver, BalanceBDF):  # the interpolant keeps volume only to its error
            y_new = solver.project(y_new)
        if max_volume_drift is not None and system.conserves_volume:
            drift = abs(system.volume(y_new) / traj.volume[0] - 1.0)
            if drift > max_volume_drift:  # the path kept (profiles too) is the trusted one
                traj.status = Status.FAILED
                traj.message = (f"volume would drift by {drift:.2g} at t={t_stop:.6g}, beyond "
                                f"numerics.max_volume_drift = {max_volume_drift:g}: round-off in the solves")
                break
        y = y_new
        _record(traj, system, t_stop, y)
        profiles.step(t_stop, y)
        if on_step is not None:
            on_step(t_stop)
        if on_front is not None:
            on_front(t_stop, traj.x_plus[-1])
        if hit:
            traj.status = hit[0].status
            break
        if solver.status == "finished":
            traj.status = Status.T_END
            break
        if max_steps is not None and len(traj.t) - 1 >= max_steps:
            traj.status = Status.FAILED
            traj.message = f"gave up after {max_steps} steps at t={t_stop:.6g} (numerics.max_steps)"
            break
    traj.y_final = np.asarray(y)
    profiles.finish(traj.t[-1], traj.y_final)
    solvers = retired + [solver]
    if switching is not None:
        initial = getattr(system, "initial_modes", {})
        traj.state_changes = [{"t": 0.0, "side": side.value, "before": None, "after": mode.value}
                              for side, mode in initial.items()]
        traj.state_changes += [change.as_dict() for change in switching.changes]
    traj.stats = {
        "steps": len(traj.t) - 1,
        "rhs_evaluations": sum(s.nfev for s in solvers),
        "jacobian_evaluations": sum(s.njev for s in solvers),
        "lu_decompositions": sum(s.nlu for s in solvers),
        "rhs_evaluations_in_jacobians": (jac.evaluations * len(jac.groups)) if jac else 0,
    }
    traj.wall_s = time.perf_counter() - start
    return traj
