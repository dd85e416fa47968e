"""Supports that live only in the test tree, to check that the ends of a run come from the
model and not from the support: free at x = 0 and clamped at x = 1 (the paper's strip
mirrored), and pinned at both ends (w = w_xx = 0), where no end lets the drop go."""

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


class FreeClamped(BeamSupport):
    """Free at x = 0 (w_xx = w_xxx = 0), clamped at x = 1 (w = w_x = 0): the paper's strip mirrored."""

    name = "free-clamped"

    def conditions(self) -> SupportConditions:
        return SupportConditions(at_0=EndConditions(np.array([MOMENT, SHEAR])),
                                 at_1=EndConditions(np.array([DEFLECTION, SLOPE])))


class PinnedPinned(BeamSupport):
    """Pinned at both ends: w = w_xx = 0 at x = 0 and x = 1."""

    name = "pinned-pinned"

    def conditions(self) -> SupportConditions:
        pin = EndConditions(np.array([DEFLECTION, MOMENT]))
        return SupportConditions(at_0=pin, at_1=pin)


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(FreeClamped)
    registry.add(PinnedPinned)
