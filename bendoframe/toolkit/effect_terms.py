"""The terms a model's effects contribute, sorted by kind once, for a discretiser to add.

A discretiser holds an :class:`EffectTerms` only when the model lists effects
(``EffectTerms.of(model)`` is ``None`` otherwise), and calls each method only for a kind
some effect provides, so the paper's model never reaches this module.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import DropState, Effect, Side
from bendoframe.interfaces.model import Model


class EffectTerms:
    """The model's effects, grouped by the term each contributes (see :mod:`~bendoframe.interfaces.effect`)."""

    def __init__(self, model: Model) -> None:
        self.model = model
        self.body: list[Effect] = [e for e in model.effects if e.provides("body_force")]
        self.loss: list[Effect] = [e for e in model.effects if e.provides("meniscus_loss")]
        self.shear: list[Effect] = [e for e in model.effects if e.provides("shear_jump")]
        self.events = [ev for e in model.effects if e.provides("events") for ev in e.events()]

    @classmethod
    def of(cls, model: Model) -> EffectTerms | None:
        """The terms of ``model``'s effects, or ``None`` when it has none."""
        return cls(model) if model.effects else None

    def state(self, t: float, x_minus, x_plus, h_minus, h_plus, volume) -> DropState:
        """The :class:`DropState` the effects see."""
        return DropState(
            t=t,
            x_minus=x_minus,
            x_plus=x_plus,
            h_minus=h_minus,
            h_plus=h_plus,
            volume=volume,
            initial_volume=self.model.volume,
            bendability=self.model.bendability,
        )

    def state_rows(self, t: np.ndarray, x_minus, x_plus, h_minus, h_plus, volume, initial_volume: np.ndarray,
                   bendability: np.ndarray) -> DropState:
        """The :class:`DropState` of many rows at once (each number an array, one entry per
        row: the cases of a batch), for effects that declare ``batched``."""
        return DropState(t=t, x_minus=x_minus, x_plus=x_plus, h_minus=h_minus, h_plus=h_plus, volume=volume,
                         initial_volume=initial_volume, bendability=bendability)

    def body_force(self, state: DropState, x: np.ndarray) -> np.ndarray:
        """The summed body-force gradient G at positions ``x``."""
        total = self.body[0].body_force(state, x)
        for effect in self.body[1:]:
            total = total + effect.body_force(state, x)
        return total

    def losses(self, state: DropState) -> tuple[complex, complex]:
        """The summed volume loss rates ``(e_-, e_+)`` at the two menisci."""
        e_minus = sum(e.meniscus_loss(Side.MINUS, state) for e in self.loss)
        e_plus = sum(e.meniscus_loss(Side.PLUS, state) for e in self.loss)
        return e_minus, e_plus

    def jumps(self, state: DropState) -> tuple[complex, complex]:
        """The summed shear jumps ``([w_xxx] at x_-, [w_xxx] at x_+)``."""
        j_minus = sum(e.shear_jump(Side.MINUS, state) for e in self.shear)
        j_plus = sum(e.shear_jump(Side.PLUS, state) for e in self.shear)
        return j_minus, j_plus


def jumped_conditions(R_minus, r_minus, R_plus, r_plus, j_minus, j_plus):
    """The transported end conditions with a shear jump at each meniscus.

    The dry cubic now continues from the drop-side values ``c`` plus the jump in w_xxx,
    ``c_dry = c -/+ j e_4`` at x_- / x_+ (the jump is w_xxx(x+) - w_xxx(x-) in x), so an
    end condition ``R @ c_dry = r`` becomes ``R @ c = r +/- R[:, 3] j``.
    """
    return r_minus + R_minus[:, 3] * j_minus, r_plus - R_plus[:, 3] * j_plus


def dry_side(
    c_minus: np.ndarray, c_plus: np.ndarray, j_minus, j_plus
) -> tuple[np.ndarray, np.ndarray]:
    """The dry-side meniscus values (w, w', w'', w''') from the drop-side ones and the jumps."""
    c_minus, c_plus = np.array(c_minus, copy=True), np.array(c_plus, copy=True)
    c_minus[3] = c_minus[3] - j_minus
    c_plus[3] = c_plus[3] + j_plus
    return c_minus, c_plus
