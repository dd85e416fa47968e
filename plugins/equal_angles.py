"""The paper's wetting law: the same, constant contact angle at both menisci."""

from bendoframe.interfaces import MeniscusState, WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl


class EqualAngles(WettingLaw):
    """Laplace pressure -gamma cos(theta) / h at both menisci: w_xxxx = -nu / h (eq. S17)."""

    name = "equal-angles"

    def pressure(self, state: MeniscusState) -> float:
        return -state.bendability / state.h


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(EqualAngles)
