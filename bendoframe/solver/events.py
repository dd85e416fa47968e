"""Terminal events watched during a run, located on the integrator's dense output."""

from __future__ import annotations

import bisect

import numpy as np

from bendoframe.interfaces import System
from bendoframe.interfaces.events import Event
from bendoframe.interfaces.status import Status
from bendoframe.toolkit.roots import bracketed_root


def standard_events(system: System, touch_gap: float, rest: MeanSpeedWatch | None) -> list[Event]:
    """The ends every run watches for: a meniscus at either end of the channel (``reached_x1``:
    x_+ = 1; ``reached_x0``: x_- = 0), the walls touching (min h = ``touch_gap``), and the drop
    at rest (``equilibrium``, by ``rest``, unless it is ``None``). Which of them a run meets is
    the model's doing, not a property the support declares: the drop leaves by whichever end
    lets it, or settles."""
    events = [
        Event(Status.REACHED_X1, lambda t, y: 1.0 - system.menisci(y)[1]),
        Event(Status.REACHED_X0, lambda t, y: system.menisci(y)[0]),
        Event(Status.WALLS_TOUCH, lambda t, y: system.min_gap(y)[0] - touch_gap),
    ]
    if rest is not None:
        events.append(Event(Status.EQUILIBRIUM, lambda t, y: rest(t, system.drop_menisci(y).ravel())))
    return events


def terminal_events(system: System, touch_gap: float, rest: MeanSpeedWatch | None) -> list[Event]:
    """The terminal events of the system's present state (its modes may change them): the
    standard ones and the system's own; an end a drop leaves by while others stay (a train's
    transition) ends nothing."""
    left = {move.status for move in system.transitions() if move.status is not None}
    events = standard_events(system, touch_gap, rest) + system.extra_events()
    return [event for event in events if event.status not in left]


def first_crossing(events: list, dense, t_old: float, t_new: float, y_new: np.ndarray):
    """The earliest event (or transition: anything with a ``g``) that fires in (t_old, t_new],
    as ``(event, t)``, or ``None``.

    An event fires where the accepted state ``y_new`` has ``g <= 0``; it is located by
    bracketing on the dense output, and only where the bracket changes sign.
    """
    found = None
    for event in events:
        if event.g(t_new, y_new) > 0.0:
            continue
        def g(t: float, event: Event = event) -> float:
            return event.g(t, dense(t))
        if g(t_old) <= 0.0:  # already there when the step began (at t = 0, or after a restart)
            t = t_old
        elif g(t_new) > 0.0:  # the accepted state crosses, its interpolant does not: at the end
            t = t_new
        else:
            t = bracketed_root(g, t_old, t_new, xtol=1e-14)
        if found is None or t < found[1]:
            found = (event, t)
    return found


class MeanSpeedWatch:
    """``g(t, positions)``: the menisci's mean speed over the latest half of the run, minus ``speed``,
    or minus their speed over the earlier half where that is lower.

    For ``equilibrium``: drops that settle instead of leaving (both ends held, or held by an
    effect). The speed is the secant ``|x(t) - x(t/2)| / (t/2)`` of each meniscus (of every
    drop), with x(t/2) interpolated between the accepted states seen so far: it does not use the
    right-hand side, whose meniscus speeds carry the stiff modes' solver noise, and it cannot
    fire during a fast start, which the secant includes. For a monotone approach to rest the
    present speed is below the secant, so the test is conservative; and the drop must have
    slowed, its latest half no faster than its earlier one, so that the flat start (where a
    small drop creeps slower than any threshold while the walls deflect) is not taken for
    rest. Nor can rest be told before a drop at ``speed`` would have moved more than the run
    resolves (``resolved``, its absolute tolerance). The positions are physical, so the history outlives a change of resolution; when
    drops merge or leave it starts again from there (:meth:`restart`), the half-run then
    measured from that time.
    """

    def __init__(self, positions: np.ndarray, speed: float, t0: float = 0.0, resolved: float = 0.0) -> None:
        self.speed = speed
        #: the smallest movement the run resolves (its absolute tolerance): rest is claimed only
        #: once a drop at ``speed`` would have moved more than this over the latest half-run
        self.resolved = resolved
        self.restart(t0, positions)

    def restart(self, t0: float, positions: np.ndarray) -> None:
        """Watch from ``t0`` on, where the menisci are at ``positions``."""
        self.t0 = float(t0)
        self.times, self.history = [float(t0)], [np.array(positions, dtype=float)]

    def __call__(self, t: float, positions: np.ndarray) -> float:
        positions = np.asarray(positions, dtype=float)
        if t > self.times[-1]:  # the first call of a step is at its accepted end
            self.times.append(float(t))
            self.history.append(positions)
        if t <= self.t0:
            return np.inf
        half = self.t0 + 0.5 * (t - self.t0)
        if self.speed * (half - self.t0) <= self.resolved:  # too soon to tell rest from a creep
            return np.inf
        at_half = self._at(half)
        latest = float(np.max(np.abs(positions - at_half))) / (half - self.t0)
        if self.times[1] > half:
            # no state seen in the earlier half, so the halves cannot be compared: at rest
            # only if nothing the run resolves has moved at all (rigid walls)
            moved = float(np.max(np.abs(positions - self.history[0])))
            return latest - self.speed if moved <= self.resolved else np.inf
        earlier = float(np.max(np.abs(at_half - self.history[0]))) / (half - self.t0)
        # at rest the drop has slowed: a drop still gathering speed (from the flat start,
        # where every drop moves slower than any threshold at first) is not at rest
        return max(latest - self.speed, latest - earlier)

    def _at(self, t: float) -> np.ndarray:
        """The positions at ``t``, interpolated linearly between the recorded states."""
        k = bisect.bisect_right(self.times, t) - 1
        if k >= len(self.times) - 1:
            return self.history[-1]
        t0, t1 = self.times[k], self.times[k + 1]
        return self.history[k] + (self.history[k + 1] - self.history[k]) * ((t - t0) / (t1 - t0))
