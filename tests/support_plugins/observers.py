"""Observers living only in the test tree: one that only watches, three that do not.

* ``narrowest-gap``: the smallest half-gap over the run, with its time and place.
* ``meddling``: nudges the state it is handed, which changes the run.
* ``impatient``: stops the run after its fifth step.
* ``array-valued``: reports a numpy array, which ``json.dumps`` refuses.
"""

import numpy as np

from bendoframe.interfaces import Observer, Status, Step, Stop
from bendoframe.interfaces.hookspecs import hookimpl


class NarrowestGap(Observer):
    """The smallest half-gap min h over the run, with its time and place."""

    name = "narrowest-gap"

    def started(self, step: Step) -> None:
        self.found = {"h": np.inf, "t": 0.0, "x": 0.0}
        self.accepted(step)

    def accepted(self, step: Step) -> Stop | None:
        gap, where = step.system.min_gap(step.y)
        if gap < self.found["h"]:
            self.found = {"h": float(gap), "t": float(step.t), "x": float(where)}
        return None

    def value(self) -> dict:
        return self.found


class Meddling(Observer):
    """Adds 1e-9 to the first entry of every state it is handed."""

    name = "meddling"

    def accepted(self, step: Step) -> Stop | None:
        step.y[0] += 1e-9
        return None

    def value(self) -> None:
        return None


class Impatient(Observer):
    """Ends the run after five steps."""

    name = "impatient"

    def started(self, step: Step) -> None:
        self.steps = 0

    def accepted(self, step: Step) -> Stop | None:
        self.steps += 1
        return Stop(Status.EQUILIBRIUM, "enough") if self.steps == 5 else None

    def value(self) -> int:
        return self.steps


class ArrayValued(Observer):
    """The menisci at the end, as a numpy array."""

    name = "array-valued"

    def accepted(self, step: Step) -> Stop | None:
        self.last = np.array(step.menisci)
        return None

    def value(self) -> np.ndarray:
        return self.last


@hookimpl
def bendoframe_register_observers(registry):
    for cls in (NarrowestGap, Meddling, Impatient, ArrayValued):
        registry.add(cls)
