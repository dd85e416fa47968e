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


def ghost_for_fifth_difference(known: np.ndarray, target, dz: float, at_end: bool):
    """The sixth value beside five ``known`` consecutive ones that gives their six-point fifth
    difference the value ``target`` (a pinned meniscus's flux condition on a ghost point):
    after the five last values when ``at_end``, before the first otherwise.

    Undoes the successive differences one level at a time, so that :func:`fifth_difference`
    of the six returns ``target`` to the round-off of the last value alone; solved from the
    weighted sum instead, the ghost would carry that sum's rounding, ~10 ulps of the cells.
    Holomorphic: a complex step through the cells and the target passes through."""
    levels = [np.asarray(known)]
    for _ in range(4):
        levels.append(np.diff(levels[-1]))
    value = target * dz**5  # the new fifth-level difference
    for level in reversed(levels[1:]):  # the fourth, third, second and first differences
        value = level[-1] + value if at_end else level[0] - value
    return levels[0][-1] + value if at_end else levels[0][0] - value


_W5 = np.array([-1.0, 5.0, -10.0, 10.0, -5.0, 1.0])  # the fifth difference's weights


def weighted_fifth_difference(D: np.ndarray, dz: float) -> np.ndarray:
    """D_zzzzz at the faces as the supplement writes it: the weighted sum of six values,
    (-1, 5, -10, 10, -5, 1) / dz^5; its rounding is eps sum |w5 D| / dz^5."""
    m = D.shape[0] - 5
    return sum(w * D[k : k + m] for k, w in enumerate(_W5)) / dz**5
