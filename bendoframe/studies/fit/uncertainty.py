"""Standard errors, correlations and chi^2 of a least-squares fit from its Jacobian.

Near the best fit the weighted residuals are r(p) ~ r(p*) + J (p - p*), so the covariance
of the estimate is ``s^2 (J^T J)^-1`` with the residual variance ``s^2 = sum r^2 / (n - k)``
for n measured positions and k free parameters (the estimate scipy's ``curve_fit`` gives
by default). With per-point uncertainties the residuals are in units of sigma and
``s^2`` is the reduced chi^2: near 1 when the model and the stated sigmas agree.

The inverse is taken through the singular values of J scaled to each parameter's size.
A direction of parameter space that changes the track by less than ``RCOND`` of the best
determined direction is a degeneracy (the parameters enter the model only through one
combination, or the track does not see them); its parameters get an infinite standard
error rather than a large, meaningless number.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Singular values below this fraction of the largest are taken as exact degeneracies.
#: Below 1e-3 the weak direction's error is over 1000 times the strong one's: unless the
#: strong one is determined to 0.1 %, the weak one is not determined at all. The
#: covariance's Jacobian (central differences, see ``derivatives.JACOBIAN_STEP``) carries
#: the runs' noise, so an exactly degenerate pair shows a small but finite ratio (the
#: tests' E and b: 3e-3) and is reported by its correlation
#: (``fit_track.DEGENERATE_CORRELATION``); this test catches what is flatter still.
RCOND = 1e-3
#: A parameter whose share of a degenerate direction exceeds this is reported undetermined.
_SHARE = 0.1


@dataclass
class Uncertainty:
    """Covariance of the best fit and what it says about each parameter."""

    covariance: np.ndarray
    standard_errors: np.ndarray
    correlation: np.ndarray
    residual_variance: float
    dof: int
    singular_values: np.ndarray
    #: each degenerate direction of (scaled) parameter space, as weights per parameter
    degenerate: list[np.ndarray]


def uncertainty(J: np.ndarray, r: np.ndarray, scales: np.ndarray) -> Uncertainty:
    """The covariance ``s^2 (J^T J)^+`` of a fit with Jacobian ``J`` and residuals ``r``.

    ``scales`` (one per parameter) makes the degeneracy test independent of units.
    """
    n, k = J.shape
    dof = n - k
    s2 = float(r @ r) / dof if dof > 0 else float("nan")
    Js = J * scales  # d r / d (p / scale)
    _, S, Vt = np.linalg.svd(Js, full_matrices=False)
    keep = S > RCOND * S[0] if S.size and S[0] > 0 else np.zeros(S.size, bool)
    inv = (Vt[keep].T / S[keep] ** 2) @ Vt[keep]
    cov = s2 * inv * np.outer(scales, scales)
    degenerate = [Vt[i] for i in np.nonzero(~keep)[0]]
    se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    for direction in degenerate:
        se[np.abs(direction) > _SHARE] = np.inf
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.sqrt(np.diag(cov))
        corr = cov / np.outer(d, d)
    corr[~np.isfinite(corr)] = np.nan
    np.fill_diagonal(corr, 1.0)
    return Uncertainty(cov, se, corr, s2, dof, S, degenerate)
