"""Least squares on the measured positions: a coarse multi-start, then trust-region fits.

The search minimises ``sum(((x_model - x_data) / sigma)^2)`` (sigma = 1 without given
uncertainties) with :func:`scipy.optimize.least_squares` (``trf``: bounds, and a robust
``loss`` when outliers are expected). Each parameter is searched in units of its own size
(:attr:`FreeParameter.scale`), so one finite-difference step (``DIFF_STEP`` of that size)
suits viscosities in Pa s and offsets in seconds alike.

A least-squares cost over a simulated path can have several minima (an offset t0 trades
against a slower or faster drop), so a coarse grid of parameter vectors is evaluated
first and the fits start from the best few of it, in parallel.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.workers import Workers

#: Finite-difference step, as a fraction of each parameter's size. A run at rtol 1e-6 moves
#: the positions by ~1e-6 between neighbouring parameter values for numerical reasons alone
#: (a different step sequence); a step of 1e-3 keeps that noise at ~1e-3 of the derivative.
DIFF_STEP = 1e-3
#: Stop when a step moves the parameters by less than this fraction of their size (well
#: below a typical standard error of ~1e-2 of it) or the cost by less than FTOL of itself
#: (a change of chi^2 far below its one-sigma rise of chi^2 / (n - k)). scipy's gradient test
#: is absolute, meaningless for residuals in metres, and is turned off.
XTOL = 1e-6
FTOL = 1e-8
#: Unbounded parameters: the coarse grid tries their start and start -/+ this many sizes.
_GRID_REACH = 0.5
#: A positive range wider than this ratio is gridded evenly in its logarithm.
_GEOMETRIC = 10.0
_LOSSES = ("linear", "soft_l1", "huber", "cauchy", "arctan")


@dataclass
class LocalFit:
    """One trust-region fit: where it ended, its cost (half the sum of squares) and work."""

    x: np.ndarray
    cost: float
    nfev: int
    start: np.ndarray
    message: str
    ok: bool = True  # false if the fit ended on a failed run or an invalid scene


@dataclass(frozen=True)
class _Task:
    model: ModelTrack
    start: np.ndarray
    fixed: tuple[tuple[int, float], ...] = ()
    loss: str = "linear"
    f_scale: float = 1.0
    max_nfev: int | None = None


def _scales(model: ModelTrack) -> np.ndarray:
    return np.array([p.scale for p in model.free])


def _bounds(model: ModelTrack) -> tuple[np.ndarray, np.ndarray]:
    return np.array([p.lower for p in model.free]), np.array([p.upper for p in model.free])


def solve(task: _Task) -> LocalFit:
    """Minimise over the parameters not in ``task.fixed`` from ``task.start``."""
    model = task.model
    fixed = dict(task.fixed)
    free = [k for k in range(model.n_free) if k not in fixed]
    scale = _scales(model)[free]
    lower, upper = (b[free] for b in _bounds(model))
    base = np.array(task.start, dtype=float)
    for k, v in fixed.items():
        base[k] = v
    x0 = np.clip(base[free], lower, upper)
    centre = x0.copy()

    def values(u: np.ndarray) -> np.ndarray:
        full = base.copy()
        full[free] = np.clip(centre + u * scale, lower, upper)
        return full

    if not free:
        prediction = model.predict(base)
        r = model.residuals_of(prediction)
        return LocalFit(base, 0.5 * float(r @ r), 1, base, "nothing free", prediction.ok)
    u_lower, u_upper = (lower - centre) / scale, (upper - centre) / scale
    # a start on a bound: least_squares needs it strictly inside
    u0 = np.clip(np.zeros(len(free)), u_lower + 1e-10 * (u_upper - u_lower), u_upper - 1e-10 * (u_upper - u_lower))
    sol = least_squares(
        lambda u: model.residuals(values(u)), u0, bounds=(u_lower, u_upper), method="trf",
        loss=task.loss, f_scale=task.f_scale, diff_step=DIFF_STEP, x_scale=1.0,
        max_nfev=task.max_nfev, xtol=XTOL, ftol=FTOL, gtol=None,  # gtol is absolute: off
    )
    prediction = model.predict(values(sol.x))  # remembered: no new run
    r = model.residuals_of(prediction)
    return LocalFit(values(sol.x), 0.5 * float(r @ r), int(sol.nfev), base, sol.message, prediction.ok)


def _cost(item: tuple[ModelTrack, np.ndarray]) -> float:
    model, values = item
    r = model.residuals(values)
    return 0.5 * float(r @ r)


def grid_starts(model: ModelTrack, levels: int = 3, limit: int = 27, seed: int = 0) -> list[np.ndarray]:
    """Parameter vectors spread over the bounds (or around the starts where unbounded).

    A full grid of ``levels`` values per parameter while it has at most ``limit`` points,
    else ``limit`` points of a random Latin hypercube over the same ranges.
    """
    axes = []
    for p in model.free:
        if p.bounded and p.lower > 0 and p.upper > _GEOMETRIC * p.lower:
            # a positive range over decades (a viscosity, a bendability): even in its logarithm
            axes.append(p.lower * (p.upper / p.lower) ** ((np.arange(levels) + 0.5) / levels))
        elif p.bounded:
            axes.append(p.lower + (np.arange(levels) + 0.5) / levels * (p.upper - p.lower))
        else:
            reach = np.linspace(-_GRID_REACH, _GRID_REACH, levels) * p.scale + p.initial
            axes.append(np.clip(reach, p.lower, p.upper))
    if levels ** len(axes) <= limit:
        return [np.array(v) for v in itertools.product(*axes)]
    rng = np.random.default_rng(seed)
    picks = np.array([rng.permutation(limit) for _ in axes]).T % levels
    return [np.array([axes[k][i] for k, i in enumerate(row)]) for row in picks]


def fit(
    model: ModelTrack,
    workers: Workers,
    *,
    loss: str = "linear",
    f_scale: float = 1.0,
    starts: int = 2,
) -> tuple[LocalFit, list[LocalFit]]:
    """The best of ``starts`` trust-region fits begun at the best points of a coarse grid.

    Returns the best fit and every fit (for the report: starts that ended elsewhere show a
    cost surface with more than one minimum).
    """
    if loss not in _LOSSES:
        raise ValueError(f"loss must be one of {', '.join(_LOSSES)}")
    initial = np.array([p.initial for p in model.free])
    candidates = [initial, *grid_starts(model)]
    costs = workers.map(_cost, [(model, c) for c in candidates])
    order = np.argsort(costs, kind="stable")
    chosen: list[np.ndarray] = []
    for i in order:
        if not math.isfinite(costs[i]):
            continue
        if all(np.any(np.abs(candidates[i] - c) > 1e-12) for c in chosen):
            chosen.append(candidates[i])
        if len(chosen) == starts:
            break
    fits = workers.map(solve, [_Task(model, c, loss=loss, f_scale=f_scale) for c in chosen])
    best = min(fits, key=lambda f: f.cost)
    return best, fits


#: Step of the central differences for the covariance, as a fraction of each parameter's
#: size: truncation error ~ step^2 = 1e-4 and noise ~ rtol / step = 1e-4 of the derivative
#: balance here (a smaller step would make an exact degeneracy look like a weak one).
JACOBIAN_STEP = 1e-2


def jacobian(model: ModelTrack, x: np.ndarray, step: float = JACOBIAN_STEP) -> np.ndarray:
    """d(residuals)/d(parameters) at ``x`` by central differences (one-sided at a bound)."""
    cols = []
    for k, p in enumerate(model.free):
        h = step * p.scale
        up, down = x.copy(), x.copy()
        up[k] = min(x[k] + h, p.upper)
        down[k] = max(x[k] - h, p.lower)
        cols.append((model.residuals(up) - model.residuals(down)) / (up[k] - down[k]))
    return np.column_stack(cols)
