"""An elastically supported far end: translational and rotational springs at x = 1.

A worked third-party plugin for bendoframe (see ``docs/plugin_guide.md``). The strip is
clamped at x = 0 as in the paper (supplement eq. ``E:BC_base``); at x = 1 it rests on a
translational spring of stiffness ``k_t`` (force per unit deflection and width) and a
rotational spring of stiffness ``k_r`` (moment per unit rotation and width). The energy

    E = int_0^L (B/2) w_xx^2 dx + (k_t/2) w(L)^2 + (k_r/2) w_x(L)^2 - int p w dx

is stationary when B w_xxxx = p and, at x = L,

    B w_xx + k_r w_x = 0,        B w_xxx - k_t w = 0.

Scaled with L and H0 (w = H0 w_hat, x = L x_hat) the stiffnesses enter only as

    K_t = k_t L^3 / B,        K_r = k_r L / B,

so zero springs are the paper's free end (w_xx = w_xxx = 0) and K_t -> infinity pins it.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from bendoframe.interfaces import (
    DEFLECTION,
    MOMENT,
    SHEAR,
    SLOPE,
    BeamSupport,
    EndConditions,
    PluginParams,
    SupportConditions,
)
from bendoframe.interfaces.hookspecs import hookimpl

__version__ = "0.1.0"


class SpringParams(PluginParams):
    """The two spring stiffnesses at x = 1, scaled with the strip's bending stiffness."""

    k_translation: float = Field(
        0.0,
        ge=0.0,
        le=1e8,
        examples=[10.0],
        description="K_t = k_t L^3 / B, translational spring at x = 1 (0: free, large: pinned)",
    )
    k_rotation: float = Field(
        0.0,
        ge=0.0,
        le=1e8,
        examples=[2.0],
        description="K_r = k_r L / B, rotational spring at x = 1 (0: no moment, large: no slope)",
    )


class SpringSupport(BeamSupport):
    """Clamped at x = 0; springs at x = 1: w_xx + K_r w_x = 0 and w_xxx - K_t w = 0."""

    name = "spring-support"
    Params = SpringParams

    def conditions(self) -> SupportConditions:
        k_t, k_r = self.params.k_translation, self.params.k_rotation
        return SupportConditions(
            at_0=EndConditions(np.array([DEFLECTION, SLOPE])),
            at_1=EndConditions(np.array([MOMENT + k_r * SLOPE, SHEAR - k_t * DEFLECTION])),
        )


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(SpringSupport)
