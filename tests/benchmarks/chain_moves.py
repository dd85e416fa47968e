"""How fast the posterior chain's moves mix, on Gaussians the Laplace approximation gets right or wrong.

    python tests/benchmarks/chain_moves.py [--seeds 3] [--steps 2000] [--out FILE]

The target is a two-parameter Gaussian; the Laplace approximation the chain starts from and
proposes from is always the benchmark posterior's shape (nu and t0: standard deviations 0.007
and 0.005, correlated by 0.978), and the target is that shape (``exact``), twice as wide, half
as wide, or the same spreads without the correlation. For each set of moves: emcee's
integrated autocorrelation time (the largest over the parameters, median over the seeds) of a
chain of 32 walkers, ``--steps`` steps, the first 50 discarded, and the acceptance fraction.
The moves are ``posterior.MOVES`` (the Laplace proposal with the differential-evolution
moves), the differential-evolution moves alone (in their proportion), and the Laplace
proposal alone.

The second table is the stopping rule's reason for its margin: with ``posterior.MOVES``, at
checks every ``posterior.CHECK_EVERY`` steps, where a chain would stop at 50 tau estimated
from the chain so far and where it stops with ``posterior.LENGTH_MARGIN`` times that; for
each, the estimate there against tau from the whole chain of ``--steps`` steps, and how many
of those (truer) tau the stopped chain keeps.
"""

from __future__ import annotations

import argparse
import statistics
import warnings
from dataclasses import dataclass

import numpy as np
from bench_report import emit, head

from bendoframe.studies.fit.laplace_move import LaplaceProposal
from bendoframe.studies.fit.posterior import MOVES

MEAN = np.array([5.0, 0.001])
SD = np.array([0.007, 0.005])
LAPLACE = np.outer(SD, SD) * np.array([[1.0, 0.978], [0.978, 1.0]])
TARGETS = {"exact": LAPLACE, "twice as wide": 4.0 * LAPLACE, "half as wide": LAPLACE / 4.0,
           "uncorrelated": np.diag(SD**2)}
WALKERS, BURN = 32, 50


def _moves(emcee, which: str) -> list:
    factor = np.linalg.cholesky(LAPLACE)
    out = []
    for name, weight in MOVES:
        if name == "laplace" and which != "differential evolution":
            out.append((emcee.moves.MHMove(LaplaceProposal(MEAN, factor)), weight))
        elif name != "laplace" and which != "laplace alone":
            out.append((getattr(emcee.moves, name)(), weight))
    return out


@dataclass(frozen=True)
class _Gaussian:
    """The log density of a Gaussian target around MEAN (vectorised: one walker a row)."""

    precision: np.ndarray

    def __call__(self, rows: np.ndarray) -> np.ndarray:
        d = rows - MEAN
        return -0.5 * np.einsum("ij,jk,ik->i", d, self.precision, d)


def _sampler(emcee, target: np.ndarray, which: str, seed: int):
    """A sampler of ``target`` with the moves ``which`` and its walkers' start, drawn from the
    Laplace approximation."""
    rng = np.random.default_rng(seed)
    start = MEAN + rng.standard_normal((WALKERS, 2)) @ np.linalg.cholesky(LAPLACE).T
    sampler = emcee.EnsembleSampler(WALKERS, 2, _Gaussian(np.linalg.inv(target)), moves=_moves(emcee, which),
                                    vectorize=True)
    sampler.random_state = np.random.RandomState(seed).get_state()
    return sampler, start


def _tau(sampler) -> float:
    """emcee's estimate, largest over the parameters, however short the chain (it says so below)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return float(np.max(sampler.get_autocorr_time(discard=BURN, tol=0)))


def _chain(emcee, target: np.ndarray, which: str, steps: int, seed: int) -> tuple[float, float]:
    sampler, start = _sampler(emcee, target, which, seed)
    sampler.run_mcmc(start, steps)
    return _tau(sampler), float(np.mean(sampler.acceptance_fraction))


def _stopping(emcee, target: np.ndarray, steps: int, seed: int) -> list[tuple[int, float]]:
    """For 50 tau and for LENGTH_MARGIN x 50 tau: (the first check that keeps them, tau there);
    then (all the steps, tau from them)."""
    from bendoframe.studies.fit.posterior import CHECK_EVERY, LENGTH_MARGIN

    sampler, start = _sampler(emcee, target, "posterior.MOVES", seed)
    stops: dict[float, tuple[int, float]] = {}
    for done, _ in enumerate(sampler.sample(start, iterations=steps), start=1):
        if done % CHECK_EVERY == 0 and done > BURN:
            tau = _tau(sampler)
            for margin in (1.0, LENGTH_MARGIN):
                if margin not in stops and done - BURN >= margin * 50 * tau:
                    stops[margin] = (done, tau)
    return [stops.get(1.0, (0, float("nan"))), stops.get(LENGTH_MARGIN, (0, float("nan"))), (steps, _tau(sampler))]


def main(argv: list[str] | None = None) -> int:
    import emcee

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--out", default=None, help="append the report to this file")
    args = p.parse_args(argv)
    lines = [*head("chain_moves.py", argv), f"# emcee {emcee.__version__}",
             (f"{'target':<15} {'moves':<24} {'tau (steps)':>11} {'acceptance':>10}  ({WALKERS} walkers, "
              f"{args.steps} steps, {args.seeds} seeds; tau < {args.steps - BURN} / 50 = "
              f"{(args.steps - BURN) / 50:.0f} is trusted)")]
    for label, target in TARGETS.items():
        for which in ("posterior.MOVES", "differential evolution", "laplace alone"):
            runs = [_chain(emcee, target, which, args.steps, seed) for seed in range(args.seeds)]
            tau = statistics.median(t for t, _ in runs)
            accepted = statistics.median(a for _, a in runs)
            lines.append(f"{label:<15} {which:<24} {tau:11.2f} {accepted:10.2f}")
    lines.append(f"{'target':<15} {'seed':>4} {'tau, all':>8} | at 50 tau: {'stop':>5} {'tau':>6} {'kept/tau_all':>12} "
                 f"| with the margin: {'stop':>5} {'tau':>6} {'kept/tau_all':>12}")
    for label, target in TARGETS.items():
        for seed in range(args.seeds):
            (s50, t50), (sm, tm), (_, whole) = _stopping(emcee, target, args.steps, seed)
            lines.append(f"{label:<15} {seed:4d} {whole:8.2f} | {'':11}{s50:5d} {t50:6.2f} {(s50 - BURN) / whole:12.1f} "
                         f"| {'':17}{sm:5d} {tm:6.2f} {(sm - BURN) / whole:12.1f}")
    emit(lines, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
