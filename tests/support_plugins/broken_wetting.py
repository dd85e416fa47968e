"""A wetting law that breaks down after t = 0.01 (returns NaN): for failure handling tests."""

from bendoframe.interfaces import MeniscusState, WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl


class BreaksDown(WettingLaw):
    """-nu / h until t = 0.01, then NaN."""

    name = "breaks-down"

    def pressure(self, state: MeniscusState):
        return float("nan") if state.t.real > 0.01 else -state.bendability / state.h


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(BreaksDown)
