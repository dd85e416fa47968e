"""A Bayesian posterior of the free parameters by ensemble MCMC (emcee, the ``fit`` extra).

The likelihood is Gaussian in the weighted residuals, ``log L = -chi^2 / (2 s^2)``, with
``s^2 = 1`` when the track states its uncertainties and otherwise the residual variance of
the best fit (the noise is estimated once, then held fixed). The prior is uniform inside
each parameter's bounds (improper where unbounded); a parameter vector whose scene is
invalid or whose run fails has zero posterior.

The walkers start from the fit's Laplace approximation, the Gaussian with the fit's
covariance around the best fit, so that a short burn-in suffices where the posterior is
near Gaussian. They move by a proposal drawn from that approximation
(:mod:`.laplace_move`) and by emcee's differential-evolution moves (``MOVES``), until the
chain is long enough by emcee's autocorrelation criterion (or for the steps asked). The
model runs at the setting of :mod:`.sampling_setting`.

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
from bendoframe.studies.fit.laplace_move import LaplaceProposal
from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.parameters import FreeParameter
from bendoframe.studies.fit.posterior_summary import AUTOCORR_TOL, Posterior
from bendoframe.studies.fit.sampling_setting import sampling_model
from bendoframe.studies.fit.workers import Workers

#: Steps discarded first, and walkers per free parameter (at least ``MIN_WALKERS``). A move's
#: walkers run as one batch, so more walkers cost less per sample: on the benchmark's
#: posterior 32 walkers gave ~2 000 independent samples for 72 s of CPU, 8 walkers ~530 for
#: 54 s (docs/fitting.md).
BURN, WALKERS_PER_PARAMETER, MIN_WALKERS = 50, 4, 32
#: Without a given number of steps the chain runs until it is long enough: at a check every
#: ``CHECK_EVERY`` steps, the steps kept after the burn-in are at least ``LENGTH_MARGIN`` times
#: emcee's criterion (``AUTOCORR_TOL`` tau, tau estimated from the chain so far), or the chain
#: has ``MAX_STEPS``. The margin: tau estimated from a chain that has just met the criterion
#: is low, so that on twelve chains on Gaussians (docs/fitting.md) one stopped at 50
#: estimated tau kept 34 to 50 of the tau estimated from 2000 steps, and with the margin 50
#: to 67 (tests/benchmarks/chain_moves.py).
CHECK_EVERY, LENGTH_MARGIN, MAX_STEPS = 25, 1.25, 5000
#: The moves, by weight: ``"laplace"`` is the independence proposal from the fit's Laplace
#: approximation (:mod:`.laplace_move`), the others emcee's differential-evolution moves
#: (the mix emcee's tutorial on moves uses), which need no approximation and keep the chain
#: mixing where the posterior is far from it. On a Gaussian of the benchmark posterior's
#: shape (nu and t0, correlated by 0.978) with 32 walkers the mix's autocorrelation time is 3.0
#: steps against 9.4 for the differential-evolution moves alone (docs/fitting.md). Without a
#: positive definite covariance there is no approximation to propose from: the
#: differential-evolution moves alone, in the same proportion.
MOVES = (("laplace", 0.5), ("DEMove", 0.4), ("DESnookerMove", 0.1))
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


@dataclass
class _Shared:
    """A vectorised log probability with its rows split among the workers, each share one call.

    An interrupt (Ctrl-C, SIGTERM) during an evaluation is kept, not raised through emcee,
    which would print every walker's position and a traceback to standard output (where
    ``--json`` goes) before passing it on: the evaluation gives -inf (every proposal of the
    step rejected) and :func:`sample` raises the interrupt once the step is over (or at once,
    in the start's evaluation, which it makes itself).
    """

    log_probability: Callable[[np.ndarray], np.ndarray]
    workers: Workers
    interrupt: KeyboardInterrupt | None = None

    def __call__(self, rows: np.ndarray) -> np.ndarray:
        if self.interrupt is None:
            try:
                return np.array(self.workers.map_batches(_Rows(self.log_probability), list(rows)))
            except KeyboardInterrupt as interrupt:
                self.interrupt = interrupt
        return np.full(len(rows), -math.inf)


def sample_fit(fitted: TrackFit, workers: Workers, **options) -> Posterior:
    """The posterior of a fitted track around its best fit (``options``: those of :func:`sample`).

    The chain's runs use the cheapest setting of :data:`.sampling_setting.SAMPLING_LADDER`
    whose error at the best fit is within the fit's rule (one or two runs to measure it),
    which the batched integrator advances for all the walkers of a move together.
    """
    model, unc = fitted.model, fitted.uncertainty
    variance = 1.0 if model.track.has_uncertainties else unc.residual_variance
    if not variance > 0:
        raise FitInputError("--posterior: the best fit leaves no residuals, so without stated "
                            "uncertainties (sigma columns) the noise, and the posterior's width, is unknown")
    # the fit's covariance carries its residual variance; the likelihood's carries `variance`
    ratio = variance / unc.residual_variance if unc.residual_variance > 0 else math.nan
    laplace = unc.covariance * ratio
    dof = fitted.residuals.size - model.n_free
    chain_model, numerical, level = sampling_model(model, fitted.numerical, fitted.best.x, fitted.residuals, dof)
    post = sample(_LogProbability(chain_model, variance), model.free, fitted.best.x, laplace, workers, **options)
    post.numerics = {**(numerical.as_dict() if numerical is not None else {}), "sampling_ladder_level": level}
    return post


def sample(
    log_probability: Callable[[np.ndarray], np.ndarray],
    free: Sequence[FreeParameter],
    center: np.ndarray,
    covariance: np.ndarray,
    workers: Workers,
    *,
    steps: int | None = None,
    burn: int = BURN,
    walkers: int | None = None,
    seed: int = 0,
    on_step: Callable[[int], None] | None = None,
) -> Posterior:
    """Run emcee's ensemble sampler from the Gaussian ``N(center, covariance)``.

    ``log_probability`` is vectorised: it takes walkers' positions, shape ``(n, ndim)``, and
    gives their log posteriors, shape ``(n,)``; it must be picklable when ``workers`` has a
    pool, which then evaluates a share of the rows in each worker. ``steps`` fixes the chain's
    length; ``None`` runs it until it is long enough (``CHECK_EVERY``, ``LENGTH_MARGIN``,
    ``MAX_STEPS``). ``on_step`` is called with the steps done after each step (a progress bar).
    """
    with needs("a posterior (bendoframe fit --posterior)", "fit"):
        import emcee

    ndim = len(free)
    nwalkers = walkers or default_walkers(ndim)
    rng = np.random.default_rng(seed)
    center, covariance = np.asarray(center, float), np.asarray(covariance, float)
    factor, proper = _factor(covariance, free)
    start = _start(center, factor, free, nwalkers, rng)
    shared = _Shared(log_probability, workers)
    sampler = emcee.EnsembleSampler(nwalkers, ndim, shared, moves=_moves(emcee, center, factor if proper else None),
                                    vectorize=True)
    sampler.random_state = np.random.RandomState(seed).get_state()  # reproducible moves
    times = (time.perf_counter(), time.process_time(), workers.worker_cpu_s)
    done, accepted = 0, np.zeros(nwalkers)  # the steps finished with every walker's evaluation made
    try:
        first = shared(start)  # here, not in emcee: an interrupt now has no step to finish
        if shared.interrupt is not None:
            raise shared.interrupt
        for k, _ in enumerate(sampler.sample(emcee.State(start, log_prob=first),
                                             iterations=MAX_STEPS if steps is None else steps), start=1):
            if shared.interrupt is not None:  # step k's proposals were rejected unevaluated: not kept
                raise shared.interrupt
            done, accepted = k, sampler.backend.accepted.copy()
            if on_step is not None:
                on_step(done)
            if steps is None and done % CHECK_EVERY == 0 and _long_enough(sampler, done, burn):
                break
    except KeyboardInterrupt as interrupt:
        raise ChainInterrupted(_summary(emcee.autocorr, sampler, free, done, accepted, burn, times, workers, steps is None,
                                        interrupted=True)) from interrupt
    return _summary(emcee.autocorr, sampler, free, done, accepted, burn, times, workers, steps is None)


class ChainInterrupted(KeyboardInterrupt):
    """An interrupt (Ctrl-C, SIGTERM) during the chain, carrying the chain up to its last
    finished step as a :class:`Posterior` marked ``interrupted``."""

    def __init__(self, posterior: Posterior) -> None:
        super().__init__(f"the chain was interrupted after {posterior.steps} steps")
        self.posterior = posterior


def _summary(autocorr, sampler, free: Sequence[FreeParameter], done: int, accepted: np.ndarray, burn: int,
             times: tuple[float, float, float], workers: Workers, until: bool, interrupted: bool = False) -> Posterior:
    """The chain's first ``done`` steps (``accepted``: each walker's accepted proposals in them)
    after the burn-in, and what they say (``autocorr``: emcee's module of that name)."""
    wall_s = time.perf_counter() - times[0]
    cpu_s = time.process_time() - times[1] + workers.worker_cpu_s - times[2]
    ndim = len(free)
    chain = sampler.get_chain()[:done] if done else np.empty((0, sampler.nwalkers, ndim))
    tau, trusted = np.full(ndim, math.nan), False
    if done > burn:
        try:
            tau = autocorr.integrated_time(chain[burn:], tol=AUTOCORR_TOL)
            trusted = True
        except autocorr.AutocorrError as exc:
            # shorter than AUTOCORR_TOL tau: the error carries the estimate that quiet=True
            # would return (with a logged warning: the report says so instead)
            tau = exc.tau
    tau = np.asarray(tau, float)
    return Posterior(
        keys=[p.key for p in free], samples=chain[burn:].reshape(-1, ndim),
        walkers=sampler.nwalkers, steps=done, burn=burn,
        acceptance=float(np.mean(accepted)) / done if done else math.nan,
        autocorrelation_time=tau, long_enough=trusted and bool(np.all(np.isfinite(tau))) and not interrupted,
        evaluations=sampler.nwalkers * (done + 1), wall_s=wall_s, cpu_s=cpu_s, until_long_enough=until,
        interrupted=interrupted,
    )


def _long_enough(sampler, done: int, burn: int) -> bool:
    """Whether the chain so far keeps ``LENGTH_MARGIN`` times the steps emcee's criterion asks."""
    if done <= burn:
        return False
    tau = sampler.get_autocorr_time(discard=burn, tol=0)
    return bool(np.all(np.isfinite(tau)) and done - burn >= LENGTH_MARGIN * AUTOCORR_TOL * float(np.max(tau)))


def _moves(emcee, center: np.ndarray, factor: np.ndarray | None) -> list:
    """emcee's moves of ``MOVES`` with their weights; without a factor, no Laplace proposal."""
    out = []
    for name, weight in MOVES:
        if name == "laplace":
            if factor is not None:
                out.append((emcee.moves.MHMove(LaplaceProposal(center, factor)), weight))
        else:
            out.append((getattr(emcee.moves, name)(), weight))
    return out


def _factor(covariance: np.ndarray, free: Sequence[FreeParameter]) -> tuple[np.ndarray, bool]:
    """A Cholesky factor of ``covariance`` and true; or, where it is not finite and positive
    definite (a degenerate or undetermined parameter), independent spreads and false: the
    standard error where it is finite, else a hundredth of the parameter's size."""
    try:
        factor = np.linalg.cholesky(covariance)
    except np.linalg.LinAlgError:  # not positive definite
        factor = np.full_like(covariance, np.nan)
    if np.all(np.isfinite(factor)):
        return factor, True
    var = np.diag(covariance)
    ok = np.isfinite(var) & (var > 0)
    return np.diag(np.where(ok, np.sqrt(np.where(ok, var, 1.0)), [1e-2 * p.scale for p in free])), False


def _start(center: np.ndarray, factor: np.ndarray, free: Sequence[FreeParameter], nwalkers: int,
           rng: np.random.Generator) -> np.ndarray:
    """Walkers drawn from ``N(center, factor @ factor.T)`` inside the bounds (a draw outside
    them is drawn again, at most ``_REDRAWS`` times, then clipped)."""
    lower = np.array([p.lower for p in free])
    upper = np.array([p.upper for p in free])
    walkers = center + rng.standard_normal((nwalkers, len(free))) @ factor.T
    for _ in range(_REDRAWS):
        out = np.any((walkers < lower) | (walkers > upper), axis=1)
        if not out.any():
            break
        walkers[out] = center + rng.standard_normal((int(out.sum()), len(free))) @ factor.T
    return np.clip(walkers, lower, upper)
