"""The supplement's meniscus closure: one-sided values at the menisci, then the ghost points.

At each meniscus the gap and its slope are extrapolated from the four nearest cells
(one-sided, exact for cubics: the value's error is O(dz^4), the slope's O(dz^3)). With
(w, w') known there, the support's two conditions, transported to the meniscus (eq. S18),
give (w'', w'''), and the two inner ghosts are the values whose centred four-point second
and third differences at the meniscus face equal them. The outer ghost then carries the
pressure condition w_xxxx = p (eq. S17) through the six-point fourth difference, with p
from the wetting law at the one-sided h and h_x.

Every function here is linear in the cells (the Jacobian's ghost blocks are these same
weights) and holomorphic, so a complex step passes through.
"""

from __future__ import annotations

import numpy as np

from bendoframe.toolkit.fd_weights import fd_weights

_INWARD = np.arange(0.5, 4.0)  # the four nearest cell centres, in cells from the meniscus
#: (value, slope) weights at x_- on cells 0..3 (slope per unit z, before dividing by dz).
ONE_SIDED_MINUS = np.array([fd_weights(_INWARD, 0), fd_weights(_INWARD, 1)])
#: The same at x_+ on cells n-4..n-1 (nearest last).
ONE_SIDED_PLUS = np.array([fd_weights(-_INWARD[::-1], 0), fd_weights(-_INWARD[::-1], 1)])


def one_sided(cells: np.ndarray, dz: float, at_end: bool) -> tuple:
    """The value and z-slope at the meniscus from the four cells nearest it (``cells``:
    the first four when ``at_end`` is false, the last four otherwise)."""
    weights = ONE_SIDED_PLUS if at_end else ONE_SIDED_MINUS
    return weights[0] @ cells, (weights[1] @ cells) / dz


def inner_ghosts(near: np.ndarray, d2: float, d3: float, dz: float, at_end: bool) -> tuple:
    """The two ghosts beside the meniscus face whose centred differences are D_zz = ``d2``
    and D_zzz = ``d3`` there: (1, -1, -1, 1) / (2 dz^2) and (-1, 3, -3, 1) / dz^3 on the
    offsets -3/2 .. 3/2. ``near`` holds the two cells next to the face, nearest first.
    Returned nearest first."""
    a, b = d2 * dz * dz, d3 * dz**3 * (0.5 if at_end else -0.5)
    first = 2.0 * near[0] - near[1] + a - b
    second = 3.0 * near[0] - 2.0 * near[1] + 3.0 * a - b
    return first, second
