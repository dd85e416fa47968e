"""The narrowest half-gap on the whole strip, exactly where the deflection is a cubic."""

from __future__ import annotations

import math

import numpy as np


def narrowest_gap(system, y: np.ndarray) -> tuple[float, float]:
    """(h, x) at the smallest gap: the drop at its quadrature points and menisci, each dry
    cubic (eq. S20) at its ends and turning points."""
    xm, xp = system.menisci(y)
    g = system.gaps(y)
    c_minus, c_plus = system._dry_values(y)
    i = int(np.argmin(g.h))
    ends = g.ends.tolist()  # Python floats: the rest is scalar arithmetic
    candidates = [(g.h[i].item(), xm + g.length * system.zq[i].item()), (ends[0], xm), (ends[2], xp)]
    for cm, x0, a, b in ((c_minus.tolist(), xm, 0.0, xm), (c_plus.tolist(), xp, xp, 1.0)):
        c0, c1, c2, c3 = cm
        # w' = c1 + c2 d + c3 d^2 / 2 with d = x - x0: its real roots inside (a, b).
        xs = [x for x in (a, b, *(x0 + d for d in quadratic_roots(c3 / 2.0, c2, c1))) if a <= x <= b]
        if not xs:  # once a meniscus has passed an end
            continue
        h0 = [system._h0_value] * len(xs) if system.parallel else system._h0(np.array(xs)).tolist()
        candidates += [(h0k + c0 + (x - x0) * (c1 + (x - x0) * (c2 / 2.0 + (x - x0) * c3 / 6.0)), x)
                       for h0k, x in zip(h0, xs)]
    return min(candidates)


def quadratic_roots(a: float, b: float, c: float) -> list[float]:
    """The real roots of a d^2 + b d + c (a may vanish)."""
    if a == 0.0:
        return [] if b == 0.0 else [-c / b]
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return []
    q = -0.5 * (b + math.copysign(math.sqrt(disc), b))  # no cancellation
    return [q / a] + ([c / q] if q != 0.0 else [])
