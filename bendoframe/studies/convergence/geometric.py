"""Geometric (spectral) convergence: error ~ 10^(-r N), and its rate r in digits per degree.

A spectral scheme's error in a smooth quantity falls like rho^-N with the degree N, so an
algebraic order fitted to three degrees (Richardson's p in error ~ N^-p) grows without
bound along the ladder and means nothing. Here the reference is the finest degree of the
series (its error is rho^-(N_max - N) times smaller than that of each coarser degree), and
the rate r = log10(rho) is the slope of a least-squares line through log10|q_N - q_ref|
against N, over the degrees whose error stands above the integrator's (``floor``).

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
    """The fitted rate: ``digits_per_degree`` = r in error ~ C 10^(-r N), over ``degrees``."""

    digits_per_degree: float | None
    degrees: tuple[int, ...]
    reason: str = ""


def finest_reference(degrees: Sequence[int], values: Sequence[Value]) -> RichardsonEstimate:
    """The finest degree's value as the reference; its uncertainty the change from the
    next coarser degree (an upper bound once the error falls geometrically)."""
    if not degrees:
        return RichardsonEstimate(None, None, None, (), reason="no setting of the reference series succeeded")
    order = np.argsort(degrees)
    n = [int(degrees[i]) for i in order]
    q = [values[i] for i in order]
    uncertainty = distance(q[-1], q[-2]) if len(q) > 1 else None
    return RichardsonEstimate(None, q[-1], uncertainty, tuple(1.0 / k for k in n),
                              reason=f"finest degree N = {n[-1]} (geometric convergence)")


def geometric_rate(degrees: Sequence[int], errors: Sequence[float], floor: float = 0.0) -> GeometricRate:
    """Fit log10(error) = a - r N over the degrees whose error exceeds ``floor``.

    ``errors`` are distances to the reference (the reference's own degree, whose error is
    zero by construction, is left out). At least two degrees are needed.
    """
    pairs = [(int(n), float(e)) for n, e in zip(degrees, errors) if e is not None and e > max(floor, 0.0)]
    if len(pairs) < 2:
        return GeometricRate(None, tuple(n for n, _ in pairs),
                             reason="fewer than two degrees with an error above the integrator's")
    n = np.array([p[0] for p in pairs], dtype=float)
    log_error = np.log10([p[1] for p in pairs])
    slope, _ = np.polyfit(n, log_error, 1)
    rate = -float(slope)
    if not math.isfinite(rate):
        return GeometricRate(None, tuple(int(k) for k in n), reason="the fit is not finite")
    return GeometricRate(rate, tuple(int(k) for k in n))


def finest_estimate(rows: Iterable[Row], order: float | None = None) -> RichardsonEstimate:
    """The finest degree as the reference of a geometrically converging series (``order``
    is accepted for the study's estimate signature and unused)."""
    ok = [r for r in rows if r.ok]
    return finest_reference([r.setting.cells for r in ok], [r.value for r in ok])


def series_rates(rows: list[Row], ref: RichardsonEstimate) -> list[tuple[tuple[str, str, float], GeometricRate]]:
    """The geometric rate of every series against the reference. Errors below 100 rtol
    of the value are the integrator's rather than the degree's, and are left out of the fit."""
    if ref.limit is None:
        return []
    groups: dict[tuple[str, str, float], list[Row]] = {}
    for r in rows:
        if r.ok and r.error is not None and r.error > 0.0:
            groups.setdefault(r.setting.series, []).append(r)
    out = []
    for series, members in groups.items():
        members.sort(key=lambda r: r.setting.cells)
        floor = 100.0 * series[2] * magnitude(ref.limit)
        out.append((series, geometric_rate([r.setting.cells for r in members], [r.error for r in members], floor)))
    return out
