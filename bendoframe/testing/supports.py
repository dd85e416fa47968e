"""Checks of beam supports, and the point-load solution they rest on."""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.interfaces import BeamSupport, EndConditions, SupportConditions
from bendoframe.interfaces.support import check_well_posed
from bendoframe.testing.params import instance
from bendoframe.toolkit.matching import taylor_matrix


def point_load_deflection(conditions: SupportConditions, s: float, x: np.ndarray) -> np.ndarray:
    """The strip's deflection under a unit point load at ``s`` (w'''' = delta(x - s)).

    Two cubics on (0, s) and (s, 1) joined with continuous w, w', w'' and a unit jump in
    w''' (the supplement's point-force problem, eqs. ``E:asy_eq1``-``E:asy_eq2``, with
    force 1), under the support's homogeneous end conditions. Solved directly here, not
    through :mod:`bendoframe.toolkit.matching`, so that it checks the core independently.
    """
    # Unknowns: (w, w', w'', w''') of the left cubic at 0 and of the right cubic at 1.
    a = np.zeros((8, 8))
    a[0:2, 0:4] = conditions.at_0.matrix
    a[2:4, 4:8] = conditions.at_1.matrix
    a[4:8, 0:4] = taylor_matrix(s)  # left cubic carried to s ...
    a[4:8, 4:8] = -taylor_matrix(s - 1.0)  # ... minus the right one there
    rhs = np.zeros(8)
    rhs[7] = -1.0  # w'''(s-) - w'''(s+) = -1
    c = np.linalg.solve(a, rhs)
    x = np.asarray(x, dtype=float)
    w_left = np.array([taylor_matrix(xi)[0] @ c[:4] for xi in x.ravel()])
    w_right = np.array([taylor_matrix(xi - 1.0)[0] @ c[4:] for xi in x.ravel()])
    return np.where(x.ravel() <= s, w_left, w_right).reshape(x.shape)


def same_end(a: EndConditions, b: EndConditions) -> bool:
    """True when two ends impose the same conditions (same row space and right-hand side)."""
    stacked = np.hstack([a.matrix, a.rhs[:, None]])
    other = np.hstack([b.matrix, b.rhs[:, None]])
    return np.linalg.matrix_rank(np.vstack([stacked, other]), tol=1e-10) == 2


def check_support(cls: type[BeamSupport], params: dict[str, Any] | None = None) -> None:
    """Conditions of the right shape, a unique deflection, reciprocity and positive energy.

    * Well posed: the four conditions fix the unloaded cubic uniquely (no rigid-body
      motion is free), so every load gives one deflection.
    * Maxwell-Betti reciprocity: for a passive elastic support (zero right-hand sides) the
      deflection at ``x`` under a unit load at ``s`` equals that at ``s`` under a load at
      ``x``; the Green's function of a self-adjoint beam problem is symmetric.
    * Positive energy: the work sum_ij f_i G(x_i, x_j) f_j of any set of point loads f_i is
      twice the stored elastic energy (the strip's and its supports'), so the sampled Green's
      matrix is positive definite, G(s, s) > 0 in particular. A spring of the wrong sign
      stronger than the strip breaks this (its end gives way under a load).
    """
    support = instance(cls, params)
    conditions = support.conditions()
    assert isinstance(conditions, SupportConditions), (
        f"{cls.name}: conditions() must return SupportConditions"
    )
    assert isinstance(conditions.at_0, EndConditions) and isinstance(conditions.at_1, EndConditions)
    check_well_posed(conditions)
    if np.any(conditions.at_0.rhs) or np.any(conditions.at_1.rhs):
        return  # a prescribed displacement: the response is affine, not a Green's function
    points = np.array([0.2, 0.45, 0.7, 0.95])
    green = np.array([point_load_deflection(conditions, s, points) for s in points])
    scale = np.max(np.abs(green))
    # Round-off in an 8x8 solve with O(1) entries: 1e-10 leaves six orders of margin.
    assert np.allclose(green, green.T, rtol=0.0, atol=1e-10 * scale), (
        f"{cls.name}: the point-load response is not reciprocal (G(x, s) != G(s, x)); "
        "are the end conditions those of an elastic support?"
    )
    # Positive definite beyond round-off: the entries' round-off is below the 1e-10 of the
    # largest allowed for reciprocity above, while an elastic support's smallest eigenvalue
    # at these points is of order 1e-3 of the largest entry (clamped-free, clamped-clamped).
    energy = np.linalg.eigvalsh(0.5 * (green + green.T))
    assert np.all(np.diag(green) > 0.0) and energy[0] > 1e-10 * scale, (
        f"{cls.name}: the elastic energy of point loads is not positive (the Green's matrix "
        f"G(x_i, x_j) has eigenvalue {energy[0]:.3g}, largest entry {scale:.3g}); "
        "does a spring or a moment condition have the wrong sign?"
    )
