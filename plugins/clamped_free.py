"""The paper's strip: clamped at x = 0, free at x = 1 (eq. S15)."""

import numpy as np

from bendoframe.interfaces import (
    DEFLECTION,
    MOMENT,
    SHEAR,
    SLOPE,
    BeamSupport,
    EndConditions,
    SupportConditions,
)
from bendoframe.interfaces.hookspecs import hookimpl


class ClampedFree(BeamSupport):
    """w = w_x = 0 at the clamp x = 0; no moment and no shear, w_xx = w_xxx = 0, at x = 1."""

    name = "clamped-free"

    def conditions(self) -> SupportConditions:
        return SupportConditions(
            at_0=EndConditions(np.array([DEFLECTION, SLOPE])),
            at_1=EndConditions(np.array([MOMENT, SHEAR])),
        )


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(ClampedFree)
