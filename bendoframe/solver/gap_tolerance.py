"""The integrator's tolerances where a front closes the gap, in a run that asks for an accuracy.

The integrators in balance form measure the balanced rows against one scale, the masses' mean
(:mod:`~bendoframe.solver.balance_norms`): a front whose half-gap has closed to g carries masses
about g times the mean, so at a tolerance rtol its gap is held to rtol / g of itself, and the
rates (the mobility is h^3) and t_X inherit that. At the default's rtol 1e-5, fronts closing to
1e-3 put t_0.7 off by up to 1.3e-4 (27 near-touching points of the accuracy map against runs at
rtol 1e-10), where the spatial error was below 1e-6. A run that asks for an accuracy
(``numerics.accuracy``) therefore takes its steps at its tolerances times g / (1 - g), the gap
over the deflection that closes it, wherever that is below one (and at least :data:`FLOOR`):
the front's gap keeps its relative accuracy, and the 27 points have t_0.7 within 8.6e-6. A run
whose gap stays above one half is untouched; the reference scene's closes to 0.25 in its last
steps, which are taken three times tighter.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import System

#: The smallest factor on the tolerances: a gap of 1e-3 (``run.touch_gap``'s default).
FLOOR = 1e-3


def gap_factor(gap):
    """The factor on rtol and atol at a smallest half-gap ``gap`` (a number, or an array of
    the cases of a batch): g / (1 - g), within [FLOOR, 1]."""
    if np.ndim(gap) == 0:
        return 1.0 if gap >= 0.5 else max(FLOOR, gap / (1.0 - gap))
    gap = np.asarray(gap, dtype=float)
    closing = np.minimum(gap, 0.5)  # no division at g = 1: those gaps take 1 below
    return np.where(gap >= 0.5, 1.0, np.fmax(FLOOR, closing / (1.0 - closing)))


class GapTolerance:
    """Keeps a stepper's tolerances at the scene's ``rtol`` and ``atol`` times :func:`gap_factor`."""

    def __init__(self, rtol: float, atol: float) -> None:
        self.rtol, self.atol = rtol, atol

    def follow(self, stepper, system: System) -> None:
        """Set ``stepper``'s tolerances for the gap of its present state."""
        factor = gap_factor(system.min_gap(stepper.y)[0])
        stepper.retune(self.rtol * factor, self.atol * factor)
