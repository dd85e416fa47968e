"""A root of a continuous function on a bracket, by Chandrupatla's method.

Chandrupatla (Adv. Eng. Software 28, 1997) keeps a bracket [a, b] and the point c it last
discarded; it steps by inverse quadratic interpolation through the three where that
interpolant is monotone on the bracket, by bisection otherwise, and never by less than the
tolerance. Like Brent's method it converges superlinearly on smooth functions and never more
slowly than bisection. The run's event location uses it rather than ``scipy.optimize.brentq``
because importing ``scipy.optimize`` costs ~0.4 s, as long as a short run.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

_EPS = float(np.finfo(float).eps)


def bracketed_root(f: Callable[[float], float], a: float, b: float, xtol: float = 1e-14,
                   rtol: float = 4 * _EPS, maxiter: int = 200) -> float:
    """A root of ``f`` between ``a`` and ``b``, where ``f`` changes sign, to within
    ``xtol + rtol |x|``; ``ValueError`` if ``f(a)`` and ``f(b)`` have the same sign."""
    fa, fb = float(f(a)), float(f(b))
    if fa == 0.0:
        return float(a)
    if fb == 0.0:
        return float(b)
    if (fa > 0.0) == (fb > 0.0):
        raise ValueError(f"f has the same sign at both ends of [{a}, {b}] ({fa:g}, {fb:g})")
    # a: the newest point, b: the other end of the bracket, c: the point last discarded.
    c, fc = a, fa
    t = 0.5
    for _ in range(maxiter):
        x = a + t * (b - a)
        fx = float(f(x))
        if (fx > 0.0) == (fa > 0.0):
            c, fc = a, fa
        else:
            c, fc, b, fb = b, fb, a, fa
        a, fa = x, fx
        best, f_best = (a, fa) if abs(fa) < abs(fb) else (b, fb)
        if f_best == 0.0:
            return best
        tol = 0.5 * (xtol + rtol * abs(best))
        t_min = tol / abs(b - a)
        if t_min > 0.5:  # the bracket is within the tolerance
            return best
        xi, phi = (a - b) / (c - b), (fa - fb) / (fc - fb)
        if phi * phi < xi and (1.0 - phi) * (1.0 - phi) < 1.0 - xi:
            # the inverse quadratic through (a, b, c), as a fraction of the bracket from a
            t = fa / (fb - fa) * fc / (fb - fc) + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb)
        else:
            t = 0.5
        t = min(1.0 - t_min, max(t_min, t))
    raise ArithmeticError(f"no root to {xtol:g} in {maxiter} iterations on [{a}, {b}]")
