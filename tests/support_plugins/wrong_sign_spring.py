"""A support with a spring of the wrong sign at x = 1, living only in the test tree.

Clamped at x = 0; at x = 1, w_xx = 0 and w_xxx + K w = 0, the tip spring pulling the end
further the way it already goes (the elastic spring is w_xxx - K w = 0). The conditions are
reciprocal and well posed, so only the energy check can refuse it: with K = 10 above the
cantilever's own tip stiffness 3, a tip load P deflects the end by w(1) = P / (3 - K) < 0,
against the load.
"""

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

#: Above the tip stiffness 3 of the clamped-free strip, so the energy is indefinite.
K = 10.0


class WrongSignSpring(BeamSupport):
    """Clamped at x = 0; w_xx = 0 and w_xxx + K w = 0 at x = 1 (a spring of the wrong sign)."""

    name = "wrong-sign-spring"

    def conditions(self) -> SupportConditions:
        return SupportConditions(
            at_0=EndConditions(np.array([DEFLECTION, SLOPE])),
            at_1=EndConditions(np.array([MOMENT, SHEAR + K * DEFLECTION])),
        )


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(WrongSignSpring)
