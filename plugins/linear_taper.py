"""A rigidly tapered channel: h0(x) = 1 + alpha x (the paper's closing remark)."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from bendoframe.interfaces import Geometry, PluginParams
from bendoframe.interfaces.hookspecs import hookimpl


class LinearTaperParams(PluginParams):
    alpha: float = Field(
        gt=-1.0,
        le=100.0,
        allow_inf_nan=False,
        examples=[0.1],
        description=(
            "taper slope dh0/dx, > -1 so that h0(1) = 1 + alpha > 0, and at most 100 (a gap "
            "at the free end 101 times the clamp's is beyond the thin-gap model); alpha > 0 "
            "opens toward the free end, alpha < 0 narrows toward it"
        ),
    )


class LinearTaper(Geometry):
    """Walls that open linearly from the clamp: h0(x) = 1 + alpha x, h0(0) = 1.

    Notes
    -----
    A rigid taper alone moves a small wetting drop toward the narrow end and a non-wetting
    drop toward the wide end, at the speed dx/dt = -sign(nu) alpha / 3 (the kinematic
    condition S18 with the pressure jump S17 across a short drop); bendotaxis moves both
    toward the free end. h0 is a polynomial, so it is defined for any real or complex x
    (the finite-volume Jacobian is taken by complex step).
    """

    name = "linear-taper"
    Params = LinearTaperParams

    def h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        alpha = self.params.alpha
        x = np.asarray(x)
        if derivative == 0:
            return 1.0 + alpha * x
        if derivative == 1:
            return np.full(x.shape, alpha)
        return np.zeros(x.shape)

    def is_parallel(self) -> bool:
        return self.params.alpha == 0.0


@hookimpl
def bendoframe_register_geometries(registry):
    registry.add(LinearTaper)
