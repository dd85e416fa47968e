"""An observer: the largest deflection of the wall over a run, with where and when.

The deflection is w = h - h0, measured from the wall at the start of the run: the walls
start flat (eq. S19; a scheme's initial state holds them flat to its accuracy), so that wall
is the undeformed channel h0. After every accepted step
the observer reads the wall at ``points`` positions on 0 <= x <= 1 and keeps the largest
|h - h0| with its time and place.
"""

import numpy as np
from pydantic import Field

from bendoframe.interfaces import Observer, PluginParams, Step, Stop


class LargestDeflectionParams(PluginParams):
    """Where the wall is read."""

    points: int = Field(201, ge=2, le=100_001, description="positions on 0 <= x <= 1 the wall is read at")


class LargestDeflection(Observer):
    """The largest deflection max |h - h0| over the run, with its time and place."""

    name = "largest-deflection"
    Params = LargestDeflectionParams

    def started(self, step: Step) -> None:
        self.x = np.linspace(0.0, 1.0, self.params.points)
        self.h0 = step.wall(self.x)  # the flat initial wall: the undeformed channel
        self.largest = {"deflection": 0.0, "h": float(self.h0[0]), "x": 0.0, "t": 0.0}

    def accepted(self, step: Step) -> Stop | None:
        h = step.wall(self.x)
        i = int(np.argmax(np.abs(h - self.h0)))
        if abs(h[i] - self.h0[i]) > self.largest["deflection"]:
            self.largest = {
                "deflection": float(abs(h[i] - self.h0[i])),
                "h": float(h[i]),
                "x": float(self.x[i]),
                "t": float(step.t),
            }
        return None  # only watching: never stop the run

    def value(self) -> dict:
        return self.largest
