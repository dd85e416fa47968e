"""The check a state passes before a run reports how it ended: one a drop can have.

A status (an end reached, the walls touching, rest, ``t_end``) is a claim about the state it
was reached in. A state the equations cannot hold makes the claim wrong, however the step
that led there was accepted: an absolute tolerance far above the drop's length lets the
rear meniscus pass the front one, and a step accepted at such a tolerance can put the walls
through each other. Such a run ends ``failed``, with the reason and the path so far.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import Status, System


def implausible(system: System, y: np.ndarray, status: Status | None, touch_gap: float) -> str | None:
    """Why ``y`` is not a state a drop can have when the run ends ``status`` (``None``: where
    it goes on, a drop merging or leaving), or ``None``.

    * every entry of the state, every meniscus and the smallest gap are finite;
    * every drop has x_- < x_+ (a positive length: its volume is the integral of h over it);
    * the smallest half-gap is >= 0, unless the walls touched: ``walls_touch`` is located at
      h = ``touch_gap`` (eq. S12's walls meet at h = 0), so a gap below -``touch_gap`` at a
      touch is not one: the walls have crossed.
    """
    if not np.all(np.isfinite(y)):
        return "the state is not finite"
    menisci = np.asarray(system.drop_menisci(y), dtype=float)
    if not np.all(np.isfinite(menisci)):
        return "a meniscus position is not finite"
    for label, (x_minus, x_plus) in zip(system.labels, menisci, strict=True):
        if not x_minus < x_plus:
            drop = "the drop" if len(menisci) == 1 else f"drop {label}"
            return f"{drop} has x_- = {x_minus:.6g} >= x_+ = {x_plus:.6g}: its menisci have crossed"
    gap, where = system.min_gap(y)
    if not np.isfinite(gap):
        return "the smallest half-gap is not finite"
    floor = -touch_gap if status is Status.WALLS_TOUCH else 0.0
    if gap < floor:
        return (f"the smallest half-gap is {gap:.3g} at x = {where:.3g}, below {floor:g}: "
                "the walls have crossed")
    return None
