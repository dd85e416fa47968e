"""Least squares on the measured positions: a coarse multi-start, then trust-region fits.

The search minimises ``sum(((x_model - x_data) / sigma)^2)`` (sigma = 1 without given
uncertainties) with :func:`scipy.optimize.least_squares` (``trf``: bounds, and a robust
``loss`` when outliers are expected). Each parameter is searched in units of its own size
(:attr:`FreeParameter.scale`), so one finite-difference step (``JACOBIAN_STEP`` of that
size) suits viscosities in Pa s and offsets in seconds alike.

The search's Jacobian is :func:`jacobian` with forward differences (one run per
parameter); the covariance's takes central ones at the best fit (two). Their perturbed
runs are independent and go through :class:`Workers` when the starts alone would not
fill them.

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

from bendoframe.studies.fit.model_track import ModelTrack, Prediction
from bendoframe.studies.fit.parameters import T0
from bendoframe.studies.fit.workers import Workers

#: Step of the search's forward differences, as a fraction of each parameter's size. Their
#: O(step) truncation error moves the point where the search stops, not the minimum: by
#: 0.002 (nu) and 0.004 (nu, V_hat) of a standard error in the benchmark's fits, against
#: the central differences' minimum. Central differences there cost 2 runs a column for
#: ~the same number of iterations (one parameter: 47 runs for the two starts, 33 forward).
DIFF_STEP = 1e-3
#: Step of the covariance's central differences, as a fraction of each parameter's size.
#: Truncation error falls as step^2 and the runs' own noise (a
#: run at rtol 1e-6 moves the positions by ~1e-6 between neighbouring parameter values, a
#: different step sequence) grows as rtol / step. Measured on the benchmark's (nu, V_hat)
#: fit, whose columns are nearly parallel (correlation -0.9996): the small singular value
#: of the scaled Jacobian is 167 at a step of 1e-2 (standard errors 5.6 times too small,
#: profiles flat over 4 of them), and 29.0, 29.8, 29.5 at 3e-3, 1e-3, 3e-4, where the
#: profile likelihood agrees. Noise sets the other end: the exactly degenerate pair (E, b)
#: of the tests keeps a correlation of 0.99995 at 2e-3 and 0.99985 at 1e-3, against the
#: 0.999 that reports it. 2e-3 is inside the plateau and keeps that margin.
JACOBIAN_STEP = 2e-3
#: Stop when a step moves the parameters by less than this fraction of their size (well
#: below a typical standard error of ~1e-2 of it) or the cost by less than FTOL of itself.
#: The cost is chi^2 / 2 ~ (n - k) s^2 / 2 and its one-sigma rise s^2 / 2, so FTOL = 1e-6
#: stops when a step gains under 1e-4 of that rise for n - k < 100: the parameters are then
#: within ~1e-2 of a standard error of the minimum (checked: the benchmark fits' values and
#: errors moved by < 1e-2 SE against FTOL = 1e-8, which took 2-3 more iterations a start).
#: scipy's gradient test is absolute, meaningless for residuals in metres, and is off.
XTOL = 1e-6
FTOL = 1e-6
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
    #: the model at ``x`` (kept, so a fit run in a pool worker is not run again here)
    prediction: Prediction | None = None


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


def solve(task: _Task, workers: Workers | None = None) -> LocalFit:
    """Minimise over the parameters not in ``task.fixed`` from ``task.start``.

    The search works in coordinates u of each parameter's size (:func:`_coordinates`);
    ``workers`` (optional) run each Jacobian's perturbed runs.
    """
    model = task.model
    fixed = dict(task.fixed)
    free = [k for k in range(model.n_free) if k not in fixed]
    base = np.array(task.start, dtype=float)
    for k, v in fixed.items():
        base[k] = v
    if not free:
        prediction = model.predict(base)
        r = model.residuals_of(prediction)
        return LocalFit(base, 0.5 * float(r @ r), 1, base, "nothing free", prediction.ok, prediction)
    lower, upper = (b[free] for b in _bounds(model))
    to_p, to_u, dp_du = _coordinates(model, free)

    def values(u: np.ndarray) -> np.ndarray:
        full = base.copy()
        full[free] = np.clip(to_p(u), lower, upper)
        return full

    u_lower, u_upper = to_u(lower), to_u(upper)
    # a start on a bound: least_squares needs it strictly inside
    inset = np.where(np.isfinite(u_upper - u_lower), 1e-10 * (u_upper - u_lower), 0.0)
    u0 = np.clip(to_u(np.clip(base[free], lower, upper)), u_lower + inset, u_upper - inset)

    def jac(u: np.ndarray, *_: object) -> np.ndarray:
        x = values(u)
        J = jacobian(model, x, DIFF_STEP, workers, columns=free, central=False)
        return J[:, free] * dp_du(x[free])

    sol = least_squares(
        lambda u: model.residuals(values(u)), u0, jac=jac, bounds=(u_lower, u_upper), method="trf",
        loss=task.loss, f_scale=task.f_scale, x_scale=1.0,
        max_nfev=task.max_nfev, xtol=XTOL, ftol=FTOL, gtol=None,  # gtol is absolute: off
    )
    prediction = model.predict(values(sol.x))  # remembered: no new run
    r = model.residuals_of(prediction)
    return LocalFit(values(sol.x), 0.5 * float(r @ r), int(sol.nfev), base, sol.message, prediction.ok,
                    prediction)


def _coordinates(model: ModelTrack, free: list[int]):
    """The search's coordinates u of the ``free`` parameters: maps u -> p, p -> u, dp/du.

    u = p / scale, or u = 1 + ln(p / scale) for a parameter bounded below by a positive
    number. Both are 1 at p = scale with du = dp / scale there, so scipy's relative
    ``xtol`` is a fraction of each parameter's size. The logarithm straightens the valley
    of parameters that enter as a product: a small drop's speed depends on nu V_hat alone
    (t_X = 6 (1 - X) / (nu V_hat X)), so the cost of a (nu, V_hat) fit is low along the
    hyperbola nu V_hat = const, a line in (ln nu, ln V_hat) that Gauss-Newton steps follow
    instead of stepping off it (the benchmark's fit from its worse start: 76 runs in p / scale, 36 here).
    """
    scale = _scales(model)[free]
    lower = _bounds(model)[0][free]
    log = lower > 0.0

    def to_p(u: np.ndarray) -> np.ndarray:
        return np.where(log, scale * np.exp(np.where(log, u - 1.0, 0.0)), u * scale)

    def to_u(p: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return np.where(log, 1.0 + np.log(np.where(log, p, scale) / scale), p / scale)

    def dp_du(p: np.ndarray) -> np.ndarray:
        return np.where(log, p, scale)

    return to_p, to_u, dp_du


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
    tasks = [_Task(model, c, loss=loss, f_scale=f_scale) for c in chosen]
    if len(tasks) >= workers.jobs:  # the starts fill the workers: one start each
        fits = workers.map(solve, tasks)
    else:  # fewer starts than workers: one after the other, each Jacobian's runs in parallel
        fits = [solve(t, workers) for t in tasks]
    best = min(fits, key=lambda f: f.cost)
    return best, fits


def jacobian(
    model: ModelTrack,
    x: np.ndarray,
    step: float = JACOBIAN_STEP,
    workers: Workers | None = None,
    columns: list[int] | None = None,
    central: bool = True,
) -> np.ndarray:
    """d(residuals)/d(parameters) at ``x`` by central differences (one-sided at a bound).

    ``central=False``: forward differences from ``x`` (backward at the upper bound), one
    run per column where central ones take two. Only ``columns`` (default: all) are
    computed; the others are zero. The perturbed runs go through ``workers`` when given,
    except for the time offset t0, whose perturbations re-read a run this process
    remembers, and ``x`` itself.
    """
    J = np.zeros((model.data().size, model.n_free))
    pairs = []
    for k in range(model.n_free) if columns is None else columns:
        p = model.free[k]
        h = step * p.scale
        up, down = x.copy(), x.copy()
        up[k] = min(x[k] + h, p.upper)
        down[k] = max(x[k] - h, p.lower)
        if not central:
            up, down = (up, x) if up[k] > x[k] else (x, down)
        pairs.append((k, up, down))
    away = [v for k, up, down in pairs if model.free[k].key != T0 for v in (up, down) if v is not x]
    runs = workers.map(model.residuals, away) if workers is not None else [model.residuals(v) for v in away]
    found = iter(runs)
    for k, up, down in pairs:
        r_up, r_down = (next(found) if v is not x and model.free[k].key != T0 else model.residuals(v)
                        for v in (up, down))
        J[:, k] = (r_up - r_down) / (up[k] - down[k])
    return J
