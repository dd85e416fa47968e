"""The fifth difference of the mapped deflection, kept to the cells' round-off.

The meniscus speeds (eq. S29) and the fluxes (eq. S27) hold D_zzzzz at the faces, a sum of six
values of size |D| whose result is ~1e-3 |D| / dz^5 for a smooth deflection; the rounding
of that sum, not the scheme, then sets the noise of the speeds (docs/stability.md).
"""

from __future__ import annotations

import numpy as np


def fifth_difference(D: np.ndarray, dz: float) -> np.ndarray:
    """D_zzzzz at the faces f = 0..n: sum_k w5[k] D[f + k] with the 6-point stencil, whose
    weights are those of the fifth forward difference, (-1, 5, -10, 10, -5, 1) / dz^5.

    Taken as five successive differences of neighbours: each subtracts nearly equal numbers,
    exactly (Sterbenz), so the result keeps the cells' own round-off, where the weighted sum
    loses eps sum |w5 D|, ~1e14 times the fifth difference of a smooth deflection.
    """
    return np.diff(D, 5) / dz**5
