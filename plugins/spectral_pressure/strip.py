"""The strip of the spectral-pressure scheme for given menisci: the deflection as an exact
integral of the pressure polynomial, w = l^4 I4[p](z) + c0 + c1 z + c2 z^2 + c3 z^3 on the drop,
the cubic's constants fixed by the support's conditions transported to the menisci (eq. S16),
and the dry cubics beyond (eqs. S12, S14).

:class:`StripMaps` is a part of :class:`~bendoframe_plugins.spectral_pressure.system.SpectralPressureSystem`:
it reads the system's Galerkin maps (``p_maps``, ``c_maps``, ``powers``, ``cheb``, ``zq``, ``wq``),
its support rows, geometry and effects, all set when the system is built.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.linalg import lapack

from bendoframe.toolkit.effect_terms import dry_side


class Gaps(NamedTuple):
    """The strip in one state: drop length, h at the quadrature points, (h, h_x) at x_- and
    x_+, the support's cubic c, p_z at the quadrature points, the shear jumps (w_xxx)."""

    length: float
    h: np.ndarray
    ends: np.ndarray
    c: np.ndarray
    p_z: np.ndarray
    jumps: tuple = (0.0, 0.0)


@dataclass
class Shape:
    """How the strip responds to the pressures for given menisci (the Jacobian's linear part):
    h = h_p @ p + ... at the quadrature points, and h, h_x at x_- and x_+ = ends_p @ p + ..."""

    length: float
    h_p: np.ndarray
    ends_p: np.ndarray  # (4, N + 1): h(x_-), h_x(x_-), h(x_+), h_x(x_+)


class StripMaps:
    """The strip in a state: gaps at the quadrature points and the menisci, the shape's
    linear response to the pressures, and the dry cubics' start values."""

    def _h0(self, x, derivative: int = 0):
        return self.model.geometry.h0(np.asarray(x), derivative)

    def gaps(self, y: np.ndarray, t: float = 0.0) -> Gaps:
        """The strip in the state ``y`` (effects see the time ``t``).

        The last real state's gaps are kept: after a step the integrator, the events and the
        record all ask for the same state."""
        if y.dtype != float:
            return self._gaps(y, t)
        t_key = t if self.effects is not None else 0.0  # without effects nothing depends on t
        last = self._last_gaps
        key = y.tobytes()  # cheaper than comparing arrays
        if last is not None and last[1] == t_key and last[0] == key:
            return last[2]
        out = self._gaps(y, t)
        self._last_gaps = (key, t_key, out)
        return out

    def _gaps(self, y: np.ndarray, t: float) -> Gaps:
        """w = l^4 I4[p] + the cubic the support's conditions (eq. S16) fix, and h = h0 + w."""
        N, Q = self.N, self.zq.size
        p = y[: N + 1]
        xm, xp = y[N + 1 :].tolist()  # Python scalars: several times faster arithmetic than numpy's
        length, system, drop = self.support(xm, xp)
        mapped = self.p_maps @ p
        rhs = self.support.rhs - length**4 * (drop @ mapped[2 * Q + 2 :])
        h, ends, c = self._strip(xm, length, system, rhs, mapped)
        jumps = (0.0, 0.0)
        if self.effects is not None and self.effects.shear:
            # The dry cubics start past the jumps in w_xxx (eq. S16 with a line force); the
            # jumps see the drop as it is without them.
            jumps = self.effects.jumps(self.effects.state(t, xm, xp, ends[0], ends[2], length * (h @ self.wq)))
            minus_rows, plus_rows = self.support.shear_columns(xm, xp)
            rhs = rhs + np.concatenate([minus_rows * jumps[0], -plus_rows * jumps[1]])
            h, ends, c = self._strip(xm, length, system, rhs, mapped)
        return Gaps(length, h, ends, c, mapped[Q : 2 * Q], jumps)

    def _strip(self, xm, length, system, rhs, mapped):
        """h at the quadrature points, (h, h_x) at both menisci and the cubic, given the support's rhs."""
        w, ends, c = self._deflection(length, system, rhs, mapped)
        if self.parallel:
            return w + self._h0_value, ends + self._h0_ends, c
        at = np.array([xm, xm + length])
        h = w + self._h0(xm + length * self.zq)
        return h, ends + np.stack([self._h0(at), self._h0(at, 1)], axis=1).ravel(), c

    def _deflection(self, length, system, rhs, mapped):
        """w = l^4 I4[p] + the cubic c that solves the support's conditions (eq. S16) with this
        rhs: w at the quadrature points, (w, w_x) at x_- and at x_+, and c."""
        Q = self.zq.size
        l4 = length**4
        c = solve_4x4(system, rhs)
        # (w, w_x) at z = 0 and z = 1 in scalars: the drop's own deflection vanishes at z = 0
        c0, c1, c2, c3 = c.tolist()
        i4, i4_z = mapped[2 * Q + 2 : 2 * Q + 4].tolist()
        inv = 1.0 / length
        ends = np.array([c0, c1 * inv, c0 + c1 + c2 + c3 + l4 * i4, (c1 + 2.0 * c2 + 3.0 * c3 + l4 * i4_z) * inv])
        return l4 * mapped[:Q] + self.powers @ c, ends, c

    def shape(self, xm, xp) -> Shape:
        """The linear map from pressures to gaps at fixed menisci (for the Jacobian)."""
        length, system, drop = self.support(xm, xp)
        l4 = length**4
        c_p = solve_4x4(system, -l4 * (drop @ self.cheb.int4_end))
        Q = self.zq.size
        cubic_p = self.c_maps @ c_p
        h_p = l4 * self.I4q + cubic_p[:Q]
        ends_p = (cubic_p[Q:] + l4 * self.p_maps[2 * Q : 2 * Q + 4]) * z_to_x(length)[:, None]
        return Shape(length, h_p, ends_p)

    def _dry_values(self, y: np.ndarray, g: Gaps | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(w, w_x, w_xx, w_xxx) at x_- and at x_+ where the dry cubics start (eq. S16; past
        a shear jump if an effect has one); ``g`` is the strip of ``y`` where it is at hand."""
        g = g if g is not None else self.gaps(y)
        c0, c1, c2, c3 = g.c.tolist()  # the cubic in z; at z = 1 it adds to l^4 I4's derivatives
        e0, e1, e2, e3 = (g.length**4 * (self.cheb.int4_end @ y[: self.N + 1])).tolist()
        i1 = 1.0 / g.length
        i2 = i1 * i1
        i3 = i2 * i1
        c_minus = np.array([c0, c1 * i1, 2.0 * c2 * i2, 6.0 * c3 * i3])
        c_plus = np.array([c0 + c1 + c2 + c3 + e0, (c1 + 2.0 * c2 + 3.0 * c3 + e1) * i1,
                           (2.0 * c2 + 6.0 * c3 + e2) * i2, (6.0 * c3 + e3) * i3])
        if g.jumps != (0.0, 0.0):
            c_minus, c_plus = dry_side(c_minus, c_plus, *g.jumps)
        return c_minus, c_plus


#: (w, w_z) at z = 0 and z = 1 of the cubic c0 + c1 z + c2 z^2 + c3 z^3, from (c0 .. c3).
CUBIC_ENDS = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0], [0.0, 1.0, 2.0, 3.0]])


def cubic_at(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Row k of ``c`` (c0 .. c3) as c0 + c1 z + c2 z^2 + c3 z^3 at row k of ``z``: the drop's cubic."""
    c0, c1, c2, c3 = (c[:, j : j + 1] for j in range(4))
    return c0 + z * (c1 + z * (c2 + z * c3))


def z_to_x(length):
    """(h, h_z) at x_- and at x_+ -> (h, h_x): the slopes divided by the drop length."""
    return np.array([1.0, 1.0 / length, 1.0, 1.0 / length])


def solve_4x4(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """matrix^-1 rhs by LAPACK's gesv directly (numpy's solve costs five times more for 4 x 4)."""
    gesv = lapack.dgesv if matrix.dtype == float and rhs.dtype == float else lapack.zgesv
    _, _, x, info = gesv(matrix, rhs)
    if info != 0:
        raise np.linalg.LinAlgError(f"the support's 4 x 4 system is singular (gesv info {info})")
    return x
