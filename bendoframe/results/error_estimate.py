"""The estimated error of what a run reports: t_X and the smallest gap, and the resolutions used.

Two parts add up. The *spatial* part is the scheme's own estimate, made at every accepted step
(:class:`~bendoframe.interfaces.resolution.SpatialError`, recorded as ``rate_error`` and
``gap_error``): the relative error of the meniscus speeds, integrated over the way from X to
the end, is the error of the time the way takes. The smallest gap has two: the gap's own
relative estimate, its largest over the run up to when the gap was smallest (where the layer
that limits it formed), and what the state inherits from the rates: a state off by a relative
epsilon (the rates' error integrated over the run, as for the times) has its deflection
w = h - h0 off by epsilon |w|, and the gap with it. The *temporal* part is the integrator's:
its global error in the times is a measured multiple of its relative tolerance (:data:`~bendoframe.solver.settings.GLOBAL_ERROR_PER_RTOL`).
A scheme that makes no estimate of its own (finite volume, point force) gets none: its error is
set by its resolution and measured by refining it (a Richardson estimate,
:mod:`bendoframe.studies.convergence`, or ``numerics.richardson = true``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from bendoframe.interfaces.status import Status
from bendoframe.results import drop_paths
from bendoframe.solver.gap_tolerance import gap_factor
from bendoframe.solver.settings import GLOBAL_ERROR_PER_RTOL

if TYPE_CHECKING:
    from bendoframe.results.result import Result


def _temporal(result: Result) -> float:
    """The integrator's relative error in the times, from the scene's method and rtol."""
    numerics = result.scene.get("numerics", {})
    method, rtol = numerics.get("method"), numerics.get("rtol")
    if method not in GLOBAL_ERROR_PER_RTOL or rtol is None:
        return 0.0
    return GLOBAL_ERROR_PER_RTOL[method] * float(rtol)


def _estimated(result: Result) -> bool:
    """True when the scheme estimated its spatial error along the run."""
    return bool(np.any(np.isfinite(result.rate_error)))


def t_X_error(result: Result, X: float) -> float | None:
    """The estimated error of ``result.t_X(X)``: the rates' relative error integrated over the
    way from X to the end (trapezoids on the recorded steps), plus the temporal part; for a
    run with a Richardson estimate, that estimate of t_0.7.

    Errors made before the way out only shift a drop's path in time, which t_X, a duration
    along it, does not see. Not where the way sets out at a merge (the merged drop's front
    jumped across X): t_X is then the difference of two event times, and each carries what the
    run accumulated until it (the two drops of ``example:two_drops``: the merge 1.8e-7 early,
    the end 1.0e-6 late, t_0.7 off by 1.2e-6 where the way alone gives 5.5e-7)."""
    way = result.way_out(X)
    if result.richardson is not None and X == 0.7:
        return result.richardson["t_07"]
    if way is None or not _estimated(result):
        return None
    t_from, t_end = way
    if any(e["kind"] == "merged" and e["t"] == t_from for e in drop_paths.events(result)):
        return _accumulated(result, 0.0, t_end) + _accumulated(result, 0.0, t_from)
    return _accumulated(result, t_from, t_end)


def _accumulated(result: Result, t_from: float, t_to: float) -> float:
    """The error a time measured from ``t_from`` to ``t_to`` accumulates: the rates' relative
    error integrated between them, plus the integrator's share."""
    t, rates = result.t, np.nan_to_num(result.rate_error, nan=0.0)
    inside = (t > t_from) & (t < t_to)
    times = np.concatenate([[t_from], t[inside], [t_to]])
    values = np.interp(times, t, rates)
    spatial = float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(times)))
    return spatial + _temporal(result) * (t_to - t_from)


def min_gap_error(result: Result) -> float | None:
    """The estimated error of the smallest gap: its largest relative estimate up to when it was
    smallest times the gap, plus the relative error the state inherits from the rates (spatial
    and temporal) times the deflection there, plus what the steps may have stepped over (or a
    run's Richardson estimate).

    The smallest gap is the smallest at the accepted steps; between two of them the gap may dip
    lower, by as much as the integrator's tolerance on it (a dip that small does not change the
    state it controls: a non-wetting drop's walls dip by 1e-8 at t ~ 1e-11, inside the default's
    first step), and, where the smallest is at a step inside the run, by as much as the larger
    rise to its neighbours (a smooth minimum is missed by at most a quarter of that rise; the
    walls' first response to a larger non-wetting drop, 1e-5 at t ~ 1e-6 where the first steps
    grow by three each, is bounded where a parabola through the three steps is not)."""
    if result.richardson is not None:
        return result.richardson["min_gap"]
    if not _estimated(result):
        return None
    i = int(np.argmin(result.min_gap))
    gap = float(result.min_gap[i])
    own = float(np.nanmax(np.concatenate([[0.0], result.gap_error[: i + 1]])))
    t, rates = result.t[: i + 1], np.nan_to_num(result.rate_error[: i + 1], nan=0.0)
    inherited = float(np.sum(0.5 * (rates[1:] + rates[:-1]) * np.diff(t))) / t[-1] if i > 0 else 0.0
    deflection = abs(float(np.nan_to_num(result.min_gap_deflection[i], nan=1.0)))
    return own * gap + (inherited + _temporal(result)) * deflection + _stepped_over(result, i)


def _stepped_over(result: Result, i: int) -> float:
    """How much lower than ``result.min_gap[i]``, the smallest, the gap may have been between steps."""
    gaps = result.min_gap
    numerics = result.scene.get("numerics", {})
    factor = gap_factor(gaps[i]) if result.accuracy is not None else 1.0  # the tolerances there
    tolerance = factor * (float(numerics.get("rtol", 0.0)) * gaps[i] + float(numerics.get("atol", 0.0)))
    rise = 0.0 if i == 0 or i == gaps.size - 1 else max(gaps[i - 1], gaps[i + 1]) - gaps[i]
    return float(max(tolerance, rise))


def richardson(fine: Result, coarse: Result, resolutions: tuple[int, int], order: float) -> dict[str, Any]:
    """The Richardson estimates of the fine run's t_0.7 and smallest gap from the coarse run at
    ``resolutions[1]``: error(fine) = |q_fine - q_coarse| / (r^p - 1), r the ratio of the
    resolutions and p the scheme's ``order``; ``None`` where a quantity is undefined in either."""
    factor = (resolutions[0] / resolutions[1]) ** order - 1.0

    def estimate(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None or coarse.status is not fine.status else abs(a - b) / factor

    return {"resolutions": list(resolutions), "order": order,
            "t_07": estimate(fine.t_X(0.7), coarse.t_X(0.7)),
            "min_gap": estimate(float(np.min(fine.min_gap)), float(np.min(coarse.min_gap)))}


def resolutions_used(result: Result) -> dict[str, Any] | None:
    """The scheme's resolution over the run: its name, first, last, smallest and largest, and
    how many times it changed (``None`` for a scheme without one)."""
    used = result.resolution[np.isfinite(result.resolution)]
    if used.size == 0:
        return None
    return {"name": result.resolution_name, "accuracy": result.accuracy, "first": int(used[0]), "last": int(used[-1]),
            "smallest": int(used.min()), "largest": int(used.max()),
            "changes": sum(1 for change in result.transitions if change.get("kind") == "resolution")}


#: A touch is not resolved when the gap's estimated error at it exceeds this fraction of the
#: threshold: the walls might then stay apart.
UNRESOLVED_TOUCH = 0.1


def warnings(result: Result) -> list[str]:
    """What a researcher should know before trusting the status: a touch the gap's estimated
    error does not resolve, or a near miss within that error of the threshold."""
    error = min_gap_error(result)
    touch = result.scene.get("run", {}).get("touch_gap")
    if error is None or touch is None:
        return []
    gap = float(np.min(result.min_gap))
    if result.status is Status.WALLS_TOUCH and error > UNRESOLVED_TOUCH * touch:
        return [(f"walls_touch: the gap's estimated error there, {error:.2g}, is more than "
                f"{UNRESOLVED_TOUCH:.0%} of run.touch_gap = {touch:g}; the walls may not touch")]
    if result.status is not Status.WALLS_TOUCH and gap - error <= touch:
        return [(f"the smallest gap, {gap:.4g}, is within its estimated error ({error:.2g}) of "
                f"run.touch_gap = {touch:g}: the walls may touch")]
    return []
