"""A geometry whose undeformed walls touch inside the strip, living only in the test tree.

h0 = 1 - (x / 0.9)^2 bows the walls in until they meet at x = 0.9: smooth, holomorphic and with
consistent derivatives, so only the check of an open gap refuses it, saying where it closes.
"""

import numpy as np

from bendoframe.interfaces import Geometry
from bendoframe.interfaces.hookspecs import hookimpl

#: Where the walls meet.
CLOSES_AT = 0.9


class ClosingGap(Geometry):
    """h0 = 1 - (x / 0.9)^2: the undeformed walls meet at x = 0.9."""

    name = "closing-gap"

    def h0(self, x, derivative=0):
        x = np.asarray(x)
        a = 1.0 / CLOSES_AT**2
        return {0: 1.0 - a * x**2, 1: -2.0 * a * x, 2: -2.0 * a + 0.0 * x}.get(derivative, 0.0 * x)


@hookimpl
def bendoframe_register_geometries(registry):
    registry.add(ClosingGap)
