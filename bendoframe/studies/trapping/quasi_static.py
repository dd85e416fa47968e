"""The quasi-static limit of trapping: a drop at rest with both menisci pinned.

A drop at rest carries no flux, so its pressure is uniform (eq. S13 with q = 0); call it
``p``. The strip then obeys the beam equation alone,

    w'''' = p  on x_- < x < x_+,        w'''' = 0  outside (eqs. S12, S14),

with the support's two conditions at each end, and ``w, w', w'', w'''`` continuous at the
menisci (eq. S16). The deflection is linear in ``p``: ``w = w_0 + p W`` with ``w_0`` the
unloaded deflection (zero for homogeneous supports) and ``W`` the deflection under a unit
load on the wetted span. Writing ``W = C + phi`` with the C^3 particular solution

    phi(x) = [(x - x_-)_+^4 - (x - x_+)_+^4] / 24,       phi'''' = 1 on (x_-, x_+),

the cubic ``C`` follows from a 4 x 4 linear solve of the end conditions. The volume
``int h dx = V_hat`` over the drop (parallel channel, h = 1 + w) then fixes

    p = (V_hat - int (1 + w_0) dx) / int W dx,

so each configuration (x_-, x_+) has exactly one rest pressure. It is a rest state of the
hysteresis law iff that pressure lies in both menisci's windows,

    p_r(h_-) <= p <= p_a(h_-)   and   p_r(h_+) <= p <= p_a(h_+),

with the windows from the pinning law at the rest gaps h_- = h(x_-), h_+ = h(x_+). For a
clamped/free strip ``W`` is the cantilever's Green's function integrated over the span,
``W(x) = int G(x, s) ds`` with ``G = x^2 (3 s - x) / 6`` (x <= s) and ``s^2 (3 x - s) / 6``
(x >= s) (tested against this closed form).

References
----------
Bradley, Hewitt & Vella, Phys. Rev. Fluids 6, 114003 (2021), whose equilibria (their
Appendix A) are the edge of this set where the front sits at p_a and the rear at p_r.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from bendoframe.interfaces import MeniscusMode, MeniscusState, PinningLaw, Side, SupportConditions
from bendoframe.toolkit.matching import taylor_matrix


def _phi_derivatives(x: float, x_minus: float, x_plus: float) -> np.ndarray:
    """(phi, phi', phi'', phi''') at ``x`` (the particular solution of the module notes)."""
    out = np.zeros(4)
    for start, sign in ((x_minus, 1.0), (x_plus, -1.0)):
        d = max(x - start, 0.0)
        out += sign * np.array([d**4 / 24.0, d**3 / 6.0, d**2 / 2.0, d])
    return out


def _cubic_at(c: np.ndarray, x: float) -> np.ndarray:
    return taylor_matrix(x) @ c


def _cubic_integral(c: np.ndarray, a: float, b: float) -> float:
    def antiderivative(x: float) -> float:
        return c[0] * x + c[1] * x**2 / 2.0 + c[2] * x**3 / 6.0 + c[3] * x**4 / 24.0

    return antiderivative(b) - antiderivative(a)


def unit_load_deflection(support: SupportConditions, x_minus: float, x_plus: float):
    """``W`` and ``w_0``: deflections under a unit load on (x_-, x_+) (homogeneous end
    conditions) and with no load (the support's own right-hand sides).

    Returns ``(W, w0)``, each a function ``x -> (w, w', w'', w''')`` at a point ``x``.
    """
    unit = np.linalg.solve(
        np.vstack([support.at_0.matrix, support.at_1.matrix @ taylor_matrix(1.0)]),
        np.concatenate(
            [np.zeros(2), -support.at_1.matrix @ _phi_derivatives(1.0, x_minus, x_plus)]
        ),
    )
    free = np.linalg.solve(
        np.vstack([support.at_0.matrix, support.at_1.matrix @ taylor_matrix(1.0)]),
        np.concatenate([support.at_0.rhs, support.at_1.rhs]),
    )

    def W(x: float) -> np.ndarray:
        return _cubic_at(unit, x) + _phi_derivatives(x, x_minus, x_plus)

    def w0(x: float) -> np.ndarray:
        return _cubic_at(free, x)

    W.cubic, w0.cubic = unit, free  # type: ignore[attr-defined]
    return W, w0


@dataclass(frozen=True)
class RestState:
    """The uniform-pressure rest state of a drop pinned at (x_-, x_+).

    ``margins`` are ``(p_a(h_-) - p, p - p_r(h_-), p_a(h_+) - p, p - p_r(h_+))``: all
    non-negative iff both pinned menisci hold (the drop is trapped there).
    """

    x_minus: float
    x_plus: float
    pressure: float
    h_minus: float
    h_plus: float
    margins: tuple[float, float, float, float]

    @property
    def trapped(self) -> bool:
        return self.h_minus > 0.0 and self.h_plus > 0.0 and min(self.margins) >= 0.0

    def margin(self) -> float:
        """The smallest margin: >= 0 inside the trapped set, its distance outside."""
        return min(self.margins)


def rest_state(
    support: SupportConditions,
    law: PinningLaw,
    bendability: float,
    volume: float,
    x_minus: float,
    x_plus: float,
) -> RestState:
    """The rest pressure and window margins of a drop of area ``volume`` pinned at (x_-, x_+).

    Parallel channel (h = 1 + w); ``law.window`` gives each meniscus's (p_r, p_a).
    """
    if not 0.0 <= x_minus < x_plus <= 1.0:
        raise ValueError(f"need 0 <= x_minus < x_plus <= 1 (got {x_minus}, {x_plus})")
    W, w0 = unit_load_deflection(support, x_minus, x_plus)
    span = x_plus - x_minus
    load_volume = _cubic_integral(W.cubic, x_minus, x_plus) + span**5 / 120.0
    base_volume = span + _cubic_integral(w0.cubic, x_minus, x_plus)
    p = (volume - base_volume) / load_volume
    margins: list[float] = []
    gaps = []
    for side, x in ((Side.MINUS, x_minus), (Side.PLUS, x_plus)):
        d = w0(x) + p * W(x)
        h = 1.0 + float(d[0])
        gaps.append(h)
        if h <= 0.0:
            margins += [-math.inf, -math.inf]
            continue
        state = MeniscusState(
            side=side,
            x=x,
            h=h,
            h_x=float(d[1]),
            t=0.0,
            bendability=bendability,
            mode=MeniscusMode.PINNED,
        )
        p_r, p_a = (float(np.real(q)) for q in law.window(state))
        margins += [p_a - p, p - p_r]
    return RestState(x_minus, x_plus, float(p), gaps[0], gaps[1], tuple(margins))


def rear_for_pressure(
    support: SupportConditions, volume: float, x_plus: float, pressure: float
) -> float | None:
    """The rear position x_- at which a drop of area ``volume`` with front ``x_plus`` rests
    at uniform ``pressure``: the root of ``int h dx = volume`` (its x_- derivative is
    -h(x_-) < 0 while the gap is open, so the root is unique). ``None`` if there is none
    in (0, x_plus)."""

    def excess(a: float) -> float:
        W, w0 = unit_load_deflection(support, a, x_plus)
        span = x_plus - a
        return (
            span
            + _cubic_integral(w0.cubic, a, x_plus)
            + pressure * (_cubic_integral(W.cubic, a, x_plus) + span**5 / 120.0)
            - volume
        )

    lo, hi = excess(0.0), excess(x_plus)
    if lo * hi > 0.0:
        return None
    return brentq(excess, 0.0, x_plus, xtol=1e-14, rtol=1e-14)


def trapped_intervals(
    support: SupportConditions,
    law: PinningLaw,
    bendability: float,
    volume: float,
    x_plus: float,
    pressures: np.ndarray,
) -> list[RestState]:
    """The rest states, with front at ``x_plus``, whose pressure lies in both windows.

    Each configuration has one rest pressure, and at fixed x_+ the rear position is a
    monotone function of it (:func:`rear_for_pressure`), so the trapped configurations
    are found by scanning the pressure: the set ``{p: min margin >= 0}`` is located on the
    sorted samples ``pressures`` and its ends refined by Brent's method. Returns, for each
    interval of pressure, the pair of rest states at its ends ``[(lo, hi), ...]`` (their
    ``x_minus`` bound the trapped rear positions); empty when no rest state holds the front
    at ``x_plus``. Intervals narrower than the sample spacing may be missed: choose the
    spacing below the window's width, |nu| (cos theta_r - cos theta_a) / cos theta_ref.
    """

    def state(p: float) -> RestState | None:
        a = rear_for_pressure(support, volume, x_plus, p)
        return None if a is None else rest_state(support, law, bendability, volume, a, x_plus)

    def margin(p: float) -> float:
        s = state(p)
        return -math.inf if s is None else s.margin()

    m = np.array([margin(float(p)) for p in pressures])
    inside = m >= 0.0
    out = []
    k = 0
    while k < len(pressures):
        if not inside[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(pressures) and inside[j + 1]:
            j += 1
        lo = (
            float(pressures[k])
            if k == 0 or not np.isfinite(m[k - 1])
            else brentq(margin, pressures[k - 1], pressures[k], xtol=1e-13)
        )
        hi = (
            float(pressures[j])
            if j + 1 == len(pressures) or not np.isfinite(m[j + 1])
            else brentq(margin, pressures[j], pressures[j + 1], xtol=1e-13)
        )
        out.append((state(lo), state(hi)))
        k = j + 1
    return out


def front_edge_state(
    support: SupportConditions,
    law: PinningLaw,
    bendability: float,
    volume: float,
    x_plus: float,
    samples: int = 64,
) -> RestState | None:
    """The rest state with front at ``x_plus`` whose pressure is the front's advancing one,
    p = p_a(h_+): the most strongly pulled drop whose front still holds.

    A rear closer to the front leaves more liquid to the gap, so the rest pressure rises
    (towards p = 0 at x_+ - x_- = V_hat in a straight channel): p_a(h_+) - p changes sign
    once on (0, x_+ - V_hat), the root found by Brent's method after a scan of ``samples``
    points. ``None`` if the front cannot be held there by any rear (no sign change).
    """

    def margin(a: float) -> float:
        return rest_state(support, law, bendability, volume, a, x_plus).margins[2]

    top = x_plus - volume
    if top <= 0.0:
        return None
    grid = np.linspace(top, 0.0, samples + 1)
    values = [margin(float(a)) for a in grid]
    for k in range(samples):
        if values[k] < 0.0 <= values[k + 1] and np.isfinite(values[k + 1]):
            a = brentq(margin, float(grid[k + 1]), float(grid[k]), xtol=1e-14, rtol=1e-14)
            return rest_state(support, law, bendability, volume, a, x_plus)
    return None


def front_can_rest(
    support: SupportConditions, law: PinningLaw, bendability: float, volume: float, x_plus: float
) -> bool:
    """True iff some drop with front at ``x_plus`` rests with both menisci pinned.

    The pressures of the rest states with front at x_+ run up to p_a(h_+) (above it the
    front advances); the rear's window is widest there when, as in bendotaxis, the gap
    closes towards the free end (h_- > h_+, so p_a(h_-) > p_a(h_+) and the rear's
    receding pressure is the binding one). So rest states exist iff the front-edge state
    has its rear inside its window.
    """
    s = front_edge_state(support, law, bendability, volume, x_plus)
    return s is not None and s.h_minus > 0.0 and s.margins[0] >= 0.0 and s.margins[1] >= 0.0


def largest_resting_front(
    support: SupportConditions,
    law: PinningLaw,
    bendability: float,
    volume: float,
    lo: float,
    hi: float = 1.0,
    xtol: float = 1e-6,
) -> float:
    """The largest x_+ in [lo, hi] at which a drop can rest (bisection on
    :func:`front_can_rest`, assumed true at ``lo`` and false beyond the returned value):
    the quasi-static escape position. Returns ``hi`` if the front can rest at ``hi``, and
    ``nan`` if it cannot rest at ``lo``."""
    if front_can_rest(support, law, bendability, volume, hi):
        return hi
    if not front_can_rest(support, law, bendability, volume, lo):
        return math.nan
    while hi - lo > xtol:
        mid = 0.5 * (lo + hi)
        if front_can_rest(support, law, bendability, volume, mid):
            lo = mid
        else:
            hi = mid
    return lo
