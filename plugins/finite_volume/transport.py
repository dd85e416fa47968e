"""The support's conditions transported to the menisci, computed in closed form per call.

The same map as :func:`bendoframe.toolkit.matching.transported` (which stays the reference; a test
holds the two equal for every registered support): an end condition ``A w^(0..3)(e) = r``
becomes ``(A T(e - m)) c = r`` on the meniscus values ``c``, rows scaled to unit length.
Here the product with the Taylor matrix ``T`` is written out column by column,

    A T(d) = [A_0,  A_0 d + A_1,  A_0 d^2/2 + A_1 d + A_2,  A_0 d^3/6 + A_1 d^2/2 + A_2 d + A_3],

which avoids building ``T`` (a Python list of lists) on every right-hand side. Everything
is holomorphic in the meniscus position, so a complex step passes through.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import SupportConditions


class TransportedConditions:
    """``((R_-, r_-), (R_+, r_+))`` at given meniscus positions, for one support."""

    def __init__(self, support: SupportConditions) -> None:
        self._ends = [
            ([[float(v) for v in row] for row in end.matrix], [float(v) for v in end.rhs])
            for end in (support.at_0, support.at_1)
        ]

    def _one(self, k: int, d) -> tuple[np.ndarray, np.ndarray]:
        rows, scales = [], []
        for a0, a1, a2, a3 in self._ends[k][0]:
            row = (a0, a0 * d + a1, (a0 * 0.5 * d + a1) * d + a2, ((a0 * d / 6.0 + 0.5 * a1) * d + a2) * d + a3)
            scale = (row[0] * row[0] + row[1] * row[1] + row[2] * row[2] + row[3] * row[3]) ** 0.5
            rows.append([v / scale for v in row])  # no conjugate: complex-step safe
            scales.append(scale)
        r = self._ends[k][1]
        return np.array(rows), np.array([r[0] / scales[0], r[1] / scales[1]])

    def __call__(self, x_minus, x_plus):
        """The conditions at x_- (from x = 0) and at x_+ (from x = 1)."""
        x_minus, x_plus = _scalar(x_minus), _scalar(x_plus)
        return self._one(0, 0.0 - x_minus), self._one(1, 1.0 - x_plus)


def separated(R: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same two conditions ``R c = r`` on c = (w, w', w'', w'''), combined so that only one
    row holds the highest derivative present.

    Transported from an end across a dry length d, both rows of a support's conditions are
    dominated by their d^k w''' terms (a clamp: d^3/6 and d^2/2), and on the grid w''' carries
    1/dz^3. The ghost points' 2 x 2 system then has two nearly parallel rows, and its
    elimination, done after the grid scales are applied, leaves the ghosts wrong by tens of
    units in the last place of the cells, which the fifth difference of the meniscus speed
    multiplies by 1/dz^5. Eliminated here, on rows of unit scale, the same equations give
    the ghosts to the round-off of the cells. Holomorphic (the pivot is chosen on real
    parts), so a complex step passes through.
    """
    col = next((k for k in (3, 2, 1, 0) if R[0, k] != 0 or R[1, k] != 0), 0)
    pivot = 0 if abs(R[0, col].real) >= abs(R[1, col].real) else 1
    other = 1 - pivot
    factor = R[other, col] / R[pivot, col]
    row, rhs = R[other] - factor * R[pivot], r[other] - factor * r[pivot]
    row[col] = 0.0  # eliminated: zero but for rounding
    scale = np.sqrt(np.sum(row * row))  # no conjugate: complex-step safe
    R, r = R.copy(), r.copy()
    R[other], r[other] = row / scale, rhs / scale
    return R, r


def _scalar(x):
    """A Python float or complex (numpy scalars make the arithmetic here several times slower)."""
    return x.item() if isinstance(x, np.generic) else x
