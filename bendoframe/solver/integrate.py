"""One call from a system to its trajectory: the controller with the standard observers."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from bendoframe.interfaces import SemiDiscreteSystem
from bendoframe.interfaces.events import Event
from bendoframe.solver.controller import Controller, Settings
from bendoframe.solver.observers import (
    PathRecorder,
    ProfileKeeper,
    Progress,
    StepLimit,
    VolumeGuard,
    WallClock,
)
from bendoframe.solver.profile_record import ProfileRecord
from bendoframe.solver.record import Recorder, Trajectory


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
    max_wall_s: float | None = None,
) -> Trajectory:
    """Integrate ``system`` from t = 0 until an event fires, ``t_end``, a limit or a failure.

    Parameters
    ----------
    method
        ``BDF`` or ``Radau``: which the system's form allows (:mod:`~bendoframe.solver.steppers`).
    touch_gap
        ``walls_touch`` fires when the smallest half-gap on 0 <= x <= 1 falls to this.
    profiles
        Keeps wall profiles spread evenly over the run, from the accepted states
        (:mod:`~bendoframe.solver.profile_record`); finished when the run ends.
    on_step, on_front
        Called with the time (and x_+) after every accepted step (watchdogs, progress bars).
    max_steps, max_wall_s
        End with ``failed`` after this many accepted steps, or this many seconds (``None``: no
        limit), so a run whose steps collapse under round-off ends with a status.
    max_volume_drift
        For a system that conserves volume exactly (``system.conserves_volume``), end with
        ``failed`` once the relative drift exceeds this (``None``: no check).
    """
    recorder = Recorder(system)
    profiles = profiles or ProfileRecord(system, 0, np.empty(0), t_end)
    observers: list = []
    if max_volume_drift is not None and system.conserves_volume:
        observers.append(VolumeGuard(system, max_volume_drift))
    observers += [ProfileKeeper(profiles), PathRecorder(recorder)]
    if on_step is not None:
        observers.append(Progress(lambda t, y: on_step(t)))
    if on_front is not None:
        observers.append(Progress(lambda t, y: on_front(t, system.menisci(y)[1])))
    limits = []
    if max_steps is not None:
        limits.append(StepLimit(max_steps))
    if max_wall_s is not None:
        limits.append(WallClock(max_wall_s))
    settings = Settings(t_end=t_end, method=method, rtol=rtol, atol=atol, touch_gap=touch_gap)
    outcome = Controller(system, settings, observers=observers, limits=limits, extra_events=extra_events).run()
    profiles.finish(recorder.columns["t"][-1], outcome.y_final)
    arrays = recorder.arrays(np.array(profiles.t), profiles.x,
                             np.array(profiles.h).reshape(len(profiles.t), profiles.x.size))
    return Trajectory(
        **{name: getattr(arrays, name) for name in arrays.names()},
        status=outcome.status, message=outcome.message, stats={"steps": recorder.steps, **outcome.stats},
        wall_s=outcome.wall_s, state_changes=outcome.state_changes, y_final=outcome.y_final,
    )
