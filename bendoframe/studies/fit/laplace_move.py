"""A proposal drawn from the fit's Laplace approximation, for emcee's Metropolis-Hastings move.

Every walker it moves is proposed afresh, wherever it stands, from a multivariate Student t
with ``DF`` degrees of freedom centred on the best fit, its scale the fit's covariance widened
by ``WIDEN``: an *independence* proposal q. emcee's ``MHMove`` accepts it with the ratio
p(x') q(x) / (p(x) q(x')), which leaves the posterior p invariant whatever q is; q only sets
how fast the chain mixes. Where p is near the Laplace Gaussian the ratio is near one and a
walker forgets where it was in one or two steps; the t's heavy tails keep q(x) / q(x') bounded
where p is wider than the approximation, so no walker is stuck in a tail q neglects.

On a Gaussian of the benchmark posterior's shape (correlation 0.978) with 32 walkers this
move mixed with emcee's differential-evolution moves (``posterior.MOVES``) has an
autocorrelation time of 3.0 steps against 9.4 for the differential-evolution moves alone; 4.9
against 8.9 where p is twice as wide as the approximation and 6.1 against 9.3 where half as
wide. Where the approximation misses the shape (p uncorrelated) it is 15 against 8.8: the
chain is slower, not wrong, and runs until it is long enough
(``python tests/benchmarks/chain_moves.py``, docs/fitting.md).
"""

from __future__ import annotations

import numpy as np

#: Degrees of freedom of the proposal's t: tails heavier than any Gaussian's.
DF = 4.0
#: The proposal's scale, in units of the Laplace approximation's.
WIDEN = 1.2


class LaplaceProposal:
    """``proposal_function`` of ``emcee.moves.MHMove``: walkers drawn from the t around
    ``center`` whose scale matrix is ``factor @ factor.T`` (``factor``: a Cholesky factor of the
    Laplace covariance), widened by ``WIDEN``."""

    def __init__(self, center: np.ndarray, factor: np.ndarray) -> None:
        self.center = np.asarray(center, float)
        self.factor = WIDEN * np.asarray(factor, float)
        self.inverse = np.linalg.inv(self.factor)

    def log_density(self, x: np.ndarray) -> np.ndarray:
        """log q at each row of ``x``, up to a constant (which cancels in the ratio)."""
        z = (x - self.center) @ self.inverse.T
        return -0.5 * (DF + x.shape[1]) * np.log1p(np.sum(z * z, axis=1) / DF)

    def __call__(self, coords: np.ndarray, random: np.random.RandomState) -> tuple[np.ndarray, np.ndarray]:
        """Proposals for the walkers at ``coords`` and log q(x) - log q(x') for each."""
        n, ndim = coords.shape
        z = random.standard_normal((n, ndim))
        scale = np.sqrt(random.chisquare(DF, n) / DF)
        proposed = self.center + (z / scale[:, None]) @ self.factor.T
        return proposed, self.log_density(coords) - self.log_density(proposed)
