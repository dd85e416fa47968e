"""What a discretiser can carry beyond the paper's model, declared once and checked against a model.

A scheme that has no terms for an effect, or cannot hold a meniscus pinned, would otherwise
run the scene without that physics and return a wrong answer without a word; the core
checks every model against its discretiser's :class:`Capabilities` before it is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from bendoframe.interfaces.effect import TERMS
from bendoframe.interfaces.model import Model
from bendoframe.interfaces.pinning import PinningLaw


@dataclass(frozen=True)
class Capabilities:
    """The physics a discretiser's systems carry besides the paper's equations.

    Parameters
    ----------
    effect_terms
        The kinds of effect term (:data:`~bendoframe.interfaces.effect.TERMS`) the scheme adds.
    pinning
        True when a meniscus can be held still (a :class:`~bendoframe.interfaces.PinningLaw`).
    wetting_laws
        The wetting laws, by registry name, the scheme is derived for (``None``: any law
        that gives a pressure, eq. S17).
    trains
        True when the scheme carries several drops on one strip (``[[drops]]``).
    train_physics
        True when, in a train, effects and a pinning law act on every drop (else a train
        runs the paper's model only).
    """

    effect_terms: frozenset[str] = field(default_factory=frozenset)
    pinning: bool = False
    wetting_laws: frozenset[str] | None = None
    trains: bool = False
    train_physics: bool = False

    def __post_init__(self) -> None:
        unknown = set(self.effect_terms) - set(TERMS)
        if unknown:
            raise ValueError(f"unknown effect terms {sorted(unknown)}; known: {', '.join(TERMS)}")

    def refusal(self, model: Model, scheme: str) -> str | None:
        """Why the discretiser ``scheme`` cannot run ``model`` (naming both), or ``None``."""
        law = model.wetting.name
        if model.is_train and not self.trains:
            return f"{scheme!r} runs one drop, not a train of {len(model.drops)} (drops)"
        if model.is_train and not self.train_physics and (model.effects or isinstance(model.wetting, PinningLaw)):
            return (f"{scheme!r} runs a train of drops with the paper's model only: no physics.effects and "
                    f"no pinning physics.wetting")
        if self.wetting_laws is not None and law not in self.wetting_laws:
            allowed = ", ".join(sorted(self.wetting_laws))
            return f"{scheme!r} is derived for physics.wetting = {allowed}, not {law!r}"
        if isinstance(model.wetting, PinningLaw) and not self.pinning:
            return f"{scheme!r} cannot hold a meniscus pinned, which physics.wetting = {law!r} needs"
        for effect in model.effects:
            missing = [t for t in TERMS if effect.provides(t) and t not in self.effect_terms]
            if missing:
                return (f"{scheme!r} has no {', '.join(missing)} terms, which physics.effects "
                        f"{effect.name!r} contributes")
        return None

    @classmethod
    def everything(cls, trains: bool = False) -> Capabilities:
        """Every effect term and pinning, with any wetting law (and trains of drops, if asked)."""
        return cls(effect_terms=frozenset(TERMS), pinning=True, trains=trains)
