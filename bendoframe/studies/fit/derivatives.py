"""Finite-difference Jacobians of a track's residuals, and the coordinates searches use.

Each column of a Jacobian costs one run (forward differences) or two (central), all
independent of each other, so they run together as one batch
(:meth:`ModelTrack.residuals_many`), or as one batch per worker of :class:`Workers`. The
time offset t0 is the exception: its perturbations only re-read the run at the same
physical parameters, which this process remembers (:meth:`ModelTrack.run`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.parameters import T0
from bendoframe.studies.fit.workers import Workers

#: Step of the covariance's central differences, as a fraction of each parameter's size.
#: Truncation error falls as step^2 and the runs' own noise (a run at rtol 1e-6 moves the
#: positions by ~1e-6 between neighbouring parameter values, a different step sequence)
#: grows as rtol / step. Measured on the benchmark's (nu, V_hat) fit, whose columns are
#: nearly parallel (correlation -0.9996): the small singular value of the scaled Jacobian
#: is 167 at a step of 1e-2 (standard errors 5.6 times too small, profiles flat over 4 of
#: them), and 29.0, 29.8, 29.5 at 3e-3, 1e-3, 3e-4, where the profile likelihood agrees.
#: Noise sets the other end: the exactly degenerate pair (E, b) of the tests keeps a
#: correlation of 0.99995 at 2e-3 and 0.99985 at 1e-3, against the 0.999 that reports it.
#: 2e-3 is inside the plateau and keeps that margin.
JACOBIAN_STEP = 2e-3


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
    # the perturbed runs as one batch, or one batch per worker
    runs = workers.map_batches(model.residuals_many, away) if workers is not None else model.residuals_many(away)
    found = iter(runs)
    for k, up, down in pairs:
        r_up, r_down = (next(found) if v is not x and model.free[k].key != T0 else model.residuals(v)
                        for v in (up, down))
        J[:, k] = (r_up - r_down) / (up[k] - down[k])
    return J


_Map = Callable[[np.ndarray], np.ndarray]


def search_coordinates(model: ModelTrack, free: list[int]) -> tuple[_Map, _Map, _Map]:
    """The search's coordinates u of the ``free`` parameters: maps u -> p, p -> u, dp/du.

    u = p / scale, or u = 1 + ln(p / scale) for a parameter bounded below by a positive
    number. Both are 1 at p = scale with du = dp / scale there, so scipy's relative
    ``xtol`` is a fraction of each parameter's size. The logarithm straightens the valley
    of parameters that enter nearly as a product: a small drop's speed depends on
    nu V_hat alone (t_X = 6 (1 - X) / (nu V_hat X)), and the benchmark's (nu, V_hat) fit
    has its cost low along V_hat ~ nu^-2.3, a power law: a straight line in
    (ln nu, ln V_hat) that Gauss-Newton steps follow instead of stepping off it (that
    fit from its worse start: 76 runs in p / scale, 36 here).
    """
    scale = np.array([p.scale for p in model.free])[free]
    lower = np.array([p.lower for p in model.free])[free]
    log = lower > 0.0

    def to_p(u: np.ndarray) -> np.ndarray:
        return np.where(log, scale * np.exp(np.where(log, u - 1.0, 0.0)), u * scale)

    def to_u(p: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return np.where(log, 1.0 + np.log(np.where(log, p, scale) / scale), p / scale)

    def dp_du(p: np.ndarray) -> np.ndarray:
        return np.where(log, p, scale)

    return to_p, to_u, dp_du
