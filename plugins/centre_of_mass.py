"""The drop's centre of mass along the channel (built-in observer ``centre-of-mass``)."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from bendoframe.interfaces import Observer, PluginParams, Step
from bendoframe.interfaces.hookspecs import hookimpl


class CentreOfMassParams(PluginParams):
    nodes: int = Field(
        16, ge=2, le=200,
        description="Gauss-Legendre nodes across the drop (exact for a gap polynomial of degree 2 nodes - 2)",
    )


class CentreOfMass(Observer):
    """x_c = int x h dx / int h dx over the drop, x_- < x < x_+, at every accepted step.

    Both integrals are Gauss-Legendre sums over the wetted interval, exact for a gap h that
    is a polynomial of degree up to 2 ``nodes`` - 2 (the spectral-pressure scheme's h on the
    drop has degree N + 4: 16 nodes are exact up to N = 26). The value is the path,
    ``{"t": [...], "x_c": [...]}``, and its net displacement; for a small drop x_c moves with
    the menisci, and in a mirror-symmetric channel it stays put.
    """

    name = "centre-of-mass"
    Params = CentreOfMassParams

    def __init__(self, params: CentreOfMassParams | None = None) -> None:
        super().__init__(params)
        self.nodes, self.weights = np.polynomial.legendre.leggauss(self.params.nodes)
        self.t: list[float] = []
        self.x_c: list[float] = []

    def started(self, step: Step) -> None:
        self._read(step)

    def accepted(self, step: Step) -> None:
        self._read(step)

    def _read(self, step: Step) -> None:
        x_minus, x_plus = step.menisci
        x = 0.5 * (x_minus + x_plus) + 0.5 * (x_plus - x_minus) * self.nodes
        h = step.wall(x)
        self.t.append(float(step.t))
        self.x_c.append(float((self.weights @ (x * h)) / (self.weights @ h)))

    def value(self) -> dict[str, object]:
        return {"t": self.t, "x_c": self.x_c, "displacement": self.x_c[-1] - self.x_c[0]}


@hookimpl
def bendoframe_register_observers(registry):
    registry.add(CentreOfMass)
