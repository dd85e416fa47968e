"""Many runs advanced together: the controller of :mod:`~bendoframe.solver.controller` on a case axis.

Runs whose systems share a layout (:meth:`BalanceSystem.batch_layout`: one scheme, resolution
and plugin set, any parameter values, drops and t_end) and are advanced by one integrator
form a group; each tick every group's cases take one accepted step together (Radau IIA's
:class:`~bendoframe.solver.batch_radau.BatchRadau`, the BDF's
:class:`~bendoframe.solver.batch_bdf.BatchBDF`), and what the controller does after a
step is done for the whole group in arrays: the spatial-error estimate and its review, the
events' values at the step's end, the recorded path, the volume guard, the tolerances that
follow the gap. What is rare is done case by case as the controller does it: locating an
event that fired, ending a run, a case's own observers. A case whose review changes its
resolution leaves its group and joins the group of its new layout, carrying its step, as
the single run goes on in a new system; a finished case leaves, so no work is spent on it.
A train whose drops merge or leave goes on in the group of the system that makes, as a
run alone goes on in it. Runs that cannot share (another integrator, a system with state
changes such as a pinning law's, a layout of ``None``) are integrated one at a time by
:func:`~bendoframe.solver.integrate.integrate`.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from bendoframe.interfaces import Status, System
from bendoframe.interfaces.observer import Observer, Step, Stop
from bendoframe.interfaces.resolution import SpatialError
from bendoframe.solver.batch_bdf import BatchBDF
from bendoframe.solver.batch_radau import BatchRadau
from bendoframe.solver.blas_threads import one_blas_thread
from bendoframe.solver.controller import NUMERICAL_ERRORS, Controller, Outcome
from bendoframe.solver.events import MeanSpeedWatch, terminal_events
from bendoframe.solver.final_state import implausible
from bendoframe.solver.gap_tolerance import gap_factor
from bendoframe.solver.integrate import RunKeeping, integrate
from bendoframe.solver.observers import PathRecorder, VolumeGuard
from bendoframe.solver.record import Trajectory
from bendoframe.solver.resolution_control import ResolutionControl
from bendoframe.solver.settings import RunSettings
from bendoframe.solver.steppers import NDFStepper
from bendoframe.solver.volume_hold import held

#: A group that has held fewer cases than its integrator's ``FEWEST`` for this many ticks
#: hands them over to runs alone.
ALONE_TICKS = 2
#: numerics.method -> the integrator that advances a group of its runs
ENGINES = {"Radau": BatchRadau, "BDF": BatchBDF}

#: What :func:`integrate_batch` takes for each run: the arguments of :func:`integrate`.
PreparedRun = tuple[System, RunSettings, Sequence[Observer], ResolutionControl | None]


def integrate_batch(runs: Sequence[PreparedRun]) -> list[Trajectory]:
    """Each run's trajectory, as :func:`integrate` gives it (to the integrator's tolerance:
    the same decisions, with the arithmetic's round-off), the runs that can share a layout
    advanced together."""
    out: list[Trajectory | None] = [None] * len(runs)
    together = [k for k, run in enumerate(runs) if shares(*run[:2])]
    layouts = [(runs[k][1].method, runs[k][0].batch_layout()) for k in together]
    sizes = Counter(layouts)
    together = [k for k, key in zip(together, layouts)  # a group too small to gain runs alone
                if sizes[key] >= ENGINES[key[0]].FEWEST]
    interrupted = False  # after a Ctrl-C no other run starts: each ends interrupted at its start
    for k in sorted(set(range(len(runs))) - set(together)):
        out[k] = not_started(*runs[k][:2]) if interrupted else integrate(*runs[k])
        interrupted = out[k].status is Status.INTERRUPTED
    if together and interrupted:
        for k in together:
            out[k] = not_started(*runs[k][:2])
    elif together:
        with one_blas_thread():
            cases = [Case(*runs[k]) for k in together]
            Batch(cases).run()
        for k, case in zip(together, cases):
            out[k] = case.trajectory()
    return out


def not_started(system: System, settings: RunSettings) -> Trajectory:
    """The trajectory of a run a Ctrl-C kept from starting: its initial state, ``interrupted``."""
    kept = RunKeeping(system, settings)
    kept.recorder.state(system, 0.0, system.y0)
    return kept.trajectory(system, Outcome(status=Status.INTERRUPTED, message="interrupted before it started",
                                           y_final=np.asarray(system.y0), system=system))


def shares(system: System, settings: RunSettings) -> bool:
    """True when a run can be advanced in a batch."""
    return (system.form == "balance" and settings.method in ENGINES and not system.switches()
            and system.batch_layout() is not None)


@dataclass
class Case:
    """One run of a batch: its system, settings, observers and what it keeps, as the controller
    and :func:`integrate` hold them for a run alone."""

    system: System
    settings: RunSettings
    watchers: Sequence[Observer]
    resolution: ResolutionControl | None
    stop: Stop | None = None
    transitions: list[dict] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.first_system = self.system
        self.kept = RunKeeping(self.system, self.settings)
        self.guard = next((o for o in self.kept.own if isinstance(o, VolumeGuard)), None)
        # the observers the batch calls case by case; the path and the guard it keeps in arrays
        # (the wall profiles' keeper only where profiles are kept: it does nothing else)
        self.observers = [o for o in self.kept.own if not isinstance(o, (PathRecorder, VolumeGuard))
                          and self.settings.profiles]
        self.observers += list(self.watchers)
        s = self.settings
        self.rest = (None if s.rest_speed is None else
                     MeanSpeedWatch(self.system.drop_menisci(self.system.y0).ravel(), s.rest_speed, resolved=s.atol))
        self.one_drop = len(self.system.model.drops) == 1
        self.engine = ENGINES[self.settings.method]
        self.counts = np.zeros(len(self.engine.Rows.COUNTS), dtype=np.int64)
        self.stepped = False  # whether a stepper started: the run's work is counted from there
        self.start = time.perf_counter()
        self.y = self.system.y0

    @property
    def layout(self) -> tuple:
        """The group the case is advanced in: its integrator and its system's layout."""
        return self.settings.method, self.system.batch_layout()

    def events(self) -> list:
        """The terminal events of the present system (:func:`~bendoframe.solver.events.terminal_events`)."""
        return terminal_events(self.system, self.settings.touch_gap, self.rest)

    @property
    def moves(self) -> list:
        """Where the run goes on in another system (a train's drops merging or leaving)."""
        return self.system.transitions()

    def begin(self) -> Stop | None:
        """What the controller does before the first step; a Stop if the run cannot start."""
        first = Step(0.0, 0.0, self.y, lambda t: self.y, self.system)
        for observer in self.kept.own + list(self.watchers) + self.kept.limits:
            observer.started(first)
        gap, where = self.system.min_gap(self.y)
        if not gap > 0.0:
            return Stop(Status.FAILED, f"the initial state has the walls crossed (smallest half-gap {gap:.3g} "
                                       f"at x = {where:.3g}): the discretisation cannot represent this drop")
        return None

    def tolerances(self, gap: float) -> tuple[float, float]:
        """rtol and atol at the smallest gap (:mod:`~bendoframe.solver.gap_tolerance`)."""
        s = self.settings
        factor = gap_factor(gap) if s.follow_gap else 1.0
        return s.rtol * factor, s.atol * factor

    def end(self, stop: Stop) -> None:
        """The run ends with ``stop``, if its state bears it out (the controller's ``_borne_out``)."""
        if stop.status not in (Status.FAILED, Status.INTERRUPTED):
            reason = implausible(self.system, self.y, stop.status, self.settings.touch_gap)
            if reason is not None:
                stop = Stop(Status.FAILED, f"the run would end {stop.status.value}, but {reason}: the steps were "
                                           "accepted at tolerances that do not resolve this drop")
        self.stop = stop

    def trajectory(self) -> Trajectory:
        stats: dict[str, int] = {}
        if self.stepped:  # a run that could not start has no stepper's work, as alone
            stats = dict(zip(self.engine.Rows.COUNTS, (int(v) for v in self.counts)))
            stats["rhs_evaluations_in_jacobians"] = 0
        outcome = Outcome(status=self.stop.status, message=self.stop.message, y_final=np.asarray(self.y),
                          system=self.system, state_changes=[], stats=stats,
                          wall_s=time.perf_counter() - self.start, transitions=self.transitions)
        return self.kept.trajectory(self.first_system, outcome)


class Group:
    """The cases of one layout and integrator: their rows in the integrator and their systems."""

    def __init__(self, case: Case) -> None:
        self.engine = case.engine(case.system)
        self.rows = self.engine.Rows.empty(case.system.y0.size)
        self.cases: list[Case] = []
        self.systems: list[System] = []
        self.alone = 0  # ticks in a row with fewer cases than its integrator's FEWEST

    def add(self, cases: list[Case], t: np.ndarray, y: np.ndarray, first_step: np.ndarray) -> None:
        """Start ``cases`` at ``(t, y)``, as a fresh stepper starts (a step of ``first_step``
        where it is a number: the same motion goes on at another resolution)."""
        systems = [case.system for case in cases]
        gaps = self.engine.system.cases_min_gaps(systems, y)[0]
        tol = np.array([case.tolerances(g) for case, g in zip(cases, gaps)]).reshape(len(cases), 2)
        t_bound = np.array([case.settings.t_end for case in cases], dtype=float)
        rows = self.engine.fresh(systems, t, y, t_bound, tol[:, 0], tol[:, 1], first_step)
        self.rows = self.rows.joined(rows)
        for case in cases:
            case.stepped = True
        self.cases += cases
        self.systems += systems

    def keep(self, keep: np.ndarray) -> None:
        """Drop the cases not in ``keep`` (a mask), adding their work to their totals."""
        if keep.all():
            return
        for b in np.flatnonzero(~keep):
            self.cases[b].counts += self.rows.counts[b]
        self.rows = self.rows.take(np.flatnonzero(keep))
        self.cases = [c for c, k in zip(self.cases, keep) if k]
        self.systems = [s for s, k in zip(self.systems, keep) if k]


class Batch:
    """Advances the cases, group by group, until every one has ended."""

    def __init__(self, cases: list[Case]) -> None:
        self.cases = cases
        self.groups: dict = {}

    def group_of(self, case: Case) -> Group:
        key = case.layout
        if key not in self.groups:
            self.groups[key] = Group(case)
        return self.groups[key]

    def run(self) -> None:
        starting: dict = {}
        for case in self.cases:
            stop = case.begin()
            if stop is not None:
                case.stop = stop
                continue
            starting.setdefault(case.layout, []).append(case)
        for members in starting.values():
            self._enter(members, np.zeros(len(members)), np.array([c.y for c in members]),
                        np.full(len(members), np.nan))
        try:
            with np.errstate(all="ignore"):
                while any(len(g.cases) for g in self.groups.values()):
                    for group in list(self.groups.values()):
                        if group.cases:
                            self._tick(group)
        except KeyboardInterrupt:
            for group in self.groups.values():
                for b, case in enumerate(group.cases):
                    case.y, case.stop = group.rows.y[b].copy(), Stop(Status.INTERRUPTED,
                                                                     f"interrupted at t={group.rows.t[b]:.6g}")
                group.keep(np.zeros(len(group.cases), bool))

    def _enter(self, cases: list[Case], t, y, first_step) -> None:
        """Start ``cases`` in the group of their layout; one whose state the scheme cannot
        evaluate (a plugin's NaN) ends failed there, as a run alone ends at its start."""
        group = self.group_of(cases[0])
        try:
            group.add(cases, t, y, first_step)
            return
        except NUMERICAL_ERRORS:
            pass
        for k, case in enumerate(cases):  # which of them: each on its own
            try:
                group.add([case], t[k : k + 1], y[k : k + 1], first_step[k : k + 1])
            except NUMERICAL_ERRORS as exc:
                case.stop = Stop(Status.FAILED, f"{type(exc).__name__} at t={float(t[k]):.6g}: {exc}")

    def _hand_over(self, group: Group) -> None:
        """The cases of ``group`` go on alone, one after another, each to its end with the
        single run's stepper and controller made from its state (a tick of a few cases costs
        more than their steps alone: ``FEWEST``): the same algorithm, so the same decisions."""
        rows = group.rows
        handed = [(case, group.engine.alone(rows, b, case.system), rows.y[b].copy(), float(rows.t[b]))
                  for b, case in enumerate(group.cases)]
        group.keep(np.zeros(len(group.cases), bool))
        for k, (case, solver, y, _) in enumerate(handed):
            controller = Controller(case.system, case.settings, observers=case.kept.own + list(case.watchers),
                                    limits=case.kept.limits, resolution=case.resolution)
            controller.rest, controller.transitions = case.rest, case.transitions
            outcome = controller.go_on(NDFStepper(solver), y)
            case.counts += np.array([outcome.stats.get(name, 0) for name in case.engine.Rows.COUNTS])
            case.system, case.y, case.stop = outcome.system, outcome.y_final, Stop(outcome.status, outcome.message)
            if outcome.status is Status.INTERRUPTED:  # the others end interrupted too
                for waiting, _, y_waiting, t_waiting in handed[k + 1 :]:
                    waiting.y, waiting.stop = y_waiting, Stop(Status.INTERRUPTED, f"interrupted at t={t_waiting:.6g}")
                raise KeyboardInterrupt

    def _tick(self, group: Group) -> None:
        """One accepted step of every case of ``group``, and what follows it."""
        from bendoframe.solver.batch_after import after_step

        rows = group.rows
        t_old, y_old = rows.t.copy(), rows.y.copy()
        with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):
            failed = group.engine.step(rows, group.systems)
        leaving = np.zeros(len(group.cases), bool)
        for b, why in failed.items():
            case = group.cases[b]
            case.y = y_old[b]
            case.end(Stop(Status.FAILED, why))
            leaving[b] = True
        moves = after_step(self, group, t_old, y_old, leaving)
        group.keep(~leaving)
        joining: dict = {}
        for move in moves:  # the cases that go on at one new layout join its group together
            joining.setdefault(move[0].layout, []).append(move)
        for together in joining.values():
            cases, t, y, step = zip(*together)
            self._enter(list(cases), np.array(t), np.array(y), np.array(step))
        group.alone = group.alone + 1 if len(group.cases) < group.engine.FEWEST else 0
        if group.alone >= ALONE_TICKS:
            self._hand_over(group)


def spatial_error(rates: float, gap: float, decay: float, made: bool) -> SpatialError | None:
    """The estimate of one case from the arrays of :meth:`Resolvable.cases_spatial_errors`."""
    return SpatialError(rates=rates, gap=gap, decay=decay) if made else None


def project(system: System, t: float, y: np.ndarray, volume: float) -> np.ndarray:
    """An interpolated state moved onto the volume, as :meth:`HoldsVolume.project` does."""
    if not system.conserves_volume:
        return y
    for _ in range(3):
        y = held(system, t, y, volume)
    return y

