"""The assembled model: the plugins a scene names, with the drop and the bendability."""

from __future__ import annotations

from dataclasses import dataclass, field

from bendoframe.interfaces.effect import Effect
from bendoframe.interfaces.geometry import Geometry
from bendoframe.interfaces.params import PluginConfigError
from bendoframe.interfaces.support import BeamSupport, SupportConditions, check_well_posed
from bendoframe.interfaces.wetting import WettingLaw


@dataclass(frozen=True)
class Model:
    """Everything a discretiser needs to know about the physics of one run.

    Parameters
    ----------
    bendability
        nu = L^4 gamma cos(theta) / (H0^2 B); positive wets, negative does not.
    volume
        V_hat = x_+(0) - x_-(0), the drop length in the undeformed parallel channel.
    x_plus0
        The initial position of the meniscus nearer the free end.
    """

    bendability: float
    volume: float
    x_plus0: float
    support: BeamSupport
    geometry: Geometry
    wetting: WettingLaw
    effects: tuple[Effect, ...] = ()
    conditions: SupportConditions = field(init=False, repr=False)

    def __post_init__(self) -> None:
        conditions = self.support.conditions()
        check_well_posed(conditions)
        object.__setattr__(self, "conditions", conditions)
        for effect in self.effects:  # an effect that cannot act at this nu says so
            effect.check(self.bendability)
        if self.bendability == 0.0 and not self.geometry.is_parallel():
            # Pressures are scaled with B H0 / L^4, so nu = 0 removes the capillary pressure
            # altogether; in a taper the limits nu -> 0+ and nu -> 0- move the drop in
            # opposite directions, so nu = 0 there has no meaning.
            raise PluginConfigError(
                "bendability = 0 (rigid walls) is defined only for a parallel channel; in a "
                "taper the direction depends on the sign of cos(theta): give a small signed nu"
            )

    @property
    def x_minus0(self) -> float:
        """The initial position of the meniscus nearer the clamp."""
        return self.x_plus0 - self.volume
