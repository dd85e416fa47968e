"""A Bayesian posterior of the free parameters by ensemble MCMC (emcee, the ``fit`` extra).

The likelihood is Gaussian in the weighted residuals, ``log L = -chi^2 / (2 s^2)``, with
``s^2 = 1`` when the track states its uncertainties and otherwise the residual variance of
the best fit (the noise is estimated once, then held fixed). The prior is uniform inside
each parameter's bounds (improper where unbounded); a parameter vector whose scene is
invalid or whose run fails has zero posterior.

The walkers start from the fit's Laplace approximation, the Gaussian with the fit's
covariance around the best fit, so that a short burn-in suffices where the posterior is
near Gaussian. They move by emcee's differential-evolution moves (``MOVES``).

The log posterior is vectorised (emcee's ``vectorize=True``): emcee hands it the positions
of the walkers it moves, one row each, and their runs go together as one batch
(:meth:`~bendoframe.studies.fit.model_track.ModelTrack.predict_many`); with ``jobs > 1`` the
rows are split among the workers, each share one batch.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.fit.errors import FitInputError
from bendoframe.studies.fit.fit_track import TrackFit
from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.parameters import FreeParameter
from bendoframe.studies.fit.posterior_summary import AUTOCORR_TOL, Posterior
from bendoframe.studies.fit.workers import Workers

#: Steps per walker, steps discarded first, and walkers per free parameter (at least
#: ``MIN_WALKERS``). With ``MOVES`` the benchmark's two-parameter posterior (nu and t0,
#: correlated by 0.98) has an autocorrelation time of 7 steps (8 on a Gaussian of that
#: shape), so the 450 steps kept are the 50 tau emcee asks for with a margin: 4008 runs
#: (docs/fitting.md).
STEPS, BURN, WALKERS_PER_PARAMETER, MIN_WALKERS = 500, 50, 4, 8
#: emcee's differential-evolution moves (weights 0.8, 0.2, the mix emcee's tutorial on
#: moves uses): on a two-parameter Gaussian correlated by 0.98 with 8 walkers their
#: autocorrelation time is 8 steps against 32 for emcee's default stretch move, which
#: would need four times the runs for a chain of the same worth.
MOVES = (("DEMove", 0.8), ("DESnookerMove", 0.2))
#: Draws of the start from the Laplace approximation before a walker outside the bounds
#: is clipped into them.
_REDRAWS = 20


def default_walkers(n_free: int) -> int:
    """The walkers of a chain over ``n_free`` parameters unless told (``--walkers``)."""
    return max(MIN_WALKERS, WALKERS_PER_PARAMETER * n_free)


def least_walkers(n_free: int) -> int:
    """The fewest walkers the moves work with: emcee's red-blue moves need twice the
    parameters, and a differential-evolution move a pair in each half (4)."""
    return max(4, 2 * n_free)


@dataclass(frozen=True)
class _LogProbability:
    """The log posterior at walkers' positions (rows); picklable, so that a process pool can
    evaluate a share of them."""

    model: ModelTrack
    variance: float

    def __call__(self, rows: np.ndarray) -> np.ndarray:
        lower = np.array([p.lower for p in self.model.free])
        upper = np.array([p.upper for p in self.model.free])
        inside = np.flatnonzero(np.all((rows >= lower) & (rows <= upper), axis=1))
        out = np.full(len(rows), -math.inf)  # the prior: zero outside the bounds
        for k, prediction in zip(inside, self.model.predict_many([rows[k] for k in inside])):
            if prediction.ok:
                r = self.model.residuals_of(prediction)
                out[k] = -0.5 * float(r @ r) / self.variance
        return out


@dataclass(frozen=True)
class _Rows:
    """A vectorised log probability of a list of rows (a share of :class:`Workers.map_batches`)."""

    log_probability: Callable[[np.ndarray], np.ndarray]

    def __call__(self, rows: list[np.ndarray]) -> list[float]:
        return list(self.log_probability(np.array(rows)))


@dataclass(frozen=True)
class _Shared:
    """A vectorised log probability with its rows split among the workers, each share one call."""

    log_probability: Callable[[np.ndarray], np.ndarray]
    workers: Workers

    def __call__(self, rows: np.ndarray) -> np.ndarray:
        return np.array(self.workers.map_batches(_Rows(self.log_probability), list(rows)))


def sample_fit(fitted: TrackFit, workers: Workers, **options) -> Posterior:
    """The posterior of a fitted track around its best fit (``options``: those of :func:`sample`)."""
    model, unc = fitted.model, fitted.uncertainty
    variance = 1.0 if model.track.has_uncertainties else unc.residual_variance
    if not variance > 0:
        raise FitInputError("--posterior: the best fit leaves no residuals, so without stated "
                            "uncertainties (sigma columns) the noise, and the posterior's width, is unknown")
    # the fit's covariance carries its residual variance; the likelihood's carries `variance`
    ratio = variance / unc.residual_variance if unc.residual_variance > 0 else math.nan
    laplace = unc.covariance * ratio
    return sample(_LogProbability(model, variance), model.free, fitted.best.x, laplace, workers, **options)


def sample(
    log_probability: Callable[[np.ndarray], np.ndarray],
    free: Sequence[FreeParameter],
    center: np.ndarray,
    covariance: np.ndarray,
    workers: Workers,
    *,
    steps: int = STEPS,
    burn: int = BURN,
    walkers: int | None = None,
    seed: int = 0,
    on_step: Callable[[int], None] | None = None,
) -> Posterior:
    """Run emcee's ensemble sampler from the Gaussian ``N(center, covariance)``.

    ``log_probability`` is vectorised: it takes walkers' positions, shape ``(n, ndim)``, and
    gives their log posteriors, shape ``(n,)``; it must be picklable when ``workers`` has a
    pool, which then evaluates a share of the rows in each worker. ``on_step`` is called with
    the steps done after each step (a progress bar).
    """
    with needs("a posterior (bendoframe fit --posterior)", "fit"):
        import emcee

    ndim = len(free)
    nwalkers = walkers or default_walkers(ndim)
    rng = np.random.default_rng(seed)
    start = _start(np.asarray(center, float), np.asarray(covariance, float), free, nwalkers, rng)
    moves = [(getattr(emcee.moves, name)(), weight) for name, weight in MOVES]
    sampler = emcee.EnsembleSampler(nwalkers, ndim, _Shared(log_probability, workers), moves=moves, vectorize=True)
    sampler.random_state = np.random.RandomState(seed).get_state()  # reproducible moves
    wall0, cpu0, worker0 = time.perf_counter(), time.process_time(), workers.worker_cpu_s
    for done, _ in enumerate(sampler.sample(start, iterations=steps), start=1):
        if on_step is not None:
            on_step(done)
    wall_s = time.perf_counter() - wall0
    cpu_s = time.process_time() - cpu0 + workers.worker_cpu_s - worker0
    try:
        tau = sampler.get_autocorr_time(discard=burn, tol=AUTOCORR_TOL)
        trusted = True
    except emcee.autocorr.AutocorrError as exc:
        # shorter than AUTOCORR_TOL tau: the error carries the estimate that quiet=True
        # would return (with a logged warning: the report says so instead)
        tau, trusted = exc.tau, False
    tau = np.asarray(tau, float)
    return Posterior(
        keys=[p.key for p in free], samples=sampler.get_chain(discard=burn, flat=True),
        walkers=nwalkers, steps=steps, burn=burn,
        acceptance=float(np.mean(sampler.acceptance_fraction)),
        autocorrelation_time=tau, long_enough=trusted and bool(np.all(np.isfinite(tau))),
        evaluations=nwalkers * (steps + 1), wall_s=wall_s, cpu_s=cpu_s,
    )


def _start(center: np.ndarray, covariance: np.ndarray, free: Sequence[FreeParameter], nwalkers: int,
           rng: np.random.Generator) -> np.ndarray:
    """Walkers drawn from ``N(center, covariance)`` inside the bounds.

    A covariance that is not finite and positive definite (a degenerate or undetermined
    parameter) is replaced by independent spreads: the standard error where it is finite,
    else a hundredth of the parameter's size. A draw outside the bounds is drawn again.
    """
    lower = np.array([p.lower for p in free])
    upper = np.array([p.upper for p in free])
    try:
        factor = np.linalg.cholesky(covariance)
    except np.linalg.LinAlgError:  # not positive definite
        factor = np.full_like(covariance, np.nan)
    if not np.all(np.isfinite(factor)):
        var = np.diag(covariance)
        ok = np.isfinite(var) & (var > 0)
        factor = np.diag(np.where(ok, np.sqrt(np.where(ok, var, 1.0)), [1e-2 * p.scale for p in free]))
    walkers = center + rng.standard_normal((nwalkers, len(free))) @ factor.T
    for _ in range(_REDRAWS):
        out = np.any((walkers < lower) | (walkers > upper), axis=1)
        if not out.any():
            break
        walkers[out] = center + rng.standard_normal((int(out.sum()), len(free))) @ factor.T
    return np.clip(walkers, lower, upper)
