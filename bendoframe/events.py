"""Terminal events watched during a run, located on the integrator's dense output."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .interfaces import SemiDiscreteSystem
from .status import Status


@dataclass(frozen=True)
class Event:
    """A run ends where ``g(y)`` crosses zero from above (``g > 0`` while the run goes on)."""

    status: Status
    g: Callable[[np.ndarray], float]


def standard_events(system: SemiDiscreteSystem, touch_gap: float) -> list[Event]:
    """``reached_end`` (x_+ = 1), ``reached_clamp`` (x_- = 0), ``walls_touch`` (min h = gap)."""
    return [
        Event(Status.REACHED_END, lambda y: 1.0 - system.menisci(y)[1]),
        Event(Status.REACHED_CLAMP, lambda y: system.menisci(y)[0]),
        Event(Status.WALLS_TOUCH, lambda y: system.min_gap(y)[0] - touch_gap),
    ]


def first_crossing(events: list[Event], dense, t_old: float, t_new: float, y_new: np.ndarray):
    """The earliest event that fires in (t_old, t_new], as ``(event, t)``, or ``None``."""
    found = None
    for event in events:
        if event.g(y_new) > 0.0:
            continue
        g = lambda t: event.g(dense(t))  # noqa: E731
        t = t_old if g(t_old) <= 0.0 else brentq(g, t_old, t_new, xtol=1e-14, rtol=4 * np.finfo(float).eps)
        if found is None or t < found[1]:
            found = (event, t)
    return found
