"""A prescribed rate of volume loss at the menisci (built-in effect ``evaporation``).

The drop loses volume at the rate E = -dV/dt (units 2 H0 w L / tau_c), a fraction f
through the front meniscus and 1 - f through the rear. A meniscus losing e per unit time
moves relative to the liquid by e / h into the drop (eq. S18, E:KBC, amended):

    h dx_-/dt = q + e_-,     h dx_+/dt = q - e_+,     so dV/dt = -(e_- + e_+) = -E.

The run ends with status ``evaporated`` when V falls to ``end_fraction`` of V(0) (the
drop length then goes to zero and the model's stiffness grows like l^-6).
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from bendoframe.interfaces import DropState, Effect, EffectEvent, PluginParams, Side
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.interfaces.status import Status


class EvaporationParams(PluginParams):
    rate: float = Field(ge=0.0, description="E = -dV_hat/dt_hat, the volume lost per unit time")
    front_fraction: float = Field(0.5, ge=0.0, le=1.0, description="the part of E lost at x_+")
    end_fraction: float = Field(
        0.05,
        gt=0.0,
        lt=1.0,
        description="status 'evaporated' once V_hat is this fraction of V_hat(0)",
    )


class Evaporation(Effect):
    """Volume loss at a prescribed rate E through the menisci; the drop may evaporate."""

    name = "evaporation"
    Params = EvaporationParams
    batched = True  # one loss per row, the event on each row's volume

    def meniscus_loss(self, side: Side, state: DropState):
        f = self.params.front_fraction
        return np.full(np.shape(state.volume), self.params.rate * (f if side is Side.PLUS else 1.0 - f))

    def events(self) -> list[EffectEvent]:
        end = self.params.end_fraction
        return [EffectEvent(Status.EVAPORATED, lambda s: s.volume - end * s.initial_volume)]


@hookimpl
def bendoframe_register_effects(registry):
    registry.add(Evaporation)
