"""The point-force beam: the strip deflected by a concentrated load, for any support.

Away from the load the unloaded strip obeys w'''' = 0 (eqs. S12, S14, S38), so on each side
of the load point ``a`` the deflection is a cubic. Write both through the values
``c = (w, w', w'', w''')`` just left of ``a``: continuity of w, w', w'' and the jump
``[w''']_(a-)^(a+) = F`` (eq. S39) give ``c + F e_3`` just right of it. The support's
conditions at x = 0, transported to ``a`` by :func:`bendoframe.toolkit.matching.transported`, act
on ``c``; those at x = 1 act on ``c + F e_3``:

    R_0 c = r_0,        R_1 (c + F e_3) = r_1,

four equations for the four unknowns. For a clamped/free strip this is the supplement's
printed solution (eq. S42, ``E:solutionf``), which the tests check rather than assume.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import SupportConditions
from bendoframe.toolkit.matching import dry_cubic, taylor_matrix, transported

_SHEAR = np.array([0.0, 0.0, 0.0, 1.0])


def point_load(
    support: SupportConditions, a: complex, force: complex
) -> tuple[np.ndarray, np.ndarray]:
    """The deflection's (w, w', w'', w''') just left and just right of a load ``force`` at ``a``.

    Parameters
    ----------
    support
        The end conditions on w = h - h0 at x = 0 and x = 1.
    a
        Where the load acts, 0 < a < 1 (may be complex: the solve is holomorphic in it).
    force
        The jump in w''' across ``a`` (eqs. S35, S39: -nu V_hat for the drop).

    Returns
    -------
    left, right
        ``c`` and ``c + force * e_3``.
    """
    R0, r0 = transported(support.at_0, 0.0, a)
    R1, r1 = transported(support.at_1, 1.0, a)
    matrix = np.vstack([R0, R1])
    rhs = np.concatenate([r0, r1 - force * (R1 @ _SHEAR)])
    left = np.linalg.solve(matrix, rhs)
    return left, left + force * _SHEAR


def deflection(support: SupportConditions, a: float, force: float, x: np.ndarray) -> np.ndarray:
    """w(x) on the whole strip for a load ``force`` at ``a``."""
    left, right = point_load(support, a, force)
    x = np.asarray(x, dtype=float)
    return np.where(x < a, dry_cubic(left, a, x), dry_cubic(right, a, x))


def point_loads(support: SupportConditions, at: np.ndarray, forces: np.ndarray) -> np.ndarray:
    """The deflection's (w, w', w'', w''') just left of each of several loads, ``forces[k]``
    at ``at[k]`` (increasing), and just right of the last: rows 0..K.

    The strip is one cubic between neighbouring loads, so the values just left of load k are
    the Taylor matrix's transport of those just right of load k - 1 (eq. S16 across the
    unloaded stretch), and each load adds ``forces[k] e_3`` (eq. S39). Written through ``c``,
    the values just left of the first load, the values just right of the last are

        T(a_K - a_1) c + sum_k F_k T(a_K - a_k) e_3,

    and the support's conditions at x = 0 (on ``c``) and at x = 1 (on these) are four
    equations for ``c``; one load is :func:`point_load`'s system. Holomorphic in the loads'
    places and sizes (a complex step passes through).
    """
    at, forces = np.asarray(at), np.asarray(forces)
    R0, r0 = transported(support.at_0, 0.0, at[0])
    R1, r1 = transported(support.at_1, 1.0, at[-1])
    carried = sum(forces[k] * taylor_matrix(at[-1] - at[k])[:, 3] for k in range(at.size))
    matrix = np.vstack([R0, R1 @ taylor_matrix(at[-1] - at[0])])
    c = np.linalg.solve(matrix, np.concatenate([r0, r1 - R1 @ carried]))
    rows = np.empty((at.size + 1, 4), dtype=c.dtype)
    rows[0] = c
    for k in range(1, at.size):
        rows[k] = taylor_matrix(at[k] - at[k - 1]) @ (rows[k - 1] + forces[k - 1] * _SHEAR)
    rows[-1] = rows[-2] + forces[-1] * _SHEAR
    return rows


def deflections(support: SupportConditions, at: np.ndarray, forces: np.ndarray, x: np.ndarray) -> np.ndarray:
    """w(x) on the whole strip under the loads ``forces`` at ``at`` (:func:`point_loads`)."""
    at, forces = np.asarray(at, dtype=float), np.asarray(forces, dtype=float)
    left = point_loads(support, at, forces)
    right = left[:-1] + forces[:, None] * _SHEAR  # just right of each load
    x = np.asarray(x, dtype=float)
    k = np.searchsorted(at, x, side="right") - 1  # the load at or left of x (-1: none)
    values = np.where((k < 0)[..., None], left[0], right[np.maximum(k, 0)])
    return dry_cubic(values, at[np.maximum(k, 0)], x)
