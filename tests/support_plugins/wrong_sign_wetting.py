"""A wetting law with the wrong sign for its nu, living only in the test tree.

p = +nu / h: a wetting drop (nu > 0) pushes the walls apart as if it did not wet. The drop
still runs toward the free end (bendotaxis goes the same way for either sign), so only the
check of the pressure's sign refuses it.
"""

import numpy as np

from bendoframe.interfaces import MeniscusState, WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl


class WrongSign(WettingLaw):
    """p = +nu / h: the Laplace pressure of eq. S17 with its sign flipped."""

    name = "wrong-sign"

    def pressure(self, state: MeniscusState):
        return state.bendability / state.h

    def pressures(self, side, t, x, h, h_x, bendability, mode=None):
        return bendability / np.asarray(h)


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(WrongSign)
