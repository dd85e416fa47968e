"""The time loop: one controller steps one stepper, and observers watch the run.

A stepper is never restarted per output interval (its step-size and order history is kept);
it is replaced only at a state change, where the right-hand side changes discontinuously.
After each accepted step the terminal events are located on the step's dense output, the
state changes before them are applied, and the observers record, guard and report.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from bendoframe.interfaces import Status, System
from bendoframe.interfaces.events import Event
from bendoframe.interfaces.observer import Observer, Step, Stop
from bendoframe.solver.events import MeanSpeedWatch, first_crossing, terminal_events
from bendoframe.solver.final_state import implausible
from bendoframe.solver.gap_tolerance import GapTolerance
from bendoframe.solver.resolution_control import ResolutionControl, Review
from bendoframe.solver.settings import RunSettings
from bendoframe.solver.steppers import Stepper, make_stepper
from bendoframe.solver.switching import ChatteringError, Switching

#: What a failed linear solve or an unphysical state raises inside a stepper: numerical
#: failures, which end the run ``failed``. Anything else is a bug and propagates.
NUMERICAL_ERRORS = (ArithmeticError, np.linalg.LinAlgError)


@dataclass
class Outcome:
    """How a run ended, and what its stepper did; the path is in the observers' recorder."""

    status: Status
    message: str
    y_final: np.ndarray
    system: System
    state_changes: list[dict] = field(default_factory=list)
    stats: dict[str, int] = field(default_factory=dict)
    wall_s: float = 0.0
    #: Where the run went on in another system: ``{"t", "kind", ...}`` in time order.
    transitions: list[dict] = field(default_factory=list)


class Controller:
    """Advances ``system`` from t = 0 until an event, ``t_end``, a limit or a failure.

    ``observers`` see every step before the terminal events are acted on (guards, recorders,
    progress); ``limits`` see it after (a step limit does not hide an event in its last step).
    With ``resolution``, a resolvable system's spatial error is reviewed after every accepted
    step, and the run goes on at the resolution the review chooses
    (:mod:`~bendoframe.solver.resolution_control`).
    """

    def __init__(self, system: System, settings: RunSettings, *,
                 observers: Sequence[Observer] = (), limits: Sequence[Observer] = (),
                 resolution: ResolutionControl | None = None) -> None:
        self.system, self.settings = system, settings
        self.observers, self.limits = list(observers), list(limits)
        self.resolution = resolution
        self.transitions: list[dict] = []
        self.switching = Switching(system) if system.switches() else None
        self.rest = (None if settings.rest_speed is None
                     else MeanSpeedWatch(system.drop_menisci(system.y0).ravel(), settings.rest_speed,
                                    resolved=settings.atol))
        self.retired: list[Stepper] = []
        self.gap_tolerance = GapTolerance(settings.rtol, settings.atol) if settings.follow_gap else None

    def _events(self) -> list[Event]:
        return terminal_events(self.system, self.settings.touch_gap, self.rest)

    def _new_stepper(self, t: float, y: np.ndarray, first_step: float | None = None) -> None:
        s = self.settings
        self.stepper = make_stepper(self.system, t, y, s.t_end, method=s.method, rtol=s.rtol, atol=s.atol,
                                    first_step=first_step)
        if self.gap_tolerance is not None:
            self.gap_tolerance.follow(self.stepper, self.system)
        self.events = self._events()
        self.moves = self.system.transitions()

    def _go_on_in(self, system: System, t: float, y: np.ndarray, record: dict, same_motion: bool = True) -> None:
        """The run goes on in ``system`` from ``(t, y)``: the observers are told, the change is
        logged, and a stepper starts there, with the step the last one would have taken if the
        motion is the same in another state layout (a new resolution), with a step of its own
        choosing if it is not (drops merged or left: the strip re-balances, and a layer follows)."""
        for observer in self.observers:
            observer.changing()
        self.transitions.append({"t": float(t), **record})
        step = self.stepper.step_size
        self.retired.append(self.stepper)
        self.system, self.y = system, y
        if self.switching is not None:
            self.switching.follow(system)
        self._new_stepper(t, y, first_step=step if same_motion else None)

    def run(self) -> Outcome:
        """Integrate, and say how the run ended."""
        start = time.perf_counter()
        y0 = self.system.y0
        first = Step(0.0, 0.0, y0, lambda t: y0, self.system)
        for observer in self.observers + self.limits:
            observer.started(first)
        self.y = y0
        try:
            self._new_stepper(0.0, y0)
        except NUMERICAL_ERRORS as exc:  # the scheme cannot evaluate its initial state (a plugin's NaN)
            return Outcome(status=Status.FAILED, message=f"{type(exc).__name__} at t=0: {exc}", y_final=np.asarray(y0),
                           system=self.system, state_changes=[], stats={}, wall_s=time.perf_counter() - start,
                           transitions=[])
        return self._loop(start, self._initial_check())

    def go_on(self, stepper: Stepper, y: np.ndarray) -> Outcome:
        """The run from a stepper already under way at the accepted state ``y`` (a case a
        batch hands over, its observers, limits, resolution control and rest watch carried
        with it): as :meth:`run` goes on after its first step."""
        self.stepper, self.y = stepper, y
        self.events, self.moves = self._events(), self.system.transitions()
        return self._loop(time.perf_counter(), None)

    def _loop(self, start: float, stop: Stop | None) -> Outcome:
        try:
            # an overflow or an invalid operation is a numerical failure of the step that made
            # it (FloatingPointError, an ArithmeticError), never a warning printed to the user
            with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):
                while stop is None:
                    stop = self._advance()
                stop = self._borne_out(stop)
        except KeyboardInterrupt:
            stop = Stop(Status.INTERRUPTED, f"interrupted at t={self.y_time:.6g}")
        return Outcome(status=stop.status, message=stop.message, y_final=np.asarray(self.y), system=self.system,
                       state_changes=self._state_changes(), stats=self._stats(),
                       wall_s=time.perf_counter() - start, transitions=self.transitions)

    def _borne_out(self, stop: Stop) -> Stop:
        """``stop``, if the state the run ends in is one a drop can have
        (:func:`~bendoframe.solver.final_state.implausible`); else a failure saying why."""
        if stop.status in (Status.FAILED, Status.INTERRUPTED):
            return stop
        reason = implausible(self.system, self.y, stop.status, self.settings.touch_gap)
        if reason is None:
            return stop
        return Stop(Status.FAILED, f"the run would end {stop.status.value}, but {reason}: the steps were "
                                   "accepted at tolerances that do not resolve this drop")

    @property
    def y_time(self) -> float:
        return float(self.stepper.t)

    def _initial_check(self) -> Stop | None:
        gap, where = self.system.min_gap(self.system.y0)
        if not gap > 0.0:
            return Stop(Status.FAILED, f"the initial state has the walls crossed (smallest half-gap {gap:.3g} "
                                       f"at x = {where:.3g}): the discretisation cannot represent this drop")
        return None

    def _step(self) -> Stop | None:
        t_old = self.stepper.t
        try:
            message = self.stepper.step()
        except NUMERICAL_ERRORS as exc:
            return Stop(Status.FAILED, f"{type(exc).__name__} at t={t_old:.6g}: {exc}")
        if message is not None:
            return Stop(Status.FAILED, f"{message} (t={self.stepper.t:.6g})")
        if not np.all(np.isfinite(self.stepper.y)):
            return Stop(Status.FAILED, f"the state became non-finite at t={self.stepper.t:.6g}")
        return None

    def _review(self, t_old: float) -> Review | None:
        """The resolution control's verdict on the step just taken (``None`` without one); a
        step to take again at a finer resolution is taken again here, from its start."""
        if self.resolution is None:
            return None
        review = self.resolution.review(self.system, t_old, self.stepper.t, self.stepper.y)
        if review.redo:
            self._resolve(t_old, self.y, review)
        return review

    def _resolve(self, t: float, y: np.ndarray, review: Review) -> None:
        """Go on at the resolution ``review`` chose, from ``(t, y)``: the same drops, so the
        same labels (a train reduced to one drop keeps the name it had in the scene)."""
        old = self.system.resolution
        system, carried = self.system.at_resolution(t, y, review.resolution)
        system.labels = tuple(self.system.labels)
        self._go_on_in(system, t, carried, {"kind": "resolution", "from": old, "to": review.resolution,
                                            "redo": review.redo})

    def _advance(self) -> Stop | None:
        """One accepted step: its review, events, state changes, observers; a :class:`Stop`
        ends the run."""
        t_old = self.stepper.t
        failure = self._step()
        if failure is not None:
            return failure
        review = self._review(t_old)
        if review is not None and review.redo:
            return None
        stepper = self.stepper
        dense = stepper.dense_output()
        hit = first_crossing(self.events, dense, t_old, stepper.t, stepper.y)
        t_stop = hit[1] if hit else stepper.t
        if self.moves:
            moved, stop = self._transition_until(dense, t_old, t_stop, stepper.project(dense(t_stop)) if hit else stepper.y)
            if moved:
                return stop
        if self.switching is not None:
            try:
                t_change = self._state_changes_until(dense, t_old, t_stop)
            except ChatteringError as exc:
                return Stop(Status.FAILED, str(exc))
            if t_change is not None:  # the right-hand side changed: a new stepper from there
                self.y = stepper.project(dense(t_change))
                self._observe(Step(t_old, t_change, self.y, dense, self.system, restart=True), self.observers)
                self.retired.append(stepper)
                self._new_stepper(t_change, self.y)
                return None
        y = stepper.project(dense(t_stop)) if hit else stepper.y
        step = Step(t_old, t_stop, y, dense, self.system, error=None if review is None else review.error)
        stop = self._observe(step, self.observers)
        if stop is not None:
            return stop
        self.y = y
        if hit:
            return self._terminal(hit[0], t_stop, y)
        if stepper.finished:
            return Stop(Status.T_END)
        stop = self._observe(step, self.limits)
        if stop is None and review is not None and review.resolution is not None:
            self._resolve(t_stop, y, review)
        elif stop is None and self.gap_tolerance is not None:
            self.gap_tolerance.follow(self.stepper, self.system)
        return stop

    def _transition_until(self, dense, t_from: float, t_to: float, y_to: np.ndarray) -> tuple[bool, Stop | None]:
        """The first transition in (t_from, t_to] (drops merging or leaving), carried out: the
        step up to it observed, then the run going on in the system it makes, or ended when
        nothing is left to run. ``(whether one fired, the Stop that ends the run or None)``."""
        found = first_crossing(self.moves, dense, t_from, t_to, y_to)
        if found is None:
            return False, None
        move, t = found
        y = self.stepper.project(dense(t))
        stop = self._observe(Step(t_from, t, y, dense, self.system, restart=True), self.observers)
        if stop is not None:
            return True, stop
        reason = implausible(self.system, y, None, self.settings.touch_gap)
        if reason is not None:  # a drop merging or leaving from a state no drop can have
            self.y = y
            return True, Stop(Status.FAILED, f"{move.kind} at t={t:.6g}, but {reason}")
        system, carried, record = move.make(t, y)
        if system is None:
            self.y = y
            self.transitions.append({"t": float(t), "kind": move.kind, **record})
            return True, Stop(move.status, record.get("message", ""))
        self._go_on_in(system, t, carried, {"kind": move.kind, **record}, same_motion=False)
        if self.resolution is not None:
            self.resolution.settle()
        if self.rest is not None:
            self.rest.restart(t, system.drop_menisci(carried).ravel())
        return True, None

    def _state_changes_until(self, dense, t_from: float, t_to: float) -> float | None:
        """Apply the state changes in (t_from, t_to]; the time of the first that needs a restart."""
        while (found := self.switching.first(dense, t_from, t_to)) is not None:
            t_from = found[1]
            for observer in self.observers:
                observer.changing()
            if self.switching.apply(*found):
                return t_from
        return None

    @staticmethod
    def _observe(step: Step, observers: Sequence[Observer]) -> Stop | None:
        for observer in observers:
            stop = observer.accepted(step)
            if stop is not None:
                return stop
        return None

    def _terminal(self, event: Event, t: float, y: np.ndarray) -> Stop:
        return terminal_stop(self.system, self.settings, event, t, y)

    def _state_changes(self) -> list[dict]:
        if self.switching is None:
            return []
        initial = [{"t": 0.0, "side": side.value, "before": None, "after": mode.value}
                   for side, mode in self.system.initial_modes.items()]
        return initial + [change.as_dict() for change in self.switching.changes]

    def _stats(self) -> dict[str, int]:
        totals: dict[str, int] = {}
        for stepper in self.retired + [self.stepper]:
            for key, value in stepper.counts().items():
                totals[key] = totals.get(key, 0) + value
        return totals


def terminal_stop(system: System, settings: RunSettings, event: Event, t: float, y: np.ndarray) -> Stop:
    """The event's status, if the state where it was located bears it out; a drop at rest
    ends with the status its system gives rest (:meth:`~bendoframe.interfaces.System.rest_status`)."""
    if event.status is Status.EQUILIBRIUM:
        return Stop(system.rest_status(), f"at rest: both menisci slower than "
                                          f"run.equilibrium_speed = {settings.rest_speed:g}")
    if event.status is Status.REACHED_X1:
        return Stop(event.status, "x_+ reached the end x = 1")
    if event.status is Status.REACHED_X0:
        return Stop(event.status, "x_- reached the end x = 0")
    if event.status is Status.WALLS_TOUCH:
        gap = system.min_gap(y)[0]
        touch = settings.touch_gap
        # the interpolant's error is of the order of the tolerances, far below 1 % of the
        # threshold; a touch that round-off invents is off by orders of magnitude
        if not math.isfinite(gap) or gap > touch * 1.01:
            return Stop(Status.FAILED, f"walls_touch located at t={t:.6g}, but the smallest half-gap "
                                       f"there is {gap:.3g} > run.touch_gap = {touch:g}: the step's "
                                       "interpolant is not accurate enough to locate it")
    return Stop(event.status)
