"""Supports that are not those of a passive elastic strip, living only in the test tree.

Each is well posed, so a run goes ahead; the conformance kit must find out from the runs
where the drop goes.

* ``lifted-tip``: clamped at x = 0; at x = 1 a prop holds the tip open, w(1) = 0.5, with no
  moment, w_xx(1) = 0. The prescribed deflection does work on the strip (an active support):
  it tapers the channel open toward x = 1, a rigid taper sends a wetting drop to the narrow
  end and a non-wetting one to the wide end, so the two signs of nu go opposite ways. Its
  conditions' matrices are a propped cantilever's, reciprocal with a positive energy: only the
  runs can refuse it.
* ``follower-moment``: clamped at x = 0; at x = 1 no shear and a moment that follows the tip's
  deflection, w_xx(1) + 20 w(1) = 0 (a follower load: it does not derive from an energy). Its
  self-compliance G(s, s) still rises to the tip, but its point-load response is not
  reciprocal, so the drift is G_x(s; s) rather than d/ds G(s, s) / 2, and it reverses before
  the tip: the drop stops short instead of leaving.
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

CLAMP = EndConditions(np.array([DEFLECTION, SLOPE]))


class LiftedTip(BeamSupport):
    """Clamped at x = 0; the tip propped open at x = 1: w(1) = 0.5, w_xx(1) = 0 (an active support)."""

    name = "lifted-tip"

    def conditions(self) -> SupportConditions:
        held_open = EndConditions(np.array([DEFLECTION, MOMENT]), rhs=np.array([0.5, 0.0]))
        return SupportConditions(at_0=CLAMP, at_1=held_open)


class FollowerMoment(BeamSupport):
    """Clamped at x = 0; at x = 1, w_xxx = 0 and a moment following the deflection, w_xx + 20 w = 0."""

    name = "follower-moment"

    def conditions(self) -> SupportConditions:
        follower = EndConditions(np.array([MOMENT + 20.0 * DEFLECTION, SHEAR]))
        return SupportConditions(at_0=CLAMP, at_1=follower)


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(LiftedTip)
    registry.add(FollowerMoment)
