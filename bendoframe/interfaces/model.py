"""The assembled model: the plugins a scene names, with the drops and the bendability."""

from __future__ import annotations

from dataclasses import dataclass, field

from bendoframe.interfaces.effect import Effect
from bendoframe.interfaces.geometry import Geometry
from bendoframe.interfaces.params import PluginConfigError
from bendoframe.interfaces.support import BeamSupport, SupportConditions, check_well_posed
from bendoframe.interfaces.wetting import WettingLaw


@dataclass(frozen=True)
class DropAt:
    """One drop at t = 0: its length V_hat = x_+(0) - x_-(0) in the undeformed channel (its
    volume in units of H0 L) and where its front meniscus starts."""

    volume: float
    x_plus0: float

    @property
    def x_minus0(self) -> float:
        """Where its rear meniscus starts."""
        return self.x_plus0 - self.volume


@dataclass(frozen=True, kw_only=True)
class Model:
    """Everything a discretiser needs to know about the physics of one run.

    Parameters
    ----------
    bendability
        nu = L^4 gamma cos(theta) / (H0^2 B); positive wets, negative does not.
    volume, x_plus0
        One drop: V_hat = x_+(0) - x_-(0), its length in the undeformed parallel channel,
        and the initial position of the meniscus nearer x = 1.
    train
        Several drops on the one strip instead, ordered along it (:class:`DropAt`, the rear
        drop first); then ``volume`` and ``x_plus0`` are left out (a train of one sets them).
    """

    bendability: float
    volume: float | None = None
    x_plus0: float | None = None
    train: tuple[DropAt, ...] = ()
    support: BeamSupport
    geometry: Geometry
    wetting: WettingLaw
    effects: tuple[Effect, ...] = ()
    conditions: SupportConditions = field(init=False, repr=False)
    #: Every drop at t = 0, in order along the strip (one for a single drop).
    drops: tuple[DropAt, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.train and (self.volume is not None or self.x_plus0 is not None):
            raise ValueError("a model holds one drop (volume, x_plus0) or a train, not both")
        drops = self.train or (DropAt(self.volume, self.x_plus0),)
        object.__setattr__(self, "drops", tuple(drops))
        if len(self.train) == 1:  # a train of one is one drop, as every scheme builds it
            object.__setattr__(self, "volume", self.train[0].volume)
            object.__setattr__(self, "x_plus0", self.train[0].x_plus0)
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
    def is_train(self) -> bool:
        """True when the strip carries more than one drop."""
        return len(self.drops) > 1

    @property
    def x_minus0(self) -> float:
        """The initial position of the (single) drop's meniscus nearer x = 0."""
        return self.x_plus0 - self.volume
