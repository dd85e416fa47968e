"""Laboratory quantities and the dimensionless groups the paper derives from them.

    B     = E b^3 / 12                           bending stiffness per unit width
    nu    = L^4 gamma cos(theta) / (H0^2 B)      bendability (> 0 wets)
    V_hat = V / (2 H0 w L)                       drop length over strip length
    tau_c = mu L^2 / (|gamma cos(theta)| H0)     capillary time

Each field is a number in its own unit or a string with units (``"27 mm"``, read by pint:
:mod:`bendoframe.scenes.units`). The drop is given by its pipetted volume, by its measured length
in the channel (``drop_length``: V_hat = drop_length / L), or by ``drop.volume`` (V_hat
itself); each drop of a train by its own volume (``drops.N.volume``, read as ``drop_volume`` is). A channel whose nu or V_hat is far outside any experiment is refused with a
guess at the unit mistake (:mod:`bendoframe.scenes.lab_plausibility`).
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from .lab_plausibility import check_plausible
from .units import to_unit

#: field -> (unit of a bare number, what it is): the dimension check of each field
UNITS = {
    "youngs_modulus": ("Pa", "a pressure"),
    "strip_thickness": ("m", "a length"),
    "wall_separation": ("m", "a length"),
    "length": ("m", "a length"),
    "width": ("m", "a length"),
    "viscosity": ("Pa*s", "a viscosity"),
    "surface_tension": ("N/m", "a surface tension"),
    "contact_angle": ("degree", "an angle"),
    "drop_volume": ("uL", "a volume"),
    "drop_length": ("m", "a length"),
}


class Laboratory(BaseModel):
    """A channel and drop in SI units (drop volume in microlitres, angle in degrees), or strings with units."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)

    youngs_modulus: float = Field(gt=0.0, description="E of the strips, Pa (or e.g. '63 GPa')")
    strip_thickness: float = Field(gt=0.0, description="b, m (or e.g. '180 um')")
    wall_separation: float = Field(gt=0.0, description="2 H0, the undeformed gap, m (or '430 um')")
    length: float = Field(gt=0.0, description="L, free length of the strips, m (or '27 mm')")
    width: float = Field(gt=0.0, description="w, strip width, m (or '5 mm')")
    viscosity: float = Field(gt=0.0, description="mu of the drop, Pa s (or '48 mPa s')")
    surface_tension: float = Field(gt=0.0, description="gamma, N/m (or '22 mN/m')")
    contact_angle: float = Field(ge=0.0, le=180.0, description="theta, degrees (or '0 deg')")
    drop_volume: float | None = Field(default=None, gt=0.0, description="V, microlitres (or '15 uL')")
    drop_length: float | None = Field(
        default=None, gt=0.0, description="the drop's measured length in the channel, m (instead of V)"
    )

    @field_validator(*UNITS, mode="before")
    @classmethod
    def _quantity(cls, value: Any, info: ValidationInfo) -> Any:
        if value is None and info.field_name in ("drop_volume", "drop_length"):
            return None
        unit, what = UNITS[info.field_name]
        return to_unit(value, unit, what, f"laboratory.{info.field_name}")

    @model_validator(mode="after")
    def _consistent(self) -> Laboratory:
        if abs(self.cos_theta) < 1e-12:
            raise ValueError("laboratory.contact_angle = 90 degrees: no capillary pressure, tau_c is infinite")
        if self.drop_volume is not None and self.drop_length is not None:
            raise ValueError("laboratory: give drop_volume or drop_length, not both")
        check_plausible(self)
        return self

    @property
    def cos_theta(self) -> float:
        return math.cos(math.radians(self.contact_angle))

    @property
    def half_gap(self) -> float:
        """H0, m."""
        return self.wall_separation / 2.0

    @property
    def bendability(self) -> float:
        """nu = L^4 gamma cos(theta) / (H0^2 B), computed through logarithms so that no
        power overflows: an absurd input gives an absurd (or infinite) nu, refused later."""
        log_nu = (4 * math.log(self.length) + math.log(self.surface_tension)
                  - 2 * math.log(self.half_gap) - math.log(self.bending_stiffness))
        magnitude = math.exp(log_nu) if log_nu < 709.0 else math.inf
        return math.copysign(magnitude * abs(self.cos_theta), self.cos_theta)

    @property
    def bending_stiffness(self) -> float:
        """B = E b^3 / 12, N m (through logarithms: no overflow or underflow)."""
        log_b = math.log(self.youngs_modulus) + 3 * math.log(self.strip_thickness) - math.log(12.0)
        return math.exp(min(max(log_b, -740.0), 709.0))

    @property
    def relative_volume(self) -> float | None:
        """V_hat: the length the drop fills in the undeformed channel, over L (``None`` when
        the scene gives ``drop.volume`` instead)."""
        if self.drop_length is not None:
            return self.drop_length / self.length
        if self.drop_volume is None:
            return None
        return self.relative_volume_of(self.drop_volume)

    def relative_volume_of(self, volume: float) -> float:
        """V_hat = V / (2 H0 w L) of a drop of ``volume`` microlitres in this channel (each drop
        of a train, ``[[drops]]``), computed through logarithms: no underflow or overflow."""
        return math.exp(math.log(volume * 1e-9) - math.log(self.wall_separation)
                        - math.log(self.width) - math.log(self.length))

    @property
    def capillary_time(self) -> float:
        """tau_c = mu L^2 / (|gamma cos(theta)| H0), s."""
        log_tau = (math.log(self.viscosity) + 2 * math.log(self.length)
                   - math.log(abs(self.surface_tension * self.cos_theta)) - math.log(self.half_gap))
        return math.exp(log_tau) if log_tau < 709.0 else math.inf

    def derived(self) -> dict[str, float]:
        """The dimensionless groups and scales, for results and summaries."""
        out = {
            "bendability": self.bendability,
            "capillary_time_s": self.capillary_time,
            "bending_stiffness_N_m": self.bending_stiffness,
        }
        if self.relative_volume is not None:
            out["relative_volume"] = self.relative_volume
        return out
