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


def _scalar(x):
    """A Python float or complex (numpy scalars make the arithmetic here several times slower)."""
    return x.item() if isinstance(x, np.generic) else x
