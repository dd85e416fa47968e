"""Two ways to hold the strip that the paper does not use.

* ``free-clamped``: the paper's strip turned end for end, free at x = 0 (w_xx = w_xxx = 0)
  and clamped at x = 1 (w = w_x = 0). Its self-compliance G(s, s) = (1 - s)^3 / 3 rises
  toward x = 0, so a drop leaves there, and a run is the mirror image (x -> 1 - x) of the
  paper's clamped/free one.
* ``pinned-pinned``: a pin at each end, w = w_xx = 0 at x = 0 and x = 1 (no deflection and
  no moment: the strip may turn there). G(s, s) = s^2 (1 - s)^2 / 3 has its maximum at the
  centre, so a drop settles at x = 1/2, as between two clamps, but faster: its decay time
  is 18 / (|nu| V_hat) against 48 / (|nu| V_hat).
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

FREE = EndConditions(np.array([MOMENT, SHEAR]))  # w_xx = w_xxx = 0: no moment, no shear
CLAMPED = EndConditions(np.array([DEFLECTION, SLOPE]))  # w = w_x = 0
PINNED = EndConditions(np.array([DEFLECTION, MOMENT]))  # w = w_xx = 0


class FreeClamped(BeamSupport):
    """Free at x = 0 (w_xx = w_xxx = 0), clamped at x = 1 (w = w_x = 0): the paper's strip reversed."""

    name = "free-clamped"

    def conditions(self) -> SupportConditions:
        return SupportConditions(at_0=FREE, at_1=CLAMPED)


class PinnedPinned(BeamSupport):
    """Pinned at both ends: w = w_xx = 0 at x = 0 and at x = 1."""

    name = "pinned-pinned"

    def conditions(self) -> SupportConditions:
        return SupportConditions(at_0=PINNED, at_1=PINNED)
