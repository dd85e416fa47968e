"""The largest deflection of the strip over a run (built-in observer ``max-deflection``)."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from bendoframe.interfaces import Observer, PluginParams, Step
from bendoframe.interfaces.hookspecs import hookimpl


class MaxDeflectionParams(PluginParams):
    points: int = Field(201, ge=2, le=100_000, description="points on 0 <= x <= 1 where the wall is read")


class MaxDeflection(Observer):
    """The largest |w| = |h - h0| anywhere on the strip over the run, with where and when.

    The wall is read at ``points`` evenly spaced positions at every accepted step (the
    step's end), so the answer is the largest of those: on the paper's strip the largest
    deflection is at the free end, x = 1, which is one of them. Its sign tells closing (w < 0:
    a wetting drop pulls the walls together) from opening (w > 0).
    """

    name = "max-deflection"
    Params = MaxDeflectionParams

    def __init__(self, params: MaxDeflectionParams | None = None) -> None:
        super().__init__(params)
        self.x = np.linspace(0.0, 1.0, self.params.points)
        self.best = {"deflection": 0.0, "x": 0.0, "t": 0.0}

    def started(self, step: Step) -> None:
        self._read(step)

    def accepted(self, step: Step) -> None:
        self._read(step)

    def _read(self, step: Step) -> None:
        w = step.deflection(self.x)
        i = int(np.argmax(np.abs(w)))
        if abs(w[i]) > abs(self.best["deflection"]):
            self.best = {"deflection": float(w[i]), "x": float(self.x[i]), "t": float(step.t)}

    def value(self) -> dict[str, float]:
        return dict(self.best)


@hookimpl
def bendoframe_register_observers(registry):
    registry.add(MaxDeflection)
