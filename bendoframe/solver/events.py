"""Terminal events watched during a run, located on the integrator's dense output."""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import SemiDiscreteSystem
from bendoframe.interfaces.events import Event
from bendoframe.interfaces.status import Status
from bendoframe.toolkit.roots import bracketed_root


def standard_events(system: SemiDiscreteSystem, touch_gap: float) -> list[Event]:
    """``reached_end`` (x_+ = 1), ``reached_clamp`` (x_- = 0), ``walls_touch`` (min h = gap)."""
    return [
        Event(Status.REACHED_END, lambda t, y: 1.0 - system.menisci(y)[1]),
        Event(Status.REACHED_CLAMP, lambda t, y: system.menisci(y)[0]),
        Event(Status.WALLS_TOUCH, lambda t, y: system.min_gap(y)[0] - touch_gap),
    ]


def first_crossing(events: list[Event], dense, t_old: float, t_new: float, y_new: np.ndarray):
    """The earliest event that fires in (t_old, t_new], as ``(event, t)``, or ``None``.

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
    """``g(t, y)``: the menisci's mean speed over the latest half of the run, minus ``speed``.

    For ``equilibrium`` (a support without a free end, where the drop settles instead of
    leaving). The speed is the secant ``|x(t) - x(t/2)| / (t/2)`` of each meniscus, with
    x(t/2) interpolated between the accepted states seen so far: it does not use the
    right-hand side, whose meniscus speeds carry the stiff modes' solver noise, and it
    cannot fire during a fast start, which the secant includes. For a monotone approach
    to rest the present speed is below the secant, so the test is conservative.
    """

    def __init__(self, system: SemiDiscreteSystem, speed: float) -> None:
        self.system = system
        self.speed = speed
        x_minus, x_plus = system.menisci(system.y0)
        self.history = [(0.0, x_minus, x_plus)]

    def __call__(self, t: float, y: np.ndarray) -> float:
        x_minus, x_plus = self.system.menisci(y)
        if t > self.history[-1][0]:  # the first call of a step is at its accepted end
            self.history.append((float(t), x_minus, x_plus))
        if t <= 0.0:
            return np.inf
        times, minus, plus = np.array(self.history).T
        half = 0.5 * t
        moved = max(abs(x_minus - np.interp(half, times, minus)), abs(x_plus - np.interp(half, times, plus)))
        return moved / half - self.speed


def equilibrium_event(system: SemiDiscreteSystem, speed: float) -> Event:
    """``equilibrium``: both menisci's mean speed over the latest half of the run is below ``speed``."""
    return Event(Status.EQUILIBRIUM, MeanSpeedWatch(system, speed))
