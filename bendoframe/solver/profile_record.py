"""Wall profiles kept evenly over a run whose end is not known in advance.

A run stops at an event (the drop reaches the end, the walls touch) long before ``t_end``
as often as not, so profiles cannot be spaced over ``t_end``. :class:`ProfileRecord`
divides time into slots of width s and keeps the first accepted state in each slot; when
more than ``budget`` are held it doubles s, merging slots pairwise and keeping the earlier
state of each pair. A step that spans whole slots (a high-order integrator's steps are
long) fills them from its interpolant at their start. However long the run, between
``budget / 2`` and ``budget`` states are kept, evenly spaced in time (each at a multiple
of s or at the first accepted step after one), plus the final state. Keeping costs a copy
per step: h(x) is evaluated once per kept state, at the end (or before the system
changes its discrete state, since a profile may depend on it).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from bendoframe.interfaces import System

#: The first slot width is t_end / 2**_FIRST_LEVEL: fine enough for a run that ends early.
_FIRST_LEVEL = 30


class ProfileRecord:
    """The first state in each time slot, slots doubled to stay within a budget.

    Each state is offered with the system whose layout it has (:meth:`System.profiles`
    gives h(x) from it); the held states are evaluated before that system changes.

    Parameters
    ----------
    budget
        Keep at most this many states before the final one (0: keep nothing).
    x
        The positions 0 <= x <= 1 where h is evaluated.
    t_end
        The run's end time; the first slot width is a power-of-two fraction of it.
    """

    def __init__(self, budget: int, x: np.ndarray, t_end: float) -> None:
        self.system: System | None = None
        self.budget, self.x = budget, x
        self.width = t_end / 2.0**_FIRST_LEVEL
        # slot index -> (t, the state or the step's interpolant that gives it) before
        # evaluation, or (t, profile) after a flush
        self._states: dict[int, tuple[float, np.ndarray | Callable[[float], np.ndarray]]] = {}
        self._profiles: dict[int, tuple[float, np.ndarray]] = {}
        self.t: list[float] = []
        self.h: list[np.ndarray] = []

    def span(self, system: System, t_old: float, t: float, y: np.ndarray,
             dense: Callable[[float], np.ndarray]) -> None:
        """Offer the step from ``t_old`` to the accepted state ``y`` at ``t``: the slots it spans
        whole are kept at their start from the step's interpolant ``dense`` (held, and read
        only for the slots that survive the merges), then ``y``."""
        if not self.budget:
            return
        self.system = system
        while True:
            first, last = math.floor(t_old / self.width) + 1, math.floor(t / self.width)
            if last - first + len(self._states) + len(self._profiles) <= self.budget:
                break
            self._merge()
        for slot in range(first, last):
            if slot not in self._states and slot not in self._profiles:
                self._states[slot] = (slot * self.width, dense)
        self.step(system, t, y)

    def step(self, system: System, t: float, y: np.ndarray) -> None:
        """Offer the accepted state ``y`` of ``system`` at time ``t``; kept if it opens a new slot."""
        if not self.budget:
            return
        self.system = system
        slot = math.floor(t / self.width)
        if slot in self._states or slot in self._profiles:
            return
        self._states[slot] = (float(t), np.array(y, copy=True))
        while len(self._states) + len(self._profiles) > self.budget:
            self._merge()

    def flush(self) -> None:
        """Turn the held states into profiles now (the system is about to change its modes, or
        to be replaced by another)."""
        if not self._states:
            return
        slots = list(self._states)
        states = [held if isinstance(held, np.ndarray) else held(t) for t, held in (self._states[slot] for slot in slots)]
        profiles = self.system.profiles(np.array(states, dtype=float), self.x)
        for slot, h in zip(slots, profiles):
            self._profiles[slot] = (self._states[slot][0], h)
        self._states.clear()

    def finish(self, system: System, t_final: float, y_final: np.ndarray) -> None:
        """Evaluate every kept state, and the final one of ``system``, into :attr:`t` and :attr:`h`."""
        if not self.budget:
            return
        self.flush()
        self.system = system
        for slot in sorted(self._profiles):
            t, h = self._profiles[slot]
            if t < t_final:
                self.t.append(t)
                self.h.append(h)
        self.t.append(float(t_final))
        self.h.append(self.system.profile(y_final, self.x))

    def _merge(self) -> None:
        """Double the slot width; of two merged slots keep the earlier state."""
        self.width *= 2.0
        for held in (self._profiles, self._states):  # every profile is older than every state
            merged: dict[int, tuple[float, np.ndarray]] = {}
            for slot in sorted(held):
                if slot // 2 not in self._profiles or held is self._profiles:
                    merged.setdefault(slot // 2, held[slot])
            held.clear()
            held.update(merged)
