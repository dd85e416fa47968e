"""The resolution chosen by error control during a run.

After every accepted step the system says how large its spatial error is
(:meth:`~bendoframe.interfaces.resolution.Resolvable.spatial_error`): the relative error of the
meniscus speeds and of the narrowest gap, and how fast it falls with the resolution. The run
asks for an accuracy: the rates to ``accuracy`` (what t_X and the paths inherit) and the gap
to ``gap_accuracy``. A step whose estimate exceeds either is taken again from its start at the
resolution the estimate's decay says is needed (with a margin); a run whose estimate stays far
below both for a while steps down, so that an easy stretch does not pay for a hard one. A fixed
resolution only records the estimate. (An estimate made only every few steps while it stays far
below misses the growth near touching and near the end: there the error rises by 500 in four
steps.)

The first SETTLE_STEPS steps are neither estimated nor reviewed: the walls start flat, out of
equilibrium (eq. S19), and in that layer the pressure relaxes from a state that no degree
resolves, so its estimates say nothing of the resolution the motion needs. The ten steps cover
t < 1.4e-4 of the reference scene's 0.97, so their share of a reported time's error is
negligible.
Nor are the first steps after drops merge or leave (:meth:`ResolutionControl.settle`): the
strip re-balances at once and the drops it carries relax to it in a layer of their own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bendoframe.interfaces.resolution import Resolvable, SpatialError

#: Accepted steps before the estimate is acted on: the initial layer's.
SETTLE_STEPS = 10
#: Resolution added beyond what the estimate's decay says the target needs, and the least
#: factor a raise multiplies the resolution by (an error that grows as a front closes the
#: gap would otherwise cross the target again a few steps later).
MARGIN, LEAST_RAISE = 2, 1.5
#: Steps down once the estimate has stayed below the targets over this factor ...
STEP_DOWN_BELOW = 1.0 / 64.0
#: ... for this many steps in a row, to the resolution this factor below.
PATIENCE, STEP_DOWN = 8, 0.8
#: At most this many redone steps at one time (then the step is kept at the finest resolution tried).
MAX_REDOS = 3

#: The gap is asked for this multiple of the rates' relative accuracy (at most 1 %): near
#: touching its pressure layer needs far more resolution than the times, and 1e-3 of the gap
#: tells a touch from a near miss except within 1e-3 of the threshold.
GAP_FACTOR, GAP_LOOSEST = 1e3, 1e-2


def gap_accuracy(accuracy: float) -> float:
    """The relative accuracy asked of the narrowest gap when the rates are asked for ``accuracy``."""
    return min(GAP_LOOSEST, GAP_FACTOR * accuracy)


@dataclass(frozen=True)
class Review:
    """The verdict on one accepted step: its estimate, and a new resolution (``None``: keep),
    to take the step again from its start (``redo``) or to go on from its end."""

    error: SpatialError | None
    resolution: int | None = None
    redo: bool = False


class ResolutionControl:
    """Keeps a resolvable system's spatial error within its targets (or, with ``adapt`` false,
    only measures it)."""

    def __init__(self, accuracy: float, gap_accuracy: float, adapt: bool = True) -> None:
        self.accuracy, self.gap_accuracy, self.adapt = accuracy, gap_accuracy, adapt
        self.steps = 0
        self.quiet = 0  # steps in a row well below the targets
        self.redos_at: tuple[float, int] = (-math.inf, 0)
        self.at_limit = False  # a step needed more than the scheme's finest resolution

    def settle(self) -> None:
        """The run goes on in a train that changed (drops merged or left): its first steps are
        a layer, as at t = 0, and are not reviewed."""
        self.steps = self.quiet = 0

    def review(self, system: Resolvable, t_old: float, t: float, y) -> Review:
        """The verdict on the step from ``t_old`` to the accepted state ``y`` at ``t``."""
        if self.settling():
            return Review(None)
        return self.judge(system, t_old, system.spatial_error(t, y))

    def settling(self) -> bool:
        """Count one more accepted step; true while it is one of the layer's, not reviewed."""
        self.steps += 1
        return self.steps <= SETTLE_STEPS

    def judge(self, system: Resolvable, t_old: float, error: SpatialError | None) -> Review:
        """The verdict on a step past the layer from the system's estimate at its end."""
        if error is None:
            return Review(error)
        excess = max(error.rates / self.accuracy, error.gap / self.gap_accuracy)
        self.quiet = self.quiet + 1 if excess < STEP_DOWN_BELOW else 0
        if not self.adapt:
            return Review(error)
        if excess > 1.0:
            return self._raised(system, t_old, error, excess)
        return self._stepped_down(system, error) or Review(error)

    def _raised(self, system: Resolvable, t_old: float, error: SpatialError, excess: float) -> Review:
        """The step taken again at the resolution the estimate's decay says is needed, unless
        the scheme has none finer or the step was taken again MAX_REDOS times already."""
        n = system.resolution
        if n >= system.resolution_range[1]:
            self.at_limit = True
            return Review(error)
        redos = self.redos_at[1] + 1 if self.redos_at[0] == t_old else 1
        if redos > MAX_REDOS:
            return Review(error)
        self.redos_at = (t_old, redos)
        return Review(error, system.coarsest_above(max(n + _needed(excess, error.decay), LEAST_RAISE * n)), redo=True)

    def _stepped_down(self, system: Resolvable, error: SpatialError) -> Review | None:
        """A step down once the estimate has stayed quiet for PATIENCE steps (else ``None``)."""
        n = system.resolution
        if self.quiet < PATIENCE or n <= system.resolution_range[0]:
            return None
        self.quiet = 0
        lowered = system.finest_below(STEP_DOWN * n)
        return Review(error, lowered) if lowered < n else None


def _needed(excess: float, decay: float) -> int:
    """The resolution to add to bring an error ``excess`` times its target below it, at a
    decay of ``decay`` per unit (at least the margin)."""
    if not 0.0 < decay < 1.0:
        return 2 * MARGIN
    return max(MARGIN, math.ceil(math.log(excess) / -math.log(decay)) + MARGIN)
