"""What a system may watch during a run: terminal events and state changes.

Both are functions ``g(t, y)`` of the time and the state, positive while nothing happens;
the solver locates where ``g`` falls through zero on each step's dense output.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bendoframe.interfaces.status import Status

#: The one signature of every event and switch: ``g(t, y)``.
EventFunction = Callable[[float, np.ndarray], float]


@dataclass(frozen=True)
class Event:
    """A terminal event: the run ends with ``status`` where ``g(t, y)`` falls through zero."""

    status: Status
    g: EventFunction


@dataclass(frozen=True)
class Switch:
    """A state change: where ``g(t, y)`` falls through zero, ``apply()`` moves the meniscus
    ``side`` from mode ``before`` to ``after`` and the run goes on. ``restart`` says whether the
    right-hand side changes there (the integrator then restarts from the event point)."""

    side: str
    before: str
    after: str
    g: EventFunction
    apply: Callable[[], None]
    restart: bool = True


@dataclass(frozen=True)
class Transition:
    """A change of the system itself where ``g(t, y)`` falls through zero: two drops meet and
    become one, or a drop leaves the channel. ``make(t, y)`` returns the system the run goes
    on in, its state there, and what the run's log records of the change; ``(None, None,
    record)`` when nothing is left to run (the last drop left), and the run then ends with
    ``status``."""

    kind: str
    g: EventFunction
    make: Callable[[float, np.ndarray], tuple]
    status: Status | None = None
