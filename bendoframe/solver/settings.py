"""How one run is advanced and when it stops: every setting of the solver in one object."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: The integrators' global error in a run's times (t_X), relative, per unit of rtol: the
#: largest measured, with a margin. Radau IIA: 0.17 at rtol 1e-7 to 1e-5 over ten cases of the
#: paper's map against runs at rtol 1e-11, and up to 0.86 at the default's rtol 1e-5 over the
#: accuracy map's near-touching points, whose tolerances follow the gap
#: (:mod:`~bendoframe.solver.gap_tolerance`; docs/accuracy.md); the NDF/BDF: 340 at rtol 1e-8 to 1e-6.
GLOBAL_ERROR_PER_RTOL = {"Radau": 1.0, "BDF": 400.0}

#: Runs advanced together (:func:`~bendoframe.solver.batch_integrate.integrate_batch`) unless
#: told: the scenes of :func:`~bendoframe.scenes.runner.run_scenes`, the cases a sweep's
#: worker takes at a time (``--batch``).
DEFAULT_BATCH = 64


@dataclass(frozen=True)
class RunSettings:
    """The integrator, its tolerances, the thresholds of the terminal events and the limits.

    Parameters
    ----------
    t_end
        End the run with ``t_end`` at this time.
    method, rtol, atol
        ``BDF`` or ``Radau`` (which the system's form allows: :mod:`~bendoframe.solver.steppers`)
        and its tolerances.
    follow_gap
        Tighten the tolerances where a front closes the gap (:mod:`~bendoframe.solver.gap_tolerance`):
        a run that asks for an accuracy.
    touch_gap
        ``walls_touch`` fires when the smallest half-gap on 0 <= x <= 1 falls to this.
    rest_speed
        ``equilibrium`` fires once both menisci's mean speed over the latest half of the run
        is below this (:class:`~bendoframe.solver.events.MeanSpeedWatch`): a drop on any
        support may come to rest instead of reaching an end (``None``: not watched, for a
        study that follows the approach to rest itself).
    max_steps, max_wall_s
        End with ``failed`` after this many accepted steps, or this many seconds (``None``: no
        limit), so a run whose steps collapse under round-off ends with a status.
    max_volume_drift
        For a system that conserves volume exactly, end with ``failed`` once the relative
        drift exceeds this (``None``: no check).
    profiles, profile_x
        Keep the wall h(profile_x) at up to ``profiles`` times spread evenly over the run,
        and at its end (:mod:`~bendoframe.solver.profile_record`; 0: none).
    """

    t_end: float
    method: str = "BDF"
    rtol: float = 1e-6
    atol: float = 1e-9
    touch_gap: float = 1e-3
    rest_speed: float | None = 1e-7
    follow_gap: bool = False
    max_steps: int | None = None
    max_wall_s: float | None = None
    max_volume_drift: float | None = None
    profiles: int = 0
    profile_x: np.ndarray = field(default_factory=lambda: np.empty(0))
