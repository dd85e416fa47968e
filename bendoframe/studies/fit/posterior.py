"""A Bayesian posterior of the free parameters by ensemble MCMC (emcee, the ``fit`` extra).

The likelihood is Gaussian in the weighted residuals, ``log L = -chi^2 / (2 s^2)``, with
``s^2 = 1`` when the track states its uncertainties and otherwise the residual variance of
the best fit (the noise is estimated once, then held fixed). The prior is uniform inside
each parameter's bounds (improper where unbounded); a parameter vector whose scene is
invalid or whose run fails has zero posterior. The walkers start in a small ball around
the least-squares fit, so the chain spends its first steps (``burn``) spreading out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bendoframe.extras import needs
from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.workers import Workers


@dataclass
class Posterior:
    """The chain after burn-in, flattened, and per-parameter quantiles (16, 50, 84 %)."""

    keys: list[str]
    samples: np.ndarray
    acceptance: float
    autocorrelation_time: list[float]
    quantiles: dict[str, tuple[float, float, float]]

    def as_dict(self) -> dict:
        return {
            "samples": int(self.samples.shape[0]),
            "acceptance": self.acceptance,
            "autocorrelation_time": [t if math.isfinite(t) else None for t in self.autocorrelation_time],
            "quantiles_16_50_84": {k: list(q) for k, q in self.quantiles.items()},
        }


@dataclass(frozen=True)
class _LogProbability:
    """Picklable log posterior, so that a process pool can evaluate the walkers."""

    model: ModelTrack
    variance: float

    def __call__(self, values: np.ndarray) -> float:
        for p, v in zip(self.model.free, values):
            if not p.lower <= v <= p.upper:
                return -math.inf
        prediction = self.model.predict(values)
        if not prediction.ok:
            return -math.inf
        r = self.model.residuals_of(prediction)
        return -0.5 * float(r @ r) / self.variance


class _Pool:
    """The ``map`` emcee asks of a pool, on our workers."""

    def __init__(self, workers: Workers) -> None:
        self.workers = workers

    def map(self, fn, items):
        return self.workers.map(fn, items)


def sample(
    model: ModelTrack,
    best: np.ndarray,
    standard_errors: np.ndarray,
    variance: float,
    workers: Workers,
    *,
    steps: int = 300,
    burn: int = 100,
    walkers: int | None = None,
    seed: int = 0,
) -> Posterior:
    """Run emcee's affine-invariant ensemble sampler from around ``best``."""
    with needs("a posterior (bendoframe fit --posterior)", "fit"):
        import emcee

    ndim = model.n_free
    nwalkers = walkers or max(8, 4 * ndim)
    rng = np.random.default_rng(seed)
    spread = np.array([se if math.isfinite(se) and se > 0 else 1e-2 * p.scale
                       for se, p in zip(standard_errors, model.free)])
    lower = np.array([p.lower for p in model.free])
    upper = np.array([p.upper for p in model.free])
    start = np.clip(best + 0.1 * spread * rng.standard_normal((nwalkers, ndim)), lower, upper)
    sampler = emcee.EnsembleSampler(nwalkers, ndim, _LogProbability(model, variance),
                                    pool=_Pool(workers) if workers.jobs > 1 else None)
    sampler.random_state = np.random.RandomState(seed).get_state()  # reproducible moves
    sampler.run_mcmc(start, steps, progress=False)
    chain = sampler.get_chain(discard=min(burn, steps - 1), flat=True)
    tau = sampler.get_autocorr_time(discard=min(burn, steps - 1), quiet=True, tol=0)
    keys = model.keys
    quantiles = {k: tuple(float(q) for q in np.percentile(chain[:, i], [16, 50, 84])) for i, k in enumerate(keys)}
    return Posterior(keys, chain, float(np.mean(sampler.acceptance_fraction)), [float(t) for t in tau], quantiles)
