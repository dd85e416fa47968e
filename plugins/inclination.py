"""A tilted channel: gravity along the strips (built-in effect ``inclination``).

With the channel tilted by beta (beta > 0 lowers the free end), the component of gravity
along the channel adds a body force to the lubrication flux (eq. S13, E:Eq_wetted):

    h_t = (1 / 3|nu|) d/dx [ h^3 (h_xxxxx - G) ],   G = |nu| Bo sin(beta),

with the Bond number Bo = rho g H0 L / (gamma |cos theta|) (pressure scale B H0 / L^4).
A rigid channel then drains at the Poiseuille speed Bo sin(beta) / 3 (units L / tau_c);
for a small drop the supplement's eq. S43 for dx_+/dt gains it:
dx_+/dt = |nu| V x_+^2 / 6 + Bo sin(beta) / 3. The gravity across the gap (Bond number
rho g H0^2 / gamma) and the strip's own weight stay neglected, as in the supplement.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from bendoframe.interfaces import DropState, Effect, PluginConfigError, PluginParams
from bendoframe.interfaces.hookspecs import hookimpl


class InclinationParams(PluginParams):
    bond: float = Field(ge=0.0, description="Bo = rho g H0 L / (gamma |cos theta|)")
    angle: float = Field(ge=-90.0, le=90.0, description="beta, degrees; > 0 lowers the free end")


class Inclination(Effect):
    """Gravity along a tilted channel: a body force G = |nu| Bo sin(beta) in the flux."""

    name = "inclination"
    Params = InclinationParams
    batched = True  # G per row: |nu| of each row's case

    def check(self, bendability: float) -> None:
        if bendability == 0.0:
            raise PluginConfigError(
                "effect inclination: physics.bendability = 0 has no pressure scale; give nu != 0"
            )

    def body_force(self, state: DropState, x: np.ndarray) -> np.ndarray:
        g = np.abs(state.bendability) * self.params.bond * math.sin(math.radians(self.params.angle))
        return np.asarray(g)[..., None] * np.ones(np.shape(x))  # one G per row of x


@hookimpl
def bendoframe_register_effects(registry):
    registry.add(Inclination)
