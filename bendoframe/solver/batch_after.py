"""What follows an accepted step of a group of cases, in the controller's order
(:meth:`~bendoframe.solver.controller.Controller._advance`): the review of the spatial error
(a step taken again at a finer resolution), the terminal events, the volume guard, the
observers and the path, the end of a run, the limits, and the next step's resolution or
tolerances. The values every case needs (estimates, gaps, speeds, volumes) are evaluated
for the group at once; an event that fired is located case by case on its step's
interpolant, as in a run alone.
"""

from __future__ import annotations

import math

import numpy as np

from bendoframe.interfaces import Status
from bendoframe.interfaces.observer import Step, Stop
from bendoframe.solver.controller import terminal_stop
from bendoframe.solver.events import first_crossing
from bendoframe.solver.final_state import implausible
from bendoframe.solver.gap_tolerance import gap_factor
from bendoframe.solver.resolution_control import Review


def after_step(batch, group, t_old: np.ndarray, y_old: np.ndarray, leaving: np.ndarray) -> list:
    """Carry out what follows the step of every case of ``group`` not ``leaving`` (a mask the
    cases that end or move are added to); the moves to other groups, ``(case, t, y, step)``."""
    from bendoframe.solver.batch_integrate import spatial_error

    rows, cases, systems = group.rows, group.cases, group.systems
    first = group.engine.system
    moves_out: list = []
    live = np.flatnonzero(~leaving)
    finite = np.all(np.isfinite(rows.y[live]), axis=1)
    for b in live[~finite]:
        _end(cases[b], rows.y[b], Stop(Status.FAILED, f"the state became non-finite at t={rows.t[b]:.6g}"), leaving, b)
    live = live[finite]
    reviews = _reviews(first, rows, cases, systems, live, t_old, spatial_error)
    for b in live:
        review = reviews[b]
        if review is not None and review.redo:
            moves_out.append(_resolve(cases[b], systems[b], float(t_old[b]), y_old[b], review, rows.h[b], leaving, b))
    live = live[~leaving[live]]
    if not live.size:
        return moves_out
    t, y = rows.t[live], rows.y[live]
    sub = [systems[b] for b in live]
    gaps, where = first.cases_min_gaps(sub, y)
    speeds = first.cases_speeds(sub, t, y)
    volumes = first.cases_volumes(sub, y)
    deflection = gaps - np.asarray(first.model.geometry.h0(where), dtype=float)
    menisci = np.array([s.menisci(yk) for s, yk in zip(sub, y)])
    touch = np.array([cases[b].settings.touch_gap for b in live])
    # the events' values at the step's end (their thresholds); the rest watch is per case
    reached = (menisci[:, 1] >= 1.0) | (menisci[:, 0] <= 0.0) | (gaps <= touch)
    follow = []
    for k, b in enumerate(live):
        case, system = cases[b], systems[b]
        review = reviews[b]
        error = None if review is None else review.error
        fired = bool(reached[k])
        if case.rest is not None:
            positions = menisci[k] if case.one_drop else system.drop_menisci(y[k]).ravel()
            fired |= case.rest(float(t[k]), positions) <= 0.0
        # an effect's own events (evaporated), each on this case's state
        fired |= any(event.g(float(t[k]), y[k]) <= 0.0 for event in system.extra_events())
        if fired or case.moves or (case.guard is not None and case.guard.initial is None):
            state, t_stop, done = _carefully(case, system, rows, group.engine.dense(rows, b), b, float(t_old[b]),
                                             float(t[k]), y[k], fired, error, leaving, moves_out)
            if done:
                continue
        else:  # nothing fired, nothing watches: the path's values are the group's
            t_stop, state = float(t[k]), y[k]
            stop = _guarded(case, system, state, None, t_old[b], t_stop, float(volumes[k]))
            if stop is not None:
                _end(case, state, stop, leaving, b)
                continue
            resolution = math.nan if system.resolution is None else float(system.resolution)
            rates, gap_error = (math.nan, math.nan) if error is None else (float(error.rates), float(error.gap))
            case.kept.recorder.row(system, (t_stop, float(menisci[k, 0]), float(menisci[k, 1]), float(speeds[k, 0]),
                                            float(speeds[k, 1]), float(volumes[k]), float(gaps[k]), float(where[k]),
                                            float(deflection[k]), resolution, rates, gap_error), state)
            if case.observers:  # the wall profiles' keeper, a scene's observers, watchdogs
                stop = _observed(case.observers, Step(float(t_old[b]), t_stop, state, group.engine.dense(rows, b), system,
                                                      error=error))
                if stop is not None:
                    _end(case, state, stop, leaving, b)
                    continue
        if rows.t[b] >= rows.t_bound[b]:
            _end(case, state, Stop(Status.T_END), leaving, b)
            continue
        stop = _observed(case.kept.limits, Step(float(t_old[b]), t_stop, state, None, system))
        if stop is not None:
            _end(case, state, stop, leaving, b)
        elif review is not None and review.resolution is not None:
            moves_out.append(_resolve(case, system, t_stop, state, review, rows.h[b], leaving, b))
        elif case.settings.follow_gap:
            follow.append(k)
    _retune(group, cases, live[follow], gaps[follow])
    return moves_out


def _carefully(case, system, rows, dense, b: int, t_old: float, t: float, y: np.ndarray, fired: bool, error,
               leaving, moves_out) -> tuple[np.ndarray, float, bool]:
    """The step of a case that an event may end, a transition change, or observers watch, as
    the controller takes it, on its step's interpolant ``dense``: ``(the state, its time,
    whether the case is done with here)``."""
    from bendoframe.solver.batch_integrate import project

    hit = first_crossing(case.events(), dense, t_old, t, y) if fired else None
    t_stop = hit[1] if hit else t
    state = project(system, t, dense(t_stop), float(rows.volume[b])) if hit else y
    if case.moves:
        move = _transition(case, system, case.moves, dense, t_old, t_stop, state, t, float(rows.volume[b]))
        if move is not None:
            leaving[b] = True
            if move[0] is not None:
                moves_out.append(move)
            return state, t_stop, True
    stop = _guarded(case, system, state, dense, t_old, t_stop, None)
    if stop is not None:  # the guard, before the recorder, keeps the step out of the path
        _end(case, state, stop, leaving, b)
        return state, t_stop, True
    case.kept.recorder.state(system, t_stop, state, error)
    stop = _observed(case.observers, Step(t_old, t_stop, state, dense, system, error=error))
    if stop is not None:
        _end(case, state, stop, leaving, b)
        return state, t_stop, True
    if hit:
        _end(case, state, terminal_stop(system, case.settings, hit[0], t_stop, state), leaving, b)
        return state, t_stop, True
    return state, t_stop, False


def _retune(group, cases, rows_of: np.ndarray, gaps: np.ndarray) -> None:
    """The tolerances of the cases at ``rows_of`` for the gaps they close to (:mod:`~bendoframe.solver.gap_tolerance`)."""
    if not rows_of.size:
        return
    rows = group.rows
    base = np.array([(cases[b].settings.rtol, cases[b].settings.atol) for b in rows_of])
    factor = gap_factor(gaps)
    rows.rtol[rows_of], rows.atol[rows_of] = base[:, 0] * factor, base[:, 1] * factor
    rows.newton_tol[rows_of] = group.engine.newton_tolerance(rows.rtol[rows_of])


def _transition(case, system, moves, dense, t_from: float, t_to: float, y_to: np.ndarray, t_step: float,
                volume: float):
    """The first of ``moves`` in (t_from, t_to], carried out as
    :meth:`~bendoframe.solver.controller.Controller._transition_until` does: ``None`` if none
    fired; ``(None, ...)`` if the run ended there; else the move to the new system's group
    (with a step of its own choosing: the strip re-balances)."""
    from bendoframe.solver.batch_integrate import project

    found = first_crossing(moves, dense, t_from, t_to, y_to)
    if found is None:
        return None
    move, t = found
    y = project(system, t_step, dense(t), volume)
    case.kept.recorder.state(system, t, y)  # the path's recorder comes before the other observers
    stop = _observed(case.observers, Step(t_from, t, y, dense, system, restart=True))
    if stop is not None:
        case.y = y
        case.end(stop)
        return (None,)
    reason = implausible(system, y, None, case.settings.touch_gap)
    if reason is not None:  # a drop merging or leaving from a state no drop can have
        case.y = y
        case.end(Stop(Status.FAILED, f"{move.kind} at t={t:.6g}, but {reason}"))
        return (None,)
    new, carried, record = move.make(t, y)
    if new is None:
        case.y = y
        case.transitions.append({"t": float(t), "kind": move.kind, **record})
        case.end(Stop(move.status, record.get("message", "")))
        return (None,)
    for observer in case.observers:
        observer.changing()
    if case.guard is not None:
        case.guard.changing()
    case.transitions.append({"t": float(t), "kind": move.kind, **record})
    case.system, case.y = new, carried
    if case.resolution is not None:
        case.resolution.settle()
    if case.rest is not None:
        case.rest.restart(t, new.drop_menisci(carried).ravel())
    return case, t, carried, np.nan


def _reviews(first, rows, cases, systems, live, t_old, spatial_error) -> dict:
    """Each case's review of its step (``None`` without a resolution control); the estimates
    of the cases past their layer made together."""
    reviews: dict = {b: None for b in live}
    estimated = []
    for b in live:
        control = cases[b].resolution
        if control is not None:
            if control.settling():
                reviews[b] = Review(None)
            else:
                estimated.append(b)
    if estimated:
        est = np.array(estimated)
        rates, gap, decay, made = first.cases_spatial_errors([systems[b] for b in est], rows.t[est], rows.y[est])
        for k, b in enumerate(est):
            error = spatial_error(float(rates[k]), float(gap[k]), float(decay[k]), bool(made[k]))
            reviews[b] = cases[b].resolution.judge(systems[b], float(t_old[b]), error)
    return reviews


def _guarded(case, system, state, dense, t_old: float, t: float, volume: float | None) -> Stop | None:
    """The volume guard (:class:`~bendoframe.solver.observers.VolumeGuard`) on the case's step,
    with the volume the group evaluated where it is given."""
    guard = case.guard
    if guard is None or not system.conserves_volume:
        return None
    if guard.initial is None:
        guard.initial = system.volume(dense(t_old))
    return guard.drifted(system.volume(state) if volume is None else volume, t)


def _observed(observers, step: Step) -> Stop | None:
    for observer in observers:
        stop = observer.accepted(step)
        if stop is not None:
            return stop
    return None


def _end(case, y, stop: Stop, leaving: np.ndarray, b: int) -> None:
    case.y = y
    case.end(stop)
    leaving[b] = True


def _resolve(case, system, t: float, y: np.ndarray, review: Review, step: float, leaving, b: int):
    """The case goes on at the resolution ``review`` chose, from ``(t, y)``, with its step."""
    new, carried = system.at_resolution(t, y, review.resolution)
    new.labels = tuple(system.labels)
    for observer in case.observers:
        observer.changing()
    if case.guard is not None:
        case.guard.changing()
    case.transitions.append({"t": float(t), "kind": "resolution", "from": system.resolution,
                             "to": review.resolution, "redo": review.redo})
    case.system, case.y = new, carried
    leaving[b] = True
    return case, t, carried, float(step)
