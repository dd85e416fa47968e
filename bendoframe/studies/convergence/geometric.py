"""Geometric (spectral) convergence: error ~ 10^(-r n), and its rate r in digits per unit of n.

A spectral scheme's error in a smooth quantity falls like rho^-n with its resolution n
(for spectral-pressure the degree N of the pressure polynomial), so an algebraic order
fitted to three resolutions (Richardson's p in error ~ n^-p) grows without bound along the
ladder and means nothing. Here the reference is the finest resolution of the series (its
error is rho^-(n_max - n) times smaller than that of each coarser one), and the rate
r = log10(rho) is the slope of a least-squares line through log10|q_n - q_ref| against n,
over the resolutions whose error stands above the integrator's (``floor``).

References
----------
L. N. Trefethen, *Approximation Theory and Approximation Practice* (SIAM 2013), ch. 8:
a function analytic in a Bernstein ellipse of parameter rho has Chebyshev interpolants
converging like rho^-N.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from bendoframe.studies.convergence.richardson import RichardsonEstimate, Value, distance, magnitude
from bendoframe.studies.convergence.table import Row


@dataclass(frozen=True)
class GeometricRate:
    """The fitted rate: ``digits_per_unit`` = r in error ~ C 10^(-r n), over ``resolutions``
    (for spectral-pressure, digits per degree)."""

    digits_per_unit: float | None
    resolutions: tuple[int, ...]
    reason: str = ""


def finest_reference(resolutions: Sequence[int], values: Sequence[Value], name: str = "n") -> RichardsonEstimate:
    """The finest resolution's value as the reference; its uncertainty the change from the
    next coarser one (an upper bound once the error falls geometrically). ``name`` is the
    resolution's, for the reason the table shows."""
    if not resolutions:
        return RichardsonEstimate(None, None, None, (), reason="no setting of the reference series succeeded")
    order = np.argsort(resolutions)
    n = [int(resolutions[i]) for i in order]
    q = [values[i] for i in order]
    uncertainty = distance(q[-1], q[-2]) if len(q) > 1 else None
    return RichardsonEstimate(None, q[-1], uncertainty, tuple(1.0 / k for k in n),
                              reason=f"finest {name} {n[-1]} (geometric convergence)")


def geometric_rate(resolutions: Sequence[int], errors: Sequence[float], floor: float = 0.0) -> GeometricRate:
    """Fit log10(error) = a - r n over the resolutions whose error exceeds ``floor``.

    ``errors`` are distances to the reference (the reference's own resolution, whose error
    is zero by construction, is left out). At least two resolutions are needed.
    """
    pairs = [(int(n), float(e)) for n, e in zip(resolutions, errors) if e is not None and e > max(floor, 0.0)]
    if len(pairs) < 2:
        return GeometricRate(None, tuple(n for n, _ in pairs),
                             reason="fewer than two resolutions with an error above the integrator's")
    n = np.array([p[0] for p in pairs], dtype=float)
    log_error = np.log10([p[1] for p in pairs])
    slope, _ = np.polyfit(n, log_error, 1)
    rate = -float(slope)
    if not math.isfinite(rate):
        return GeometricRate(None, tuple(int(k) for k in n), reason="the fit is not finite")
    return GeometricRate(rate, tuple(int(k) for k in n))


def finest_estimate(rows: Iterable[Row], order: float | None = None) -> RichardsonEstimate:
    """The finest resolution as the reference of a geometrically converging series
    (``order`` is accepted for the study's estimate signature and unused)."""
    ok = [r for r in rows if r.ok]
    name = ok[0].setting.resolution_name if ok else "n"
    return finest_reference([r.setting.resolution for r in ok], [r.value for r in ok], name)


def series_rates(rows: list[Row], ref: RichardsonEstimate) -> list[tuple[tuple[str, str, float], GeometricRate]]:
    """The geometric rate of every series against the reference. Errors below 100 rtol
    of the value are the integrator's rather than the resolution's, and are left out of the fit."""
    if ref.limit is None:
        return []
    groups: dict[tuple[str, str, float], list[Row]] = {}
    for r in rows:
        if r.ok and r.error is not None and r.error > 0.0:
            groups.setdefault(r.setting.series, []).append(r)
    out = []
    for series, members in groups.items():
        members.sort(key=lambda r: r.setting.resolution)
        floor = 100.0 * series[2] * magnitude(ref.limit)
        out.append((series, geometric_rate([r.setting.resolution for r in members],
                                           [r.error for r in members], floor)))
    return out
