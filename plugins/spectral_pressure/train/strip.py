"""The strip under a train of drops: one deflection through every drop and every dry gap.

On drop k, mapped to z = (x - a_k) / l_k with l_k = b_k - a_k, the deflection is the exact
four-fold integral of its pressure polynomial plus a cubic, w = l_k^4 I4[p_k](z) + c_k(z),
as for one drop. Between the drops, and outside them, the strip is unloaded and the
deflection is a cubic (eqs. S12, S14); continuity of w, w', w'', w''' at every meniscus
(eq. S16) carries the values at b_k across the dry gap to a_(k+1) by the Taylor matrix
T(a_(k+1) - b_k). With the support's two conditions at x = 0 (carried to a_1) and at x = 1
(carried from b_K) that is 4 K linear equations for the 4 K coefficients of the cubics:

    rows 0-1:            A_0 T(-a_1) S_1 c_1 = r_0,
    rows 4k-2 .. 4k+1:   T(a_(k+1) - b_k) (B_k c_k + l_k^4 F_k e_k) - S_(k+1) c_(k+1) = 0,
    rows 4K-2, 4K-1:     A_1 T(1 - b_K) (B_K c_K + l_K^4 F_K e_K) = r_1,

with S_k the x-derivatives (c0, c1 / l, 2 c2 / l^2, 6 c3 / l^3) of the cubic at z = 0 (where
I4 and its first three derivatives vanish), B_k and F_k its and I4's x-derivatives at z = 1,
and e_k = (I4, I4_z, I4_zz, I4_zzz)(z = 1) linear in p_k. One drop gives the single-drop
scheme's 4 x 4 system (:mod:`..support_rows`). Every map is holomorphic in the menisci, so a
complex step differentiates through it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from bendoframe_plugins.spectral_pressure.support_rows import TAYLOR_AT_1

from bendoframe.toolkit.matching import taylor_matrix

_FACTORIALS = np.array([1.0, 1.0, 2.0, 6.0])  # d^j/dz^j z^j at z = 0


def _scales(length):
    """diag(1, 1/l, 1/l^2, 1/l^3): z-derivatives to x-derivatives."""
    inv = 1.0 / length
    return np.array([1.0, inv, inv * inv, inv * inv * inv])


@dataclass
class TrainStrip:
    """The strip's linear system for given menisci: ``matrix @ c = rhs - drop_rows @ e``.

    ``matrix`` (4K x 4K) acts on the cubics' coefficients; ``drop_rows`` (4K x 4K) on the
    drops' I4 end values e (4 per drop), which are linear in the pressures."""

    matrix: np.ndarray
    drop_rows: np.ndarray
    rhs: np.ndarray
    lengths: np.ndarray


def train_strip(conditions, a: np.ndarray, b: np.ndarray) -> TrainStrip:
    """Assemble the strip's system for drops on [a_k, b_k] (eq. S16 across every gap)."""
    K = a.size
    dtype = np.result_type(a, b, float)
    lengths = b - a
    M = np.zeros((4 * K, 4 * K), dtype=dtype)
    D = np.zeros((4 * K, 4 * K), dtype=dtype)
    start = [np.diag(_scales(lengths[k]) * _FACTORIALS) for k in range(K)]
    end_c = [_scales(lengths[k])[:, None] * TAYLOR_AT_1 for k in range(K)]
    end_e = [np.diag(_scales(lengths[k]) * lengths[k] ** 4) for k in range(K)]
    M[0:2, 0:4] = conditions.at_0.matrix @ taylor_matrix(-a[0]) @ start[0]
    for k in range(K - 1):
        carry = taylor_matrix(a[k + 1] - b[k])
        rows = slice(4 * k + 2, 4 * k + 6)
        M[rows, 4 * k : 4 * k + 4] = carry @ end_c[k]
        D[rows, 4 * k : 4 * k + 4] = carry @ end_e[k]
        M[rows, 4 * k + 4 : 4 * k + 8] = -start[k + 1]
    last = conditions.at_1.matrix @ taylor_matrix(1.0 - b[-1])
    M[4 * K - 2 :, 4 * K - 4 :] = last @ end_c[-1]
    D[4 * K - 2 :, 4 * K - 4 :] = last @ end_e[-1]
    rhs = np.zeros(4 * K, dtype=dtype)
    rhs[0:2], rhs[4 * K - 2 :] = conditions.at_0.rhs, conditions.at_1.rhs
    return TrainStrip(M, D, rhs, lengths)


def end_values(strip: TrainStrip, k: int, c: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(w, w', w'', w''') of drop ``k``'s deflection at x = a_k and at x = b_k, from its cubic
    ``c`` and its I4 end values ``e`` (or columns of them, the four values first): where the dry
    cubics on either side start."""
    length = strip.lengths[k]
    scales = _scales(length)
    shape = (4,) + (1,) * (np.ndim(c) - 1)  # columns of coefficients broadcast along the rest
    return ((scales * _FACTORIALS).reshape(shape) * c,
            scales.reshape(shape) * (TAYLOR_AT_1 @ c + length**4 * e))
