"""What a posterior chain says: medians, credible intervals and whether the chain is long enough.

The credible intervals are equal-tailed: the 68 % interval runs from the 16th to the 84th
percentile of the samples, the 95 % one from the 2.5th to the 97.5th. The chain is long
enough by emcee's own criterion: its integrated autocorrelation time tau can be trusted
only from at least ``AUTOCORR_TOL`` (50) tau of steps kept after the burn-in
(``emcee.autocorr.integrated_time``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: The credible levels reported, each an equal-tailed interval.
LEVELS = (0.68, 0.95)
#: emcee's ``tol``: the chain must be at least this many autocorrelation times long.
AUTOCORR_TOL = 50


def credible_intervals(samples: np.ndarray) -> tuple[np.ndarray, dict[float, np.ndarray]]:
    """The median of each column of ``samples`` and its equal-tailed interval at each of ``LEVELS``.

    Returns the medians (one per column) and, per level, an array of shape (columns, 2);
    NaN where there are no samples (a chain interrupted in its burn-in).
    """
    if not samples.shape[0]:
        nan = np.full(samples.shape[1], math.nan)
        return nan, {level: np.full((samples.shape[1], 2), math.nan) for level in LEVELS}
    tails = [q for level in LEVELS for q in ((1.0 - level) / 2.0, (1.0 + level) / 2.0)]
    q = np.quantile(samples, [0.5, *tails], axis=0)
    intervals = {level: q[1 + 2 * i: 3 + 2 * i].T for i, level in enumerate(LEVELS)}
    return q[0], intervals


def _num(v: float) -> float | None:
    """JSON has no inf or NaN: both become ``null``."""
    return float(v) if math.isfinite(v) else None


@dataclass
class Posterior:
    """A chain after its burn-in, flattened over the walkers, and what it says.

    ``autocorrelation_time`` is emcee's estimate per parameter (in steps), given even when
    the chain is too short to trust it; ``long_enough`` is emcee's verdict (no
    ``AutocorrError`` at ``tol = AUTOCORR_TOL``) on a finite estimate. ``steps`` are the
    steps run (the first ``burn`` discarded). ``evaluations``
    counts the log-posterior evaluations (each a model run unless a remembered run
    served); ``wall_s`` and ``cpu_s`` are the sampling's times (CPU: this process and the
    pool's workers).
    """

    keys: list[str]
    samples: np.ndarray
    walkers: int
    steps: int
    burn: int
    acceptance: float
    autocorrelation_time: np.ndarray
    long_enough: bool
    evaluations: int
    wall_s: float
    cpu_s: float
    #: whether the chain ran until long enough (else for the ``steps`` asked)
    until_long_enough: bool = False
    #: whether an interrupt (Ctrl-C, SIGTERM) ended it: the chain up to its last finished step
    interrupted: bool = False
    #: the setting its runs used and its measured error (:mod:`.sampling_setting`), if measured
    numerics: dict = field(default_factory=dict)
    #: per parameter, and per level of ``LEVELS`` an array (parameters, 2): from the samples
    median: np.ndarray = field(init=False)
    intervals: dict[float, np.ndarray] = field(init=False)

    def __post_init__(self) -> None:
        self.median, self.intervals = credible_intervals(self.samples)

    @property
    def steps_kept(self) -> int:
        return self.steps - self.burn

    @property
    def steps_needed(self) -> int | None:
        """``AUTOCORR_TOL`` times the longest autocorrelation time (``None`` if it is not finite)."""
        tau = float(np.max(self.autocorrelation_time))
        return math.ceil(AUTOCORR_TOL * tau) if math.isfinite(tau) else None

    def as_dict(self) -> dict:
        """The numbers of the report (``bendoframe fit --json``, its ``posterior`` entry)."""
        parameters = {}
        for i, key in enumerate(self.keys):
            parameters[key] = {
                "median": _num(self.median[i]),
                **{f"interval_{round(100 * level)}": [_num(v) for v in self.intervals[level][i]]
                   for level in LEVELS},
                "autocorrelation_time": _num(self.autocorrelation_time[i]),
            }
        return {
            "walkers": self.walkers, "steps": self.steps, "burn": self.burn,
            "samples": int(self.samples.shape[0]),
            "acceptance": _num(self.acceptance),
            "parameters": parameters,
            "chain": {"tol": AUTOCORR_TOL, "steps_kept": self.steps_kept,
                      "steps_needed": self.steps_needed, "long_enough": self.long_enough,
                      "until_long_enough": self.until_long_enough, "interrupted": self.interrupted},
            "numerics": self.numerics,
            "evaluations": self.evaluations, "wall_s": self.wall_s, "cpu_s": self.cpu_s,
        }
