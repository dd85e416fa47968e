"""The strip under a train of drops: one deflection through every drop and every dry gap.

Write v(x) = (w, w', w'', w''') for the deflection's x-derivatives. On drop k, mapped to
z = (x - a_k) / l_k with l_k = b_k - a_k, the deflection is the exact four-fold integral of its
pressure polynomial plus a cubic, w = l_k^4 I4[p_k](z) + c_k(z), as for one drop. I4 and its
first three derivatives vanish at z = 0, so the cubic is the Taylor polynomial of v(a_k), and
across the drop

    v(b_k) = T(l_k) v(a_k) + f_k,     f_k = (l^4 I4, l^3 I4_z, l^2 I4_zz, l I4_zzz)(z = 1),

with T(d) the Taylor matrix (:func:`bendoframe.toolkit.matching.taylor_matrix`) and f_k linear
in p_k. Between the drops, and outside them, the strip is unloaded and the deflection is a cubic
(eqs. S12, S14): continuity of w, w', w'', w''' at every meniscus (eq. S16) carries v(b_k) to
v(a_(k+1)) = T(a_(k+1) - b_k) v(b_k). Since T(d) T(d') = T(d + d'), every value on the strip is
the unloaded strip's continuation of v(0) plus each drop's f_k carried from its front: with
g_j = T(-b_j) f_j each drop's load carried back to x = 0,

    v(a_k) = T(a_k) (v(0) + sum_(j < k) g_j),    v(1) = T(1) (v(0) + sum_j g_j).

The support's two conditions at each end, A_0 v(0) = r_0 and A_1 v(1) = r_1, are then four
equations for v(0) whose matrix C = [A_0; A_1 T(1)] is the support's alone:

    v(0) = C^-1 [r_0; r_1] - C^-1 [0; A_1 T(1)] sum_k g_k.

This is the superposition of every drop's load on the one strip: C is inverted once, and the
carried values are one array operation over the drops whatever their number. One drop gives the
single-drop scheme's system (:mod:`..support_rows`) in other unknowns. Every function takes the
menisci of several states at once, a stack of shape (S, 2K) (a Radau step's stages, a
Jacobian's complex steps), and every map is holomorphic in them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bendoframe.toolkit.matching import taylor_matrix

_LENGTH_POWERS = np.arange(5)
_FACTORIALS = np.array([1.0, 1.0, 2.0, 6.0])  # k!, and d^k/dz^k z^k at z = 0
_IDENTITY = np.eye(4)


def taylor_matrices(d: np.ndarray) -> np.ndarray:
    """T(d) for every entry of ``d`` (shape d.shape + (4, 4)): (w, w', w'', w''') at a point to
    their values a distance d away."""
    out = np.zeros(d.shape + (4, 4), dtype=np.result_type(d, float))
    out[...] = _IDENTITY
    half_square = 0.5 * d * d
    out[..., 0, 1] = out[..., 1, 2] = out[..., 2, 3] = d
    out[..., 0, 2] = out[..., 1, 3] = half_square
    out[..., 0, 3] = half_square * d / 3.0
    return out


@dataclass
class TrainStrip:
    """The strips of S states for given menisci: how every v(a_k) and v(b_k) follow from the
    drops' loads.

    ``base`` (4) is v(0) of the unloaded strip (the support's right-hand side; ``None`` for a
    passive support, whose unloaded strip is straight) and ``back`` (4, 4) what the loads
    carried to x = 0 take from it, C^-1 [0; A_1 T(1)]; ``to_0`` (S, K, 4, 4) is T(-b_k),
    ``from_0`` T(a_k), ``across`` T(l_k); ``load_scales`` (S, K, 4) takes the drops' I4 end
    values e to f, ``to_cubic`` (S, K, 4) takes v(a_k) to the drop's cubic's coefficients."""

    base: np.ndarray | None
    back: np.ndarray
    to_0: np.ndarray
    from_0: np.ndarray
    across: np.ndarray
    lengths: np.ndarray
    load_scales: np.ndarray
    to_cubic: np.ndarray

    def values(self, e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """v(a_k) and v(b_k) (each (S, K, 4)) for the drops' I4 end values ``e`` (S, K, 4); for
        columns of them (``e`` of shape (S, K, 4, m)) the maps' columns, without ``base`` (the
        pressures' share of v)."""
        columns = e.ndim == 4
        f = self.load_scales[..., None] * e if columns else (self.load_scales * e)[..., None]
        behind = np.cumsum(self.to_0 @ f, axis=1)  # the loads carried to x = 0, summed from the rear
        first = -(self.back @ behind[:, -1])  # v(0): every load's share
        if not columns and self.base is not None:
            first += self.base[:, None]
        behind[:, 1:], behind[:, 0] = behind[:, :-1] + first[:, None], first  # v(0) and the loads behind each drop
        starts = self.from_0 @ behind
        fronts = self.across @ starts + f
        return (starts, fronts) if columns else (starts[..., 0], fronts[..., 0])


class StripBuilder:
    """Builds the :class:`TrainStrip` of K drops on one support from their menisci."""

    def __init__(self, conditions, K: int) -> None:
        self.K = K
        to_1 = conditions.at_1.matrix @ taylor_matrix(1.0)
        inverse = np.linalg.inv(np.vstack([conditions.at_0.matrix, to_1]))
        rhs = np.concatenate([conditions.at_0.rhs, conditions.at_1.rhs])
        self.base = inverse @ rhs if np.any(rhs) else None
        self.back = inverse[:, 2:] @ to_1
        # The distances the Taylor matrices carry over, a linear map of the menisci
        # (a_1, b_1, ..., a_K, b_K): -b_k, a_k and l_k = b_k - a_k.
        drops = np.arange(K)
        self._distances = np.zeros((2 * K, 3 * K))
        self._distances[2 * drops + 1, drops] = -1.0
        self._distances[2 * drops, K + drops] = 1.0
        self._distances[2 * drops + 1, 2 * K + drops] = 1.0
        self._distances[2 * drops, 2 * K + drops] = -1.0

    def __call__(self, menisci: np.ndarray) -> TrainStrip:
        """The strips of the states whose menisci are the rows of ``menisci`` (S, 2K)."""
        K = self.K
        distances = menisci @ self._distances
        taylor = taylor_matrices(distances)
        lengths = distances[:, 2 * K :]
        powers = lengths[..., None] ** _LENGTH_POWERS  # l^0 .. l^4
        return TrainStrip(self.base, self.back, taylor[:, :K], taylor[:, K : 2 * K], taylor[:, 2 * K :], lengths,
                          powers[..., :0:-1], powers[..., :4] / _FACTORIALS)
