"""One call from a system to its trajectory: the controller with the run's own observers."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bendoframe.interfaces import System
from bendoframe.interfaces.observer import Observer
from bendoframe.solver.blas_threads import one_blas_thread
from bendoframe.solver.controller import Controller, Outcome
from bendoframe.solver.observers import (
    PathRecorder,
    ProfileKeeper,
    StepLimit,
    VolumeGuard,
    WallClock,
)
from bendoframe.solver.profile_record import ProfileRecord
from bendoframe.solver.record import Recorder, Trajectory
from bendoframe.solver.resolution_control import ResolutionControl
from bendoframe.solver.settings import RunSettings


def integrate(system: System, settings: RunSettings, observers: Sequence[Observer] = (),
              resolution: ResolutionControl | None = None) -> Trajectory:
    """Integrate ``system`` from t = 0 until an event fires, ``t_end``, a limit or a failure.

    The run's own observers record the path and the kept wall profiles and guard the volume
    (:mod:`~bendoframe.solver.observers`); ``observers`` (a scene's observer plugins, progress
    bars, watchdogs) see every step after them, and the limits last. With ``resolution`` a
    resolvable system's spatial error is estimated at every step, and its resolution chosen
    by it if the control adapts (:mod:`~bendoframe.solver.resolution_control`).
    """
    kept = RunKeeping(system, settings)
    with one_blas_thread():
        outcome = Controller(system, settings, observers=kept.own + list(observers), limits=kept.limits,
                             resolution=resolution).run()
    return kept.trajectory(system, outcome)


class RunKeeping:
    """What a run keeps and guards on its own: the path, the wall profiles, the volume guard
    and the limits, as observers; and the trajectory made from them when the run ends."""

    def __init__(self, system: System, settings: RunSettings) -> None:
        self.recorder = Recorder(drops=len(system.model.drops))
        self.profiles = ProfileRecord(settings.profiles, np.asarray(settings.profile_x, dtype=float), settings.t_end)
        self.own: list[Observer] = []
        if settings.max_volume_drift is not None and system.conserves_volume:
            self.own.append(VolumeGuard(settings.max_volume_drift))
        self.own += [ProfileKeeper(self.profiles), PathRecorder(self.recorder)]
        self.limits: list[Observer] = []
        if settings.max_steps is not None:
            self.limits.append(StepLimit(settings.max_steps))
        if settings.max_wall_s is not None:
            self.limits.append(WallClock(settings.max_wall_s))

    def trajectory(self, system: System, outcome: Outcome) -> Trajectory:
        """The run's arrays and how it ended (``system``: the one it started in)."""
        recorder, profiles = self.recorder, self.profiles
        profiles.finish(outcome.system, recorder.columns["t"][-1], outcome.y_final)
        arrays = recorder.arrays(np.array(profiles.t), profiles.x,
                                 np.array(profiles.h).reshape(len(profiles.t), profiles.x.size),
                                 np.asarray(system.model.geometry.h0(profiles.x), dtype=float))
        return Trajectory(
            **{name: getattr(arrays, name) for name in arrays.names()},
            status=outcome.status, message=outcome.message, stats={"steps": recorder.steps, **outcome.stats},
            wall_s=outcome.wall_s, state_changes=outcome.state_changes, y_final=outcome.y_final,
            transitions=outcome.transitions,
        )
