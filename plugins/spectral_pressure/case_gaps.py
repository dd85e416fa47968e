"""The narrowest half-gap of many states at once (:func:`.narrowest_gap.narrowest_gap` with a
leading row axis): the drop at its quadrature points and menisci, each dry cubic (eq. S20)
at its ends and at the turning points inside its stretch of the strip."""

from __future__ import annotations

import numpy as np
from bendoframe_plugins.spectral_pressure.case_rows import RowStrips
from bendoframe_plugins.spectral_pressure.row_plugins import RowCases


def dry_values(s, y: np.ndarray, g: RowStrips) -> tuple[np.ndarray, np.ndarray]:
    """(w, w_x, w_xx, w_xxx) at x_- and at x_+ of each row (R, 4) each, where the dry cubics
    start (eq. S16; past a shear jump where the strips carry one): :meth:`.strip.StripMaps._dry_values`."""
    c0, c1, c2, c3 = g.c.T
    e0, e1, e2, e3 = ((g.length**4)[:, None] * (y[:, : s.N + 1] @ s.cheb.int4_end.T)).T
    i1 = 1.0 / g.length
    i2 = i1 * i1
    i3 = i2 * i1
    c_minus = np.stack([c0, c1 * i1, 2.0 * c2 * i2, 6.0 * c3 * i3], axis=1)
    c_plus = np.stack([c0 + c1 + c2 + c3 + e0, (c1 + 2.0 * c2 + 3.0 * c3 + e1) * i1,
                       (2.0 * c2 + 6.0 * c3 + e2) * i2, (6.0 * c3 + e3) * i3], axis=1)
    if g.jumps is not None:  # the dry side of each meniscus: w_xxx -/+ the jump (effect_terms.dry_side)
        c_minus[:, 3] -= g.jumps[:, 0]
        c_plus[:, 3] += g.jumps[:, 1]
    return c_minus, c_plus


def quadratic_roots(a: np.ndarray, b: np.ndarray, c: np.ndarray):
    """The real roots of a d^2 + b d + c for each entry of the arrays (a may vanish), as
    :func:`.narrowest_gap.quadratic_roots`: ``(roots, real)``, the arrays' shape with a last
    axis of two, the roots arbitrary (finite) where ``real`` is False."""
    linear = a == 0.0
    lone = -c / np.where(b == 0.0, 1.0, b)
    disc = b * b - 4.0 * a * c
    two = ~linear & (disc >= 0.0)
    q = -0.5 * (b + np.copysign(np.sqrt(np.where(two, disc, 0.0)), b))  # no cancellation
    first = np.where(linear, lone, q / np.where(linear, 1.0, a))
    second = c / np.where(q == 0.0, 1.0, q)
    real = np.stack([two | (linear & (b != 0.0)), two & (q != 0.0)], axis=-1)
    return np.where(real, np.stack([first, second], axis=-1), 0.0), real


def row_min_gaps(s, y: np.ndarray, g: RowStrips, cases: RowCases) -> tuple[np.ndarray, np.ndarray]:
    """(h, x) at the smallest gap of each row of ``y`` (real states, their strips ``g``), two
    arrays (R,)."""
    N, R = s.N, y.shape[0]
    xm, xp = y[:, N + 1], y[:, N + 2]
    i = np.argmin(g.h, axis=1)
    drop_h = np.stack([g.h[np.arange(R), i], g.ends[:, 0], g.ends[:, 2]], axis=1)
    drop_x = np.stack([xm + g.length * s.zq[i], xm, xp], axis=1)
    # both dry cubics at once, axis 1 the side: x_- on 0 <= x <= x_-, x_+ on x_+ <= x <= 1
    cm = np.stack(dry_values(s, y, g), axis=1)  # (R, side, w .. w_xxx)
    x0 = np.stack([xm, xp], axis=1)
    a, b = np.stack([np.zeros(R), xp], axis=1), np.stack([xm, np.ones(R)], axis=1)
    roots, real = quadratic_roots(cm[:, :, 3] / 2.0, cm[:, :, 2], cm[:, :, 1])  # w' = 0: (R, side, root)
    xs = np.concatenate([a[:, :, None], b[:, :, None], x0[:, :, None] + roots], axis=2)  # (R, side, 4)
    inside = (np.concatenate([np.ones((R, 2, 2), dtype=bool), real], axis=2)
              & (a[:, :, None] <= xs) & (xs <= b[:, :, None]))
    xs = np.where(inside, xs, x0[:, :, None])  # outside its stretch: a finite stand-in, discarded
    h0 = s._h0_value if s.parallel else cases.h0(xs.reshape(R, 8)).reshape(R, 2, 4)
    d = xs - x0[:, :, None]
    c0, c1, c2, c3 = (cm[:, :, k, None] for k in range(4))
    dry_h = np.where(inside, h0 + c0 + d * (c1 + d * (c2 / 2.0 + d * c3 / 6.0)), np.inf)
    heights = np.concatenate([drop_h, dry_h.reshape(R, 8)], axis=1)
    places = np.concatenate([drop_x, xs.reshape(R, 8)], axis=1)
    gap = heights.min(axis=1)
    return gap, np.where(heights == gap[:, None], places, np.inf).min(axis=1)  # ties: the smaller x, as min() of pairs
