"""Richardson extrapolation with the observed order, and significant digits.

A quantity computed with mesh spacing h behaves, once the mesh is fine enough, like

    q(h) = q* + C h^p + o(h^p)

with q* the exact value and p the order of the scheme (2 for the supplement's
finite-volume scheme: second-order centred differences, section "Numerical solution").
Three spacings h1 > h2 > h3 determine p, C and q*; the observed p is the check that the
mesh really is in that asymptotic range, and q* is a reference better than any of the
three runs. Vector quantities (a wall shape) use the max norm of the differences for p
and extrapolate every component with that p.

References
----------
L. F. Richardson, Phil. Trans. R. Soc. A 226, 299 (1927); P. J. Roache, "Quantification
of uncertainty in computational fluid dynamics", Annu. Rev. Fluid Mech. 29, 123 (1997).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bendoframe.toolkit.roots import bracketed_root

Value = float | np.ndarray

_ORDER_BRACKET = (1e-6, 60.0)  # observed orders searched for; beyond 60, h^p underflows


def distance(a: Value, b: Value) -> float:
    """|a - b| for numbers, max |a_i - b_i| for arrays (the norm the study uses throughout)."""
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def magnitude(a: Value) -> float:
    """|a|, or max |a_i|: the scale an error is relative to."""
    return float(np.max(np.abs(np.asarray(a, dtype=float))))


@dataclass(frozen=True)
class RichardsonEstimate:
    """What a refinement sequence says about the exact value.

    Attributes
    ----------
    order
        The order the limit was extrapolated with: the observed one, or the assumed one
        if it was given; ``None`` if the sequence does not converge or is too short.
    limit
        The extrapolated value q*; ``None`` with ``order``.
    uncertainty
        An estimate of |q* - exact|: how much q* changes when its finest level is
        replaced by the next coarser one (the coarser triple, or pair for an assumed
        order); with no coarser level to compare, |q* - q_finest|, the correction itself
        (conservative: the extrapolation removes the leading error term).
    observed
        The observed order of the finest three levels, also when an order was assumed
        (the check that the mesh is in the asymptotic range); ``None`` if undefined.
    spacings
        The spacings used, coarse to fine.
    monotone
        True when successive differences have the same sign (scalars; always True for
        vectors): oscillating convergence makes the observed order unreliable.
    reason
        Why ``order`` or ``limit`` is missing; empty when they are there.
    """

    order: float | None
    limit: Value | None
    uncertainty: float | None
    spacings: tuple[float, ...]
    monotone: bool = True
    reason: str = ""
    observed: float | None = None


def observed_order(h: Sequence[float], q: Sequence[Value]) -> float:
    """The order p with ||q1 - q2|| / ||q2 - q3|| = (h1^p - h2^p) / (h2^p - h3^p).

    For a constant ratio r = h1/h2 = h2/h3 this is p = log(||q1 - q2|| / ||q2 - q3||) / log r;
    for any h1 > h2 > h3 the right-hand side increases with p, so p is found by bracketing.

    Raises
    ------
    ValueError
        If the spacings are not decreasing, a difference is zero, or the differences do
        not shrink fast enough for any positive order (the sequence is not converging).
    """
    h1, h2, h3 = (float(v) for v in h)
    if not h1 > h2 > h3 > 0.0:
        raise ValueError(f"spacings must decrease and be positive, got {h1:g}, {h2:g}, {h3:g}")
    d12, d23 = distance(q[0], q[1]), distance(q[1], q[2])
    if d12 == 0.0 or d23 == 0.0:
        raise ValueError("two levels give the same value: the order is undefined (no change with h)")
    target = math.log(d12 / d23)

    def mismatch(p: float) -> float:
        # log((h1^p - h2^p) / (h2^p - h3^p)) written with expm1 so that small p keeps its digits
        a = math.log(h2) * p + math.log(math.expm1(p * math.log(h1 / h2)))
        b = math.log(h3) * p + math.log(math.expm1(p * math.log(h2 / h3)))
        return a - b - target

    lo, hi = _ORDER_BRACKET
    if mismatch(lo) >= 0.0:
        raise ValueError(
            f"differences {d12:.3g} then {d23:.3g}: they do not shrink with h, the sequence is "
            "not converging (refine further, or the quantity is dominated by another error)"
        )
    if mismatch(hi) <= 0.0:
        raise ValueError(f"differences {d12:.3g} then {d23:.3g}: observed order above {hi:g}")
    return bracketed_root(mismatch, lo, hi, xtol=1e-13)


def extrapolate(h2: float, h3: float, q2: Value, q3: Value, order: float) -> Value:
    """q* = q3 + (q3 - q2) h3^p / (h2^p - h3^p): the value at h = 0 of q* + C h^p through two points."""
    q2, q3 = np.asarray(q2, dtype=float), np.asarray(q3, dtype=float)
    ratio = (h3 / h2) ** order
    out = q3 + (q3 - q2) * ratio / (1.0 - ratio)
    return float(out) if out.ndim == 0 else out


def richardson(h: Sequence[float], q: Sequence[Value], order: float | None = None) -> RichardsonEstimate:
    """Extrapolate a refinement sequence to h = 0.

    Parameters
    ----------
    h
        Mesh spacings (1 / resolution, e.g. 1 / cells), any order; they are sorted coarse to fine.
    q
        The quantity at each spacing: numbers, or arrays of one shape.
    order
        Extrapolate with this order (the scheme's formal order) instead of the observed
        one: two levels suffice, and with three or more the observed order is still
        reported in ``observed``, the check that the assumption holds.

    Returns
    -------
    RichardsonEstimate
        Order, limit and uncertainty from the finest levels; the reason if there are none.
    """
    pairs = sorted(zip((float(v) for v in h), q), key=lambda item: -item[0])
    hs = tuple(p[0] for p in pairs)
    qs = [p[1] for p in pairs]
    if len(set(hs)) != len(hs):
        raise ValueError(f"each spacing may appear once, got {hs}")
    needed = 2 if order is not None else 3
    if len(hs) < needed:
        return RichardsonEstimate(None, None, None, hs, reason=f"needs {needed} levels, got {len(hs)}")
    monotone = _monotone(qs)
    try:
        observed = observed_order(hs[-3:], qs[-3:]) if len(hs) >= 3 else None
    except ValueError as exc:
        if order is None:
            return RichardsonEstimate(None, None, None, hs, monotone, reason=str(exc))
        observed = None
    p = float(order) if order is not None else observed
    limit = extrapolate(hs[-2], hs[-1], qs[-2], qs[-1], p)
    uncertainty = distance(limit, qs[-1])
    coarser = len(hs) >= (3 if order is not None else 4)
    if coarser:
        try:
            p_prev = p if order is not None else observed_order(hs[-4:-1], qs[-4:-1])
            uncertainty = distance(limit, extrapolate(hs[-3], hs[-2], qs[-3], qs[-2], p_prev))
        except ValueError:
            pass  # the coarser triple is not asymptotic: keep the conservative bound
    return RichardsonEstimate(p, limit, uncertainty, hs, monotone, observed=observed)


def successive_orders(h: Sequence[float], q: Sequence[Value]) -> list[float | None]:
    """The observed order of every consecutive triple, coarse to fine (``None`` where undefined).

    A sequence in its asymptotic range shows these settling on the scheme's order.
    """
    pairs = sorted(zip((float(v) for v in h), q), key=lambda item: -item[0])
    out: list[float | None] = []
    for k in range(len(pairs) - 2):
        triple = pairs[k : k + 3]
        try:
            out.append(observed_order([p[0] for p in triple], [p[1] for p in triple]))
        except ValueError:
            out.append(None)
    return out


def _monotone(qs: list[Value]) -> bool:
    if any(np.ndim(v) for v in qs):
        return True
    steps = np.diff(np.asarray(qs, dtype=float))
    return bool(np.all(steps > 0) or np.all(steps < 0))


def significant_digits(error: float, reference: Value) -> float:
    """How many significant digits of ``reference`` a value with this error gets right.

    A value is correct to d significant digits when its error is at most half a unit in
    its d-th digit: |error| <= 0.5 * 10^(e - d + 1) with e = floor(log10 |reference|).
    This returns the d at which that holds with equality (so ``>= 4`` means "4 digits");
    ``inf`` for a zero error.

    Examples
    --------
    >>> round(significant_digits(0.5e-4, 0.9722), 12)
    4.0
    """
    if error == 0.0:
        return math.inf
    scale = magnitude(reference)
    if scale == 0.0:
        raise ValueError("significant digits of a zero reference are undefined")
    return math.floor(math.log10(scale)) + 1 - math.log10(2.0 * abs(error))
