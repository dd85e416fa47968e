"""An observer: the largest deflection of the wall over a run, with where and when.

The deflection is w = h - h0, the wall against the undeformed channel h0 of the scene's
geometry (``step.deflection``). After every accepted step the observer reads it at ``points``
positions on 0 <= x <= 1 and keeps the largest |w| with its time and place.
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
        self.largest = {"deflection": 0.0, "h": float(step.wall(self.x[:1])[0]), "x": 0.0, "t": 0.0}

    def accepted(self, step: Step) -> Stop | None:
        w = step.deflection(self.x)
        i = int(np.argmax(np.abs(w)))
        if abs(w[i]) > self.largest["deflection"]:
            self.largest = {
                "deflection": float(abs(w[i])),
                "h": float(step.wall(self.x[i : i + 1])[0]),
                "x": float(self.x[i]),
                "t": float(step.t),
            }
        return None  # only watching: never stop the run

    def value(self) -> dict:
        return self.largest
