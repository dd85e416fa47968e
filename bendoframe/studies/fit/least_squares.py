"""Least squares on the measured positions: a coarse multi-start, then trust-region fits.

The search minimises ``sum(((x_model - x_data) / sigma)^2)`` (sigma = 1 without given
uncertainties) with :func:`scipy.optimize.least_squares` (``trf``: bounds, and a robust
``loss`` when outliers are expected). Each parameter is searched in units of its own size
(:attr:`FreeParameter.scale`), so one finite-difference step (a fixed fraction of that
size) suits viscosities in Pa s and offsets in seconds alike.

The search's Jacobian is :func:`jacobian` with forward differences (one run per
parameter); the covariance's takes central ones at the best fit (two). Their perturbed
runs are independent and run together as one batch (:meth:`ModelTrack.residuals_many`),
one batch per worker of :class:`Workers` when the starts alone would not fill them; so do
the coarse grid's points.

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

from bendoframe.studies.fit.derivatives import jacobian, search_coordinates
from bendoframe.studies.fit.model_track import ModelTrack, Prediction
from bendoframe.studies.fit.workers import Workers

#: Step of the search's forward differences, as a fraction of each parameter's size. Their
#: O(step) truncation error moves the point where the search stops, not the minimum: by
#: 0.002 (nu) and 0.004 (nu, V_hat) of a standard error in the benchmark's fits, against
#: the central differences' minimum. Central differences there cost 2 runs a column for
#: ~the same number of iterations (one parameter: 47 runs for the two starts, 33 forward).
DIFF_STEP = 1e-3
#: Stop when a step moves the parameters by less than XTOL of their size (1e-2 of a typical
#: standard error of ~1e-2 of it) or the cost by less than FTOL of itself. A search's last
#: steps are trial steps rejected while the trust region shrinks; XTOL = 1e-4 ends that
#: tail sooner than 1e-6 did (benchmark (nu, V_hat): 105 runs against 116) with the same
#: best fits, errors and intervals to 1e-8. The cost is chi^2 / 2 ~ (n - k) s^2 / 2 and its
#: one-sigma rise s^2 / 2, so FTOL = 1e-6 stops when a step gains under 1e-4 of that rise
#: for n - k < 100 (against FTOL = 1e-8: the same best fits to 1e-8, 3 runs fewer in the
#: profiles' re-fits). scipy's gradient test is absolute, meaningless for residuals in
#: metres, and is off.
XTOL = 1e-4
FTOL = 1e-6
#: A start whose search comes within this rise of chi^2 (in units of sigma^2, by the
#: linear model of its last Jacobian) of where an earlier start ended has found the same
#: minimum: 0.1 of a standard error in every direction, so the best fit and the report
#: do not change, and the rest of that search is not run.
JOIN = 0.01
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
    #: the search's last Jacobian, in its coordinates u of the free parameters
    jacobian: np.ndarray | None = None


@dataclass(frozen=True)
class _Task:
    model: ModelTrack
    start: np.ndarray
    fixed: tuple[tuple[int, float], ...] = ()
    loss: str = "linear"
    f_scale: float = 1.0
    max_nfev: int | None = None


def _bounds(model: ModelTrack) -> tuple[np.ndarray, np.ndarray]:
    return np.array([p.lower for p in model.free]), np.array([p.upper for p in model.free])


JOINED = "reached the minimum of an earlier start"


class _Joined(Exception):
    """A search has reached the minimum an earlier start ended at (raised from its Jacobian)."""


def _near(J_u: np.ndarray, du: np.ndarray, s2: float) -> bool:
    """Whether the linear model puts ``du`` within ``JOIN`` of a sigma^2 rise of chi^2."""
    step = J_u @ du
    return bool(step @ step < JOIN * s2)


def solve(task: _Task, workers: Workers | None = None, known: tuple[LocalFit, ...] = ()) -> LocalFit:
    """Minimise over the parameters not in ``task.fixed`` from ``task.start``.

    The search works in coordinates u of each parameter's size
    (:func:`.derivatives.search_coordinates`); ``workers`` (optional) run each Jacobian's
    perturbed runs. A search that comes within ``JOIN`` of a fit in ``known`` (all
    parameters free) stops there: it has found the same minimum, and its further runs
    would only repeat that fit's.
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
    to_p, to_u, dp_du = search_coordinates(model, free)

    def values(u: np.ndarray) -> np.ndarray:
        full = base.copy()
        full[free] = np.clip(to_p(u), lower, upper)
        return full

    u_lower, u_upper = to_u(lower), to_u(upper)
    # a start on a bound: least_squares needs it strictly inside
    inset = np.where(np.isfinite(u_upper - u_lower), 1e-10 * (u_upper - u_lower), 0.0)
    u0 = np.clip(to_u(np.clip(base[free], lower, upper)), u_lower + inset, u_upper - inset)

    dof = max(model.data().size - len(free), 1)
    minima = [(to_u(f.x[free]), 2.0 * f.cost / dof) for f in known if not fixed and f.ok]
    last: dict[str, np.ndarray] = {}
    evaluations = [0]

    def residuals(u: np.ndarray) -> np.ndarray:
        evaluations[0] += 1
        return model.residuals(values(u))

    def jac(u: np.ndarray, *_: object) -> np.ndarray:
        # the previous step's Jacobian decides, before this one's runs are spent
        if "J" in last and any(_near(last["J"], u - m, s2) for m, s2 in minima):
            raise _Joined(u)
        x = values(u)
        J = jacobian(model, x, DIFF_STEP, workers, columns=free, central=False)
        last["J"] = J[:, free] * dp_du(x[free])
        return last["J"]

    try:
        sol = least_squares(
            residuals, u0, jac=jac, bounds=(u_lower, u_upper), method="trf",
            loss=task.loss, f_scale=task.f_scale, x_scale=1.0,
            max_nfev=task.max_nfev, xtol=XTOL, ftol=FTOL, gtol=None,  # gtol is absolute: off
        )
        u_end, message = sol.x, sol.message
    except _Joined as joined:
        u_end, message = joined.args[0], JOINED
    prediction = model.predict(values(u_end))  # remembered: no new run
    r = model.residuals_of(prediction)
    return LocalFit(values(u_end), 0.5 * float(r @ r), evaluations[0], base, message, prediction.ok,
                    prediction, last.get("J"))


def _repeats(model: ModelTrack, later: LocalFit, earlier: list[LocalFit]) -> bool:
    """Whether ``later`` (all parameters free) ended at the minimum of an ``earlier`` start:
    it stopped there, or, run beside them, its last Jacobian's linear model puts its end
    within ``JOIN`` of one's (the rule a search that follows them stops by)."""
    if later.message == JOINED:
        return True
    if later.jacobian is None:
        return False
    to_u = search_coordinates(model, list(range(model.n_free)))[1]
    dof = max(model.data().size - model.n_free, 1)
    return any(_near(later.jacobian, to_u(later.x) - to_u(f.x), 2.0 * f.cost / dof) for f in earlier if f.ok)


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
    cost surface with more than one minimum). Of the fits at one minimum, the earliest start's
    is the best (:func:`_repeats`), so the best fit is the same whether the starts ran one
    after another (each later one stopping where an earlier one ended) or side by side.
    """
    if loss not in _LOSSES:
        raise ValueError(f"loss must be one of {', '.join(_LOSSES)}")
    initial = np.array([p.initial for p in model.free])
    candidates = [initial, *grid_starts(model)]
    # the grid's runs as one batch, or one batch per worker
    costs = [0.5 * float(r @ r) for r in workers.map_batches(model.residuals_many, candidates)]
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
    if workers.jobs > 1 and len(tasks) >= workers.jobs:  # the starts fill the workers: one each
        fits = workers.map(solve, tasks)
    else:  # one after the other (each stops where an earlier one ended), Jacobians in parallel
        fits = []
        for task in tasks:
            fits.append(solve(task, workers if workers.jobs > 1 else None, tuple(fits)))
    distinct = [f for k, f in enumerate(fits) if not _repeats(model, f, fits[:k])]
    best = min(distinct, key=lambda f: f.cost)
    return best, fits
