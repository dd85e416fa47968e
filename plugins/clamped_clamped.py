"""Both ends clamped: the supplement's "doubly clamped state".

Before the free ends are released the strips are held at both ends, h = h0 and
h_x = h0' at x = 0 and x = 1. A drop then drifts to the channel centre and stays there,
so a run of this support ends with ``equilibrium`` (or ``t_end``), never ``reached_x1``.
"""

import numpy as np

from bendoframe.interfaces import DEFLECTION, SLOPE, BeamSupport, EndConditions, SupportConditions
from bendoframe.interfaces.hookspecs import hookimpl


class ClampedClamped(BeamSupport):
    """w = w_x = 0 at both ends, x = 0 and x = 1: the strip is held at the clamp and the far end.

    Notes
    -----
    The supplement replaces the free-end conditions (eq. S15) by h(1) = 1, h_x(1) = 0. Its
    small-drop analysis gives the drift toward x = 1/2 (eqs. S46-S48) with the decay time
    t_0 = 48 / (|nu| V_hat); the meniscus conditions follow from
    :mod:`bendoframe.toolkit.matching` as for any support.
    """

    name = "clamped-clamped"

    def conditions(self) -> SupportConditions:
        return SupportConditions(
            at_0=EndConditions(np.array([DEFLECTION, SLOPE])),
            at_1=EndConditions(np.array([DEFLECTION, SLOPE])),
        )


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(ClampedClamped)
