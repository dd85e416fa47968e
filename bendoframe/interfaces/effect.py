"""Effects: physics beyond the paper's model, present only where a scene names them.

An effect contributes terms of up to four kinds; a discretiser asks each effect of the
model which kinds it provides (:meth:`Effect.provides`) once, when it is built, and adds
only those terms, so a model without effects runs the paper's equations untouched.

* ``body_force``: a pressure gradient ``G`` along the channel added to the lubrication
  flux, ``q = -h^3 (p_x - G) / (3 |nu|)`` (eq. S13, ``E:Eq_wetted``, with a body force; ``G > 0`` drives
  the liquid towards the free end). The kinematic conditions (eq. S18, ``E:KBC``) use the same flux.
* ``meniscus_loss``: a volume sink ``e`` at a meniscus (volume per unit time, units of
  H0 L / tau_c per unit width): the meniscus recedes into the drop by ``e / h`` faster
  than the liquid moves, so ``dV/dt = -(e_- + e_+)``.
* ``shear_jump``: a jump ``[w_xxx]`` across a meniscus (a line force on the strip):
  the dry cubic continues from the drop-side values plus this jump (eq. S16, ``E:BC_continuity``, amended),
  which changes the right-hand side of the transported end conditions.
* ``events``: terminal events with their own statuses (``evaporated``).

Every term receives the current :class:`DropState`, which holds the time and may hold
complex numbers (the Jacobian is taken by complex step), so terms must be holomorphic
in the state: no ``abs``, no ``float()``, no ``max`` on state-dependent values.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from bendoframe.interfaces.params import Plugin
from bendoframe.interfaces.status import Status
from bendoframe.interfaces.wetting import Side

#: The kinds of term an effect may contribute, by the name of the method that gives it.
TERMS = ("body_force", "meniscus_loss", "shear_jump", "events")


@dataclass(frozen=True)
class DropState:
    """What an effect sees: the time, the menisci, the gaps there and the drop volume.

    The positions and gaps are complex while the Jacobian is being differentiated.
    """

    t: float
    x_minus: complex
    x_plus: complex
    h_minus: complex
    h_plus: complex
    volume: complex
    initial_volume: float
    bendability: float


@dataclass(frozen=True)
class EffectEvent:
    """A terminal event: the run ends with ``status`` where ``g(state)`` falls through zero."""

    status: Status
    g: Callable[[DropState], float]


class Effect(Plugin):
    """An extra physical effect; a discretiser adds the terms it :meth:`provides`."""

    #: True when the effect's terms take a :class:`DropState` whose numbers (``t``, the
    #: menisci, their gaps, the volumes and ``bendability``) are arrays, one entry per row
    #: (the cases of a batch of runs, one nu each), with ``x`` of shape (rows, m) for
    #: :meth:`body_force`, and give one value per row (per row and position): then runs of
    #: a scheme that evaluates many cases at once can be advanced together with it.
    batched: ClassVar[bool] = False

    def provides(self, term: str) -> bool:
        """True when this effect overrides the method named ``term`` (one of :data:`TERMS`)."""
        if term not in TERMS:
            raise ValueError(f"unknown effect term {term!r}; known: {', '.join(TERMS)}")
        return getattr(type(self), term) is not getattr(Effect, term)

    def check(self, bendability: float) -> None:
        """Raise :class:`PluginConfigError` (naming the parameter) if the effect cannot act at this nu."""

    def body_force(self, state: DropState, x: np.ndarray) -> np.ndarray:
        """The body-force pressure gradient ``G`` at positions ``x`` in the drop (pressure
        units B H0 / L^4 per length L)."""
        raise NotImplementedError

    def meniscus_loss(self, side: Side, state: DropState) -> complex:
        """The volume lost per unit time through the meniscus ``side`` (>= 0 evaporates)."""
        raise NotImplementedError

    def shear_jump(self, side: Side, state: DropState) -> complex:
        """The jump ``w_xxx(x_m+) - w_xxx(x_m-)`` across the meniscus ``side``."""
        raise NotImplementedError

    def events(self) -> list[EffectEvent]:
        """Terminal events this effect adds to the run."""
        raise NotImplementedError
