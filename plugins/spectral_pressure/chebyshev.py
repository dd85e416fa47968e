"""Chebyshev interpolation on 0 <= z <= 1: the linear maps the pressure scheme needs.

The pressure is the polynomial of degree N through its values at the Gauss-Lobatto points
z_j = (1 - cos(pi j / N)) / 2. Integrating it four times from z = 0 gives a polynomial of
degree N + 4, so the deflection is an exact integral of the pressure: no quadrature error
and no differencing of the state.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.polynomial import chebyshev as C


class ChebyshevMaps:
    """Matrices acting on the N + 1 nodal values of a polynomial p(z).

    ``at(z)`` gives, at the points ``z``, the maps to p, p_z and I4, the four-fold integral
    of p from z = 0 (I4 and its first three derivatives vanish there); ``int4_end[k]`` is
    the k-th z-derivative of I4 at z = 1 and ``diff_end`` is p_z at z = 0 and z = 1.
    """

    def __init__(self, n: int) -> None:
        self.n = n
        s = -np.cos(np.pi * np.arange(n + 1) / n)  # on -1 <= s <= 1, z = (s + 1) / 2
        # d/dz = 2 d/ds and dz = ds / 2: integration and differentiation in z scale by 1/2, 2.
        self._coeffs = np.linalg.inv(C.chebvander(s, n))  # nodal values -> coefficients
        self._d1 = C.chebder(self._coeffs, m=1, scl=2.0)
        self._i4 = C.chebint(self._coeffs, m=4, lbnd=-1.0, scl=0.5)
        self.int4_end = np.array([self._values(C.chebder(self._i4, m=k, scl=2.0), [1.0])[0] for k in range(4)])
        self.diff_end = self._values(self._d1, [0.0, 1.0])

    @staticmethod
    def _values(coeffs: np.ndarray, z) -> np.ndarray:
        """(len(z), N + 1): the polynomial with these coefficient columns at the points z."""
        return C.chebval(2.0 * np.asarray(z, dtype=float) - 1.0, coeffs).T

    def at(self, z) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The maps from nodal values to p, p_z and I4 at the points ``z``."""
        return self._values(self._coeffs, z), self._values(self._d1, z), self._values(self._i4, z)

    def int4_of_many(self, p: np.ndarray, z: np.ndarray) -> np.ndarray:
        """I4 of several polynomials (wall profiles): row k of ``p`` (nodal values) at the
        points in row k of ``z``, one series each, summed in one recurrence."""
        return C.chebval(2.0 * z.T - 1.0, self._i4 @ p.T, tensor=False).T


@functools.lru_cache(maxsize=64)  # every rung of the error control (12 to 192 by 4), and a few more
def maps_of_degree(n: int) -> ChebyshevMaps:
    """The maps for degree ``n``, built once per process (they depend on ``n`` alone)."""
    return ChebyshevMaps(n)
