"""Contact-angle hysteresis with pinning (built-in plugin ``hysteresis``).

A meniscus advances at theta_a, recedes at theta_r <= theta_a, and between the two it is
pinned: it holds still while the pressure the drop needs there stays in the window

    p_r = -nu (cos theta_r / cos theta_ref) / h  <=  p  <=  p_a = -nu (cos theta_a / cos theta_ref) / h.

The modes switch at integrator events (:mod:`bendoframe.interfaces.pinnable`); with both menisci pinned
and the drop at rest the run ends with status ``pinned``: the drop is trapped (Bradley,
Hewitt & Vella, Phys. Rev. Fluids 6, 114003, 2021). With theta_a = theta_r = theta_ref it
is ``equal-angles``.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from bendoframe.interfaces import MeniscusState, PinningLaw, PluginParams
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.toolkit.contact_angles import check_reference, cos_ratio


class HysteresisParams(PluginParams):
    theta_advancing: float = Field(
        ge=0.0, le=180.0, description="advancing contact angle theta_a, degrees"
    )
    theta_receding: float = Field(
        ge=0.0, le=180.0, description="receding contact angle theta_r <= theta_a, degrees"
    )
    theta_ref: float = Field(ge=0.0, le=180.0, description="the angle nu is defined with, degrees")
    rest_tolerance: float = Field(
        1e-4,
        gt=0.0,
        lt=1.0,
        description="both pinned: trapped once |p_+ - p_-| < rest_tolerance * |nu|",
    )

    @model_validator(mode="after")
    def _angles(self) -> HysteresisParams:
        if self.theta_receding > self.theta_advancing:
            raise ValueError(
                f"theta_receding = {self.theta_receding} must be <= theta_advancing = {self.theta_advancing}"
            )
        check_reference(self.theta_ref)
        return self


class Hysteresis(PinningLaw):
    """Advancing and receding angles; a meniscus pins while its pressure is between the two."""

    name = "hysteresis"
    Params = HysteresisParams

    def __init__(self, params: HysteresisParams | None = None) -> None:
        super().__init__(params)
        p = self.params
        self.receding = cos_ratio(p.theta_receding, p.theta_ref)
        self.advancing = cos_ratio(p.theta_advancing, p.theta_ref)
        self.rest_tolerance = p.rest_tolerance

    def window(self, state: MeniscusState) -> tuple[complex, complex]:
        scale = -state.bendability / state.h
        return scale * self.receding, scale * self.advancing

    def has_window(self) -> bool:
        return self.params.theta_advancing != self.params.theta_receding


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(Hysteresis)
