"""From end supports to meniscus conditions: the dry regions, solved once for all supports.

Outside the drop the strip is unloaded, w'''' = 0 (eqs. S12, S14), so the deflection is a
cubic. Continuity of w, w', w'', w''' at a meniscus (eq. S16) makes that cubic the Taylor
polynomial of the drop-side values ``c = (w, w', w'', w''')`` at the meniscus ``m``:

    w(x) = c0 + c1 (x - m) + c2 (x - m)^2 / 2 + c3 (x - m)^3 / 6.

Its derivatives at an end ``e`` are ``T(e - m) @ c`` with the Taylor matrix ``T``; an end
condition ``A @ w^(0..3)(e) = r`` therefore becomes the meniscus condition

    (A @ T(e - m)) @ c = r,

two conditions at each meniscus, which with the pressure condition (eq. S17) close the drop
problem. For a clamped/free strip this reproduces eqs. S20, S22 and S23 (tested, not assumed).
"""

from __future__ import annotations

import math

import numpy as np

from bendoframe.interfaces import EndConditions, SupportConditions


def taylor_matrix(d: float) -> np.ndarray:
    """Maps a cubic's (w, w', w'', w''') at a point to their values a distance ``d`` away."""
    return np.array(
        [
            [1.0, d, d * d / 2.0, d**3 / 6.0],
            [0.0, 1.0, d, d * d / 2.0],
            [0.0, 0.0, 1.0, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def transported(end: EndConditions, end_x: float, meniscus_x: float) -> tuple[np.ndarray, np.ndarray]:
    """The end's two conditions written on (w, w', w'', w''') at the meniscus.

    Returns ``(R, r)`` with ``R @ c = r``; the rows are scaled to unit length so that the
    conditioning does not depend on the dry length. Holomorphic in the positions, so that
    a complex-step Jacobian may differentiate through it.
    """
    rows = end.matrix @ taylor_matrix(end_x - meniscus_x)
    scale = np.sqrt(np.sum(rows * rows, axis=1))  # no conjugate: complex-step safe
    return rows / scale[:, None], end.rhs / scale


def transport_polynomial(support: SupportConditions) -> tuple[np.ndarray, np.ndarray]:
    """The four end conditions as polynomials in the dry lengths: ``(P, r)`` with

        A T(d) = P[0] + d P[1] + d^2 P[2] + d^3 P[3]

    for rows 0-1 (the end x = 0, d = 0 - x_-) and rows 2-3 (the end x = 1, d = 1 - x_+),
    and ``r`` their right-hand sides; rows are not scaled (for a scheme that evaluates them
    many times, by Horner's rule, holomorphically in d)."""
    taylor = np.array([np.eye(4, k=k) / math.factorial(k) for k in range(4)])  # T(d) = sum d^k taylor[k]
    matrix = np.vstack([support.at_0.matrix, support.at_1.matrix])
    return np.einsum("ij,kjl->kil", matrix, taylor), np.concatenate([support.at_0.rhs, support.at_1.rhs])


def meniscus_conditions(
    support: SupportConditions, x_minus: float, x_plus: float
) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """``((R_-, r_-), (R_+, r_+))``: the support's conditions at x_- (from x = 0) and x_+ (from x = 1)."""
    return transported(support.at_0, 0.0, x_minus), transported(support.at_1, 1.0, x_plus)


def dry_cubic(c: np.ndarray, meniscus_x: float | np.ndarray, x: np.ndarray) -> np.ndarray:
    """The dry-region deflection at ``x`` from the meniscus values ``c = (w, w', w'', w''')``
    (the last axis of ``c``; its leading axes broadcast against ``meniscus_x`` and ``x``)."""
    c = np.asarray(c)
    d = np.asarray(x, dtype=float) - meniscus_x
    return c[..., 0] + d * (c[..., 1] + d * (c[..., 2] / 2.0 + d * c[..., 3] / 6.0))

