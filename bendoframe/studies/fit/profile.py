"""Profile likelihood: each parameter's interval with the others re-fitted at every value.

For Gaussian errors ``-2 log L = chi^2 / s^2 + const``; the profile of parameter k is
``chi^2_min(p_k)`` over all other parameters. The interval where it rises by less than
``s^2`` (one standard deviation, 68.3 %) equals ``p_k +/- SE`` when the model is linear in
its parameters near the fit, and differs from it when it is not, which is the point of
computing it: a parameter the track does not determine has a profile that stays flat,
and its interval is unbounded on that side.

Each side is walked outward from the best fit in steps of ``STEP_SE`` standard errors
(or of a quarter of the parameter's size where the standard error is larger or
infinite), each re-fit of the others starting where the covariance predicts their
conditional optimum (linearly in the search's coordinates, where the valley of a product
such as nu V_hat is straight: the benchmark's re-fits start at a rise of ~2 thresholds,
not ~4 as on a line in the parameters themselves), until the rise passes the threshold,
a bound is met, the scene becomes invalid, or
``STEPS`` steps are taken.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bendoframe.studies.fit.derivatives import search_coordinates
from bendoframe.studies.fit.least_squares import _Task, solve
from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.workers import Workers

STEPS = 4  # steps per side: 4.8 standard errors, or one parameter size where undetermined
#: Step of the walk in standard errors. Where the model is linear the rise at one SE is
#: exactly the threshold, so a step of 1 SE crosses it or not by the runs' noise and often
#: needs a second re-fit; at 1.2 SE a near-linear profile crosses at the first (rise 1.44)
#: and the interpolation in sqrt(rise), exact for a parabola, places the crossing.
STEP_SE = 1.2
_UNDETERMINED_STEP = 0.25  # of the parameter's size
_AT_BOUND = 1e-6  # relative: a re-fitted parameter this close to a bound is held by it


@dataclass
class Profile:
    """A parameter's profile: the values tried, the rise of chi^2 there (in units of
    the one-sigma threshold s^2), and the interval.

    ``lower``/``upper`` are ``None`` where the profile never rose by the threshold on
    that side within the values tried (the data do not bound the parameter there);
    ``stopped`` says why each side ended: ``"crossed"``, ``"bound"`` (this parameter's, or
    another's that the re-fit ran into before the rise crossed), ``"invalid"``
    (the scene or its run failed beyond) or ``"flat"`` (every step taken, no crossing).
    """

    key: str
    values: list[float]
    rise: list[float]
    lower: float | None
    upper: float | None
    stopped: tuple[str, str]
    #: the re-fitted parameter vector at each value (the best fit at its own)
    points: list[np.ndarray] = field(default_factory=list, repr=False)

    @property
    def bounded(self) -> bool:
        return self.lower is not None and self.upper is not None


@dataclass(frozen=True)
class _Side:
    model: ModelTrack
    best: np.ndarray
    k: int
    step: float
    limit: float  # the bound on this side
    cost_min: float
    threshold: float
    slope: np.ndarray  # d(conditional optimum)/d(u_k) in the search's coordinates u


def _walk(side: _Side) -> tuple[list[tuple[float, float, np.ndarray]], str]:
    """(value, chi^2 rise, re-fitted parameters) outward from the best fit on one side, and
    why it stopped."""
    out: list[tuple[float, float, np.ndarray]] = []
    x = side.best.copy()
    to_p, to_u, _ = search_coordinates(side.model, list(range(side.model.n_free)))
    for i in range(1, STEPS + 1):
        value = side.best[side.k] + i * side.step
        at_bound = (value - side.limit) * np.sign(side.step) >= 0.0
        if at_bound:
            value = side.limit
        moved = x.copy()
        moved[side.k] = value
        u = to_u(x)
        start = to_p(u + side.slope * (to_u(moved)[side.k] - u[side.k]))
        start[side.k] = value
        fit = solve(_Task(side.model, start, fixed=((side.k, float(value)),)))
        if not fit.ok:
            return out, "invalid"
        x = fit.x
        rise = 2.0 * (fit.cost - side.cost_min)
        if rise >= side.threshold and _partner_at_bound(side.model, x, side.k):
            return out, "bound"  # another parameter's bound, not the data, raised the profile
        out.append((float(value), rise, x))
        if out[-1][1] >= side.threshold:
            return out, "crossed"
        if at_bound:
            return out, "bound"
    return out, "flat"


def _partner_at_bound(model: ModelTrack, x: np.ndarray, k: int) -> bool:
    """True when a parameter other than ``k`` sits on one of its bounds in ``x``."""
    for j, p in enumerate(model.free):
        if j != k and any(math.isfinite(b) and abs(x[j] - b) <= _AT_BOUND * max(abs(b), p.scale)
                          for b in (p.lower, p.upper)):
            return True
    return False


def _crossing(points: list[tuple[float, float, np.ndarray]], centre: float, threshold: float) -> float | None:
    """Where the rise first reaches ``threshold``, by linear interpolation of sqrt(rise).

    sqrt of a parabola is linear in the parameter, so this is exact for a linear model.
    """
    previous = (centre, 0.0)
    for value, rise, _ in points:
        if rise >= threshold:
            a, b = math.sqrt(max(previous[1], 0.0)), math.sqrt(rise)
            frac = (math.sqrt(threshold) - a) / (b - a) if b > a else 1.0
            return previous[0] + frac * (value - previous[0])
        previous = (value, rise)
    return None


def profiles(
    model: ModelTrack,
    best: np.ndarray,
    cost_min: float,
    covariance: np.ndarray,
    standard_errors: np.ndarray,
    residual_variance: float,
    workers: Workers,
) -> list[Profile]:
    """The profile of every free parameter (all sides in parallel)."""
    threshold = residual_variance  # a rise of chi^2 by s^2: one standard deviation
    sides = []
    dp_du = search_coordinates(model, list(range(model.n_free)))[2](best)
    for k, p in enumerate(model.free):
        se = standard_errors[k]
        determined = math.isfinite(se) and 0.0 < se < _UNDETERMINED_STEP * 4 * p.scale
        step = STEP_SE * se if determined else _UNDETERMINED_STEP * p.scale
        slope = np.zeros(model.n_free)
        # The covariance's column points along the valley also where the parameter is not
        # determined: for a pair that enters only in combination (E b^3) the others must
        # follow the step, or a re-fit starts where the walls touch and cannot get back.
        if covariance[k, k] > 0 and np.all(np.isfinite(covariance[:, k])):
            slope = covariance[:, k] / covariance[k, k] * dp_du[k] / dp_du
        for sign, limit in ((-1.0, p.lower), (1.0, p.upper)):
            sides.append(_Side(model, best, k, sign * step, limit, cost_min, threshold, slope))
    walks = workers.map(_walk, sides)
    out = []
    for k, p in enumerate(model.free):
        (down, why_down), (up, why_up) = walks[2 * k], walks[2 * k + 1]
        pts = [*down[::-1], (float(best[k]), 0.0, best), *up]  # increasing values
        out.append(Profile(
            key=p.key,
            values=[v for v, _, _ in pts],
            rise=[r / threshold for _, r, _ in pts],
            lower=_crossing(down, float(best[k]), threshold),
            upper=_crossing(up, float(best[k]), threshold),
            stopped=(why_down, why_up),
            points=[x for _, _, x in pts],
        ))
    return out


def lowest(found: list[Profile]) -> tuple[float, np.ndarray] | None:
    """The lowest point of all profiles (its rise in thresholds, its parameters), if any."""
    points = [(r, x) for p in found for r, x in zip(p.rise, p.points)]
    return min(points, key=lambda point: point[0]) if points else None
