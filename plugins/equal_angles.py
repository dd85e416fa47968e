"""The paper's wetting law: the same, constant contact angle at both menisci."""

import numpy as np

from bendoframe.interfaces import MeniscusState, WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl


class EqualAngles(WettingLaw):
    """Laplace pressure -gamma cos(theta) / h at both menisci: w_xxxx = -nu / h (eq. S17)."""

    name = "equal-angles"
    batched = True  # pressures is a formula in the arrays, nu one per row or one for all

    def pressure(self, state: MeniscusState) -> float:
        return -state.bendability / state.h

    def pressures(self, side, t, x, h, h_x, bendability, mode=None) -> np.ndarray:
        return -bendability / np.asarray(h)


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(EqualAngles)
