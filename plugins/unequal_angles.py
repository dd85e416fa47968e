"""Different static contact angles at the two menisci (built-in plugin ``unequal-angles``).

The Laplace pressure at a meniscus is -gamma cos(theta_+-) / h; with the bendability
nu = L^4 gamma cos(theta_ref) / (H0^2 B) defined at a stated reference angle,

    w_xxxx = -nu (cos theta_+- / cos theta_ref) / h      at x = x_+-   (eq. S17 generalised).

With theta_- = theta_+ = theta_ref this is exactly ``equal-angles``. nu and cos(theta_ref)
must have the same sign (nu is defined with it).
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, model_validator

from bendoframe.interfaces import MeniscusState, PluginParams, Side, WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.toolkit.contact_angles import check_reference, cos_ratio


class UnequalAnglesParams(PluginParams):
    theta_minus: float = Field(
        ge=0.0, le=180.0, description="static contact angle at x_- (rear), degrees"
    )
    theta_plus: float = Field(
        ge=0.0, le=180.0, description="static contact angle at x_+ (front), degrees"
    )
    theta_ref: float = Field(ge=0.0, le=180.0, description="the angle nu is defined with, degrees")

    @model_validator(mode="after")
    def _reference(self) -> UnequalAnglesParams:
        check_reference(self.theta_ref)
        return self


class UnequalAngles(WettingLaw):
    """Laplace pressure -nu (cos theta_+- / cos theta_ref) / h, a different angle at each meniscus."""

    name = "unequal-angles"
    batched = True  # pressures is a formula in the arrays, nu one per row or one for all
    Params = UnequalAnglesParams

    def __init__(self, params: UnequalAnglesParams | None = None) -> None:
        super().__init__(params)
        p = self.params
        self.ratio = {
            Side.MINUS: cos_ratio(p.theta_minus, p.theta_ref),
            Side.PLUS: cos_ratio(p.theta_plus, p.theta_ref),
        }

    def pressure(self, state: MeniscusState) -> float:
        return -state.bendability * self.ratio[state.side] / state.h

    def pressures(self, side, t, x, h, h_x, bendability, mode=None) -> np.ndarray:
        return -bendability * self.ratio[side] / np.asarray(h)


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(UnequalAngles)
