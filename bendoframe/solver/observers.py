"""The run's own observers: the path, the wall profiles, progress, the volume guard and the
limits. Each implements :class:`~bendoframe.interfaces.observer.Observer`, the interface a
scene's observer plugins implement too; they run in the order given, so a guard placed
before the recorder keeps a step it rejects out of the path."""

from __future__ import annotations

import time
from collections.abc import Callable

from bendoframe.interfaces import Status
from bendoframe.interfaces.observer import Observer, Step, Stop
from bendoframe.solver.profile_record import ProfileRecord
from bendoframe.solver.record import Recorder


class PathRecorder(Observer):
    """Keeps the path: every recorded state (:class:`~bendoframe.solver.record.Recorder`)."""

    name = "path"

    def __init__(self, recorder: Recorder) -> None:
        super().__init__()
        self.recorder = recorder

    def started(self, step: Step) -> None:
        self.recorder.state(step.system, step.t, step.y)

    def accepted(self, step: Step) -> None:
        self.recorder.state(step.system, step.t, step.y, step.error)

    def value(self) -> None:
        return None  # the path is the result's arrays


class ProfileKeeper(Observer):
    """Offers every recorded state to a :class:`~bendoframe.solver.profile_record.ProfileRecord`,
    which keeps profiles spread evenly over the run (its end is not known in advance)."""

    name = "profiles"

    def __init__(self, record: ProfileRecord) -> None:
        super().__init__()
        self.record = record

    def started(self, step: Step) -> None:
        self.record.step(step.system, step.t, step.y)

    def changing(self) -> None:
        self.record.flush()  # a profile depends on the modes, or the system, about to change

    def accepted(self, step: Step) -> None:
        self.record.span(step.system, step.t_old, step.t, step.y, step.dense)

    def value(self) -> None:
        return None  # the profiles are the result's arrays


class VolumeGuard(Observer):
    """For a system that keeps the volume exactly, ends the run ``failed`` once its relative
    drift exceeds ``limit``: the drift is then round-off in the solves, and the path past it
    cannot be trusted (the step is kept out of the path).

    The drift is measured from the liquid the system starts with. When the run goes on in
    another system the measure starts again from the new system's start: a drop of a train
    that leaves the channel takes its liquid with it, and the drops that stay are put back on
    their own volumes there.
    """

    name = "volume-guard"

    def __init__(self, limit: float) -> None:
        super().__init__()
        self.limit = limit
        self.initial: float | None = 0.0

    def started(self, step: Step) -> None:
        self.initial = step.volume()

    def changing(self) -> None:
        self.initial = None  # the next step's start, in the system the run goes on in

    def accepted(self, step: Step) -> Stop | None:
        if step.restart or not step.system.conserves_volume:
            return None
        if self.initial is None:
            self.initial = step.system.volume(step.dense(step.t_old))
        return self.drifted(step.volume(), step.t)

    def drifted(self, volume: float, t: float) -> Stop | None:
        """The run's end if ``volume`` at ``t`` has drifted past the limit (else ``None``)."""
        drift = abs(volume / self.initial - 1.0)
        if drift > self.limit:
            return Stop(Status.FAILED, f"volume would drift by {drift:.2g} at t={t:.6g}, beyond "
                                       f"numerics.max_volume_drift = {self.limit:g}: round-off in the solves")
        return None

    def value(self) -> None:
        return None


class StepLimit(Observer):
    """Ends the run ``failed`` after ``limit`` recorded states, so a run whose steps collapse
    under round-off ends with a status instead of grinding on."""

    name = "step-limit"

    def __init__(self, limit: int) -> None:
        super().__init__()
        self.limit, self.count = limit, 0

    def accepted(self, step: Step) -> Stop | None:
        self.count += 1
        if not step.restart and self.count >= self.limit:
            return Stop(Status.FAILED, f"gave up after {self.limit} steps at t={step.t:.6g} (numerics.max_steps)")
        return None

    def value(self) -> None:
        return None


class WallClock(Observer):
    """Ends the run ``failed`` once it has taken ``limit`` seconds of wall time."""

    name = "wall-clock"

    def __init__(self, limit: float) -> None:
        super().__init__()
        self.limit = limit
        self.start = time.perf_counter()

    def started(self, step: Step) -> None:
        self.start = time.perf_counter()

    def accepted(self, step: Step) -> Stop | None:
        spent = time.perf_counter() - self.start
        if spent > self.limit:
            return Stop(Status.FAILED, f"gave up after {spent:.3g} s of wall time at t={step.t:.6g} (run.max_wall_s)")
        return None

    def value(self) -> None:
        return None


class Progress(Observer):
    """Calls ``report(t, x_minus, x_plus)`` after every accepted step (progress bars, watchdogs)."""

    name = "progress"

    def __init__(self, report: Callable[[float, float, float], None]) -> None:
        super().__init__()
        self.report = report

    def accepted(self, step: Step) -> None:
        if not step.restart:
            self.report(step.t, *step.menisci)

    def value(self) -> None:
        return None
