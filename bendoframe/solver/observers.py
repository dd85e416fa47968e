"""Observers: what watches a run without the stepper knowing it (as py-pde's trackers do).

After every accepted step, and at every state change, the controller hands each observer the
:class:`Step`; an observer records what it is asked to keep, or ends the run by returning a
:class:`Stop`. Observers run in the order given, so a guard placed before the recorder keeps
a step it rejects out of the path.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bendoframe.interfaces import SemiDiscreteSystem, Status
from bendoframe.solver.profile_record import ProfileRecord
from bendoframe.solver.record import Recorder
from bendoframe.solver.steppers import Dense


@dataclass(frozen=True)
class Step:
    """The run advanced from ``t_old`` to ``t`` (``y`` at ``t``, ``dense`` over the step);
    ``restart`` marks a state change, after which the stepper starts afresh."""

    t_old: float
    t: float
    y: np.ndarray
    dense: Dense
    restart: bool = False


@dataclass(frozen=True)
class Stop:
    """How and why a run ends."""

    status: Status
    message: str = ""


class Observer:
    """Watches a run; either hook may be left as it is."""

    def started(self, t: float, y: np.ndarray) -> None:
        """The run starts from ``y`` at ``t``."""

    def changing(self) -> None:
        """The system is about to change its discrete state (a meniscus mode)."""

    def accepted(self, step: Step) -> Stop | None:
        """The run has advanced by ``step``; return a :class:`Stop` to end it here."""
        return None


class PathRecorder(Observer):
    """Keeps the path: every recorded state (:class:`~bendoframe.solver.record.Recorder`)."""

    def __init__(self, recorder: Recorder) -> None:
        self.recorder = recorder

    def started(self, t: float, y: np.ndarray) -> None:
        self.recorder.state(t, y)

    def accepted(self, step: Step) -> None:
        self.recorder.state(step.t, step.y)


class ProfileKeeper(Observer):
    """Offers every recorded state to a :class:`~bendoframe.solver.profile_record.ProfileRecord`,
    which keeps profiles spread evenly over the run (its end is not known in advance)."""

    def __init__(self, record: ProfileRecord) -> None:
        self.record = record

    def started(self, t: float, y: np.ndarray) -> None:
        self.record.step(t, y)

    def changing(self) -> None:
        self.record.flush()  # a profile may depend on the modes about to change

    def accepted(self, step: Step) -> None:
        self.record.span(step.t_old, step.t, step.y, step.dense)


class VolumeGuard(Observer):
    """For a system that keeps the volume exactly, ends the run ``failed`` once its relative
    drift exceeds ``limit``: the drift is then round-off in the solves, and the path past it
    cannot be trusted (the step is kept out of the path)."""

    def __init__(self, system: SemiDiscreteSystem, limit: float) -> None:
        self.system, self.limit = system, limit
        self.initial = 0.0

    def started(self, t: float, y: np.ndarray) -> None:
        self.initial = self.system.volume(y)

    def accepted(self, step: Step) -> Stop | None:
        if step.restart:
            return None
        drift = abs(self.system.volume(step.y) / self.initial - 1.0)
        if drift > self.limit:
            return Stop(Status.FAILED, f"volume would drift by {drift:.2g} at t={step.t:.6g}, beyond "
                                       f"numerics.max_volume_drift = {self.limit:g}: round-off in the solves")
        return None


class StepLimit(Observer):
    """Ends the run ``failed`` after ``limit`` recorded states, so a run whose steps collapse
    under round-off ends with a status instead of grinding on."""

    def __init__(self, limit: int) -> None:
        self.limit, self.count = limit, 0

    def accepted(self, step: Step) -> Stop | None:
        self.count += 1
        if not step.restart and self.count >= self.limit:
            return Stop(Status.FAILED, f"gave up after {self.limit} steps at t={step.t:.6g} (numerics.max_steps)")
        return None


class WallClock(Observer):
    """Ends the run ``failed`` once it has taken ``limit`` seconds of wall time."""

    def __init__(self, limit: float) -> None:
        self.limit = limit
        self.start = time.perf_counter()

    def started(self, t: float, y: np.ndarray) -> None:
        self.start = time.perf_counter()

    def accepted(self, step: Step) -> Stop | None:
        spent = time.perf_counter() - self.start
        if spent > self.limit:
            return Stop(Status.FAILED, f"gave up after {spent:.3g} s of wall time at t={step.t:.6g} (run.max_wall_s)")
        return None


class Progress(Observer):
    """Calls ``report(t, y)`` after every accepted step (progress bars, watchdogs)."""

    def __init__(self, report: Callable[[float, np.ndarray], None]) -> None:
        self.report = report

    def accepted(self, step: Step) -> None:
        if not step.restart:
            self.report(step.t, step.y)
