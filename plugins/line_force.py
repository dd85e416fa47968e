"""The surface-tension line force of each meniscus on the strip (built-in effect ``line-force``).

Where a meniscus meets the strip, surface tension pulls the strip towards the other one
with gamma sin(theta) per unit width, whatever the wettability. The supplement neglects it
(above eq. S9) because its ratio to the pressure force is lambda = H0 tan(theta) / L < 0.05
(Taroni & Vella, JFM 2012). As a point load it is a jump in shear force (eq. S16, E:BC_continuity, amended):

    [w_xxx] across x_+- = -nu lambda = -gamma sin(theta) L^3 / (B H0).

For a small drop this adds 2 lambda to V in the supplement's speed:
dx_+/dt = |nu| (V + 2 lambda) x_+^2 / 6.
"""

from __future__ import annotations

from pydantic import Field

from bendoframe.interfaces import DropState, Effect, PluginConfigError, PluginParams, Side
from bendoframe.interfaces.hookspecs import hookimpl


class LineForceParams(PluginParams):
    ratio: float = Field(
        ge=-1.0,
        le=1.0,
        description="lambda = H0 tan(theta) / L (same sign as nu: tan and cos share it)",
    )


class LineForce(Effect):
    """The meniscus line force gamma sin(theta): a jump -nu lambda in w_xxx at each meniscus."""

    name = "line-force"
    Params = LineForceParams
    batched = True  # -nu lambda per row: each row's case its own nu

    def check(self, bendability: float) -> None:
        if bendability * self.params.ratio < 0.0:
            raise PluginConfigError(
                f"effect line-force: ratio = {self.params.ratio} must have the sign of "
                f"physics.bendability = {bendability} (tan(theta) and cos(theta) share a sign)"
            )

    def shear_jump(self, side: Side, state: DropState) -> float:
        return -state.bendability * self.params.ratio


@hookimpl
def bendoframe_register_effects(registry):
    registry.add(LineForce)
