"""Laboratory quantities and the dimensionless groups the paper derives from them.

    B     = E b^3 / 12                           bending stiffness per unit width
    nu    = L^4 gamma cos(theta) / (H0^2 B)      bendability (> 0 wets)
    V_hat = V / (2 H0 w L)                       drop length over strip length
    tau_c = mu L^2 / (|gamma cos(theta)| H0)     capillary time
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field, model_validator


class Laboratory(BaseModel):
    """A channel and drop in SI units (drop volume in microlitres, angle in degrees)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)

    youngs_modulus: float = Field(gt=0.0, description="E of the strips, Pa")
    strip_thickness: float = Field(gt=0.0, description="b, m")
    wall_separation: float = Field(gt=0.0, description="2 H0, the undeformed gap, m")
    length: float = Field(gt=0.0, description="L, free length of the strips, m")
    width: float = Field(gt=0.0, description="w, strip width, m")
    viscosity: float = Field(gt=0.0, description="mu of the drop, Pa s")
    surface_tension: float = Field(gt=0.0, description="gamma, N/m")
    contact_angle: float = Field(ge=0.0, le=180.0, description="theta, degrees")
    drop_volume: float = Field(gt=0.0, description="V, microlitres")

    @model_validator(mode="after")
    def _not_neutral(self) -> Laboratory:
        if abs(self.cos_theta) < 1e-12:
            raise ValueError("laboratory.contact_angle = 90 degrees: no capillary pressure, tau_c is infinite")
        return self

    @property
    def cos_theta(self) -> float:
        return math.cos(math.radians(self.contact_angle))

    @property
    def half_gap(self) -> float:
        """H0, m."""
        return self.wall_separation / 2.0

    @property
    def bending_stiffness(self) -> float:
        """B = E b^3 / 12, N m."""
        return self.youngs_modulus * self.strip_thickness**3 / 12.0

    @property
    def bendability(self) -> float:
        """nu = L^4 gamma cos(theta) / (H0^2 B)."""
        return self.length**4 * self.surface_tension * self.cos_theta / (self.half_gap**2 * self.bending_stiffness)

    @property
    def relative_volume(self) -> float:
        """V_hat: the length the drop fills in the undeformed channel, over L."""
        return self.drop_volume * 1e-9 / (self.wall_separation * self.width * self.length)

    @property
    def capillary_time(self) -> float:
        """tau_c = mu L^2 / (|gamma cos(theta)| H0), s."""
        return self.viscosity * self.length**2 / (abs(self.surface_tension * self.cos_theta) * self.half_gap)

    def derived(self) -> dict[str, float]:
        """The dimensionless groups and scales, for results and summaries."""
        return {
            "bendability": self.bendability,
            "relative_volume": self.relative_volume,
            "capillary_time_s": self.capillary_time,
            "bending_stiffness_N_m": self.bending_stiffness,
        }
