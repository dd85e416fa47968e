"""The fixed matrices of the degree-N scheme: quadrature, tests and the maps from the unknowns.

They depend on N alone, so they are built once per process and shared (read-only) by every
system of that degree.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from bendoframe_plugins.spectral_pressure.chebyshev import ChebyshevMaps, maps_of_degree
from bendoframe_plugins.spectral_pressure.support_rows import TAYLOR_AT_1


@dataclass(frozen=True)
class GalerkinMaps:
    """At the (5N + 12) / 2 Gauss-Legendre points z_q (weights w_q) of 0 <= z <= 1, which
    integrate every term of a parallel channel's balances exactly:

    ``D, I4``: the z-derivatives and four-fold integrals of the Lagrange polynomials L_j of
    the nodes; ``test``, ``test_z``: w_q L_j(z_q), w_q L_j'(z_q); ``h_tests``: the tests and
    the frame weights (1 - z) L_j', z L_j' side by side (one product with h gives both);
    ``p_maps``: p -> I4, p_z at z_q, then (0, 0, I4, I4_z, I4_zz, I4_zzz) at z = 1;
    ``c_maps``: the cubic's coefficients -> its values at z_q, then value and slope at
    z = 0 and at z = 1."""

    cheb: ChebyshevMaps
    z: np.ndarray
    w: np.ndarray
    D: np.ndarray
    I4: np.ndarray
    test: np.ndarray
    test_z: np.ndarray
    h_tests: np.ndarray
    p_maps: np.ndarray
    c_maps: np.ndarray


@functools.lru_cache(maxsize=64)  # every rung up to degree 128, and a few more
def galerkin_maps(n: int) -> GalerkinMaps:
    """The maps for degree ``n`` (cached; the arrays are read-only)."""
    cheb = maps_of_degree(n)
    nodes, weights = np.polynomial.legendre.leggauss((5 * n + 12) // 2)
    z, w = (nodes + 1.0) / 2.0, weights / 2.0
    L, D, I4 = cheb.at(z)
    powers = np.vstack([z**k for k in range(4)]).T
    test, test_z = w[:, None] * L, w[:, None] * D
    h_tests = np.hstack([test, (1.0 - z)[:, None] * test_z, z[:, None] * test_z])
    p_maps = np.vstack([I4, D, np.zeros((2, n + 1)), cheb.int4_end])
    c_maps = np.vstack([powers, np.eye(4)[:2], TAYLOR_AT_1[:2]])
    arrays = (z, w, D, I4, test, test_z, h_tests, p_maps, c_maps)
    for array in arrays:
        array.flags.writeable = False
    return GalerkinMaps(cheb, *arrays)
