"""The support's four conditions (eq. S16) as equations on the drop's cubic.

The deflection is w = l^4 I4[p](z) + c0 + c1 z + c2 z^2 + c3 z^3 on the drop. Transported to
its meniscus, each end condition is a polynomial in the dry length d (d = -x_- from x = 0,
d = 1 - x_+ from x = 1; :func:`bendoframe.toolkit.matching.transport_polynomial`) acting on
(w, w_x, w_xx, w_xxx) there, and the cubic's x-derivatives carry powers of 1/l. So every
coefficient of the 4 x 4 system on c is a sum of the sixteen monomials d^k l^-j (j, k <= 3):
their coefficients are tabulated once, and each evaluation is one product of the 32
monomials (16 per end) with a fixed matrix (holomorphic in x_-, x_+, so complex steps pass
through).
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import SupportConditions
from bendoframe.toolkit.matching import transport_polynomial

#: Values and z-derivatives of (1, z, z^2, z^3) at z = 1: (w, w_z, w_zz, w_zzz) of the cubic there.
TAYLOR_AT_1 = np.array([[1.0, 1.0, 1.0, 1.0], [0.0, 1.0, 2.0, 3.0], [0.0, 0.0, 2.0, 6.0], [0.0, 0.0, 0.0, 6.0]])
_DERIVATIVES_AT_0 = np.array([1.0, 1.0, 2.0, 6.0])  # d^j/dz^j z^j = j! at z = 0
_EXPONENTS = np.arange(4)


class SupportRows:
    """``rows(x_-, x_+) -> (l, system, drop)``: the support's conditions written as

        system @ c = rhs - l^4 drop @ (I4, I4_z, I4_zz, I4_zzz)(z = 1),

    rows 0-1 from the end x = 0, rows 2-3 from x = 1; ``drop`` (4 x 4) is what the conditions
    make of the drop's own deflection l^4 I4, which vanishes with its derivatives at x_-: its
    rows 0-1 are zero."""

    def __init__(self, conditions: SupportConditions) -> None:
        self._polynomial, self.rhs = transport_polynomial(conditions)
        P = self._polynomial  # P[k, i, j]: coefficient of d^k, row i, on the j-th x-derivative
        one_power = np.eye(4)  # the monomial d^k l^-m feeds the x-derivative j = m only
        minus = np.einsum("mj,kij->kmij", one_power, P[:, :2] * _DERIVATIVES_AT_0)
        plus = np.einsum("mj,kij->kmij", one_power, P[:, 2:])
        # One product for both ends: the monomials at x_-, then at x_+ -> (system, drop) rows.
        self._table = np.zeros((32, 32))
        self._table[:16, :8] = minus.reshape(16, 8)
        self._table[16:, 8:16] = (plus @ TAYLOR_AT_1).reshape(16, 8)
        self._table[16:, 24:] = plus.reshape(16, 8)

    def __call__(self, x_minus, x_plus):
        length = x_plus - x_minus
        i1 = 1.0 / length
        i2 = i1 * i1
        i3 = i2 * i1
        monomials = []  # d^k l^-j in scalar arithmetic (Python floats or complex), end by end
        for d in (-x_minus, 1.0 - x_plus):
            d2 = d * d
            for dk in (1.0, d, d2, d2 * d):
                monomials += (dk, dk * i1, dk * i2, dk * i3)
        out = np.array(monomials) @ self._table
        return length, out[:16].reshape(4, 4), out[16:].reshape(4, 4)

    def many(self, x_minus: np.ndarray, x_plus: np.ndarray):
        """:meth:`__call__` for several pairs of menisci at once: ``(l[k], system[k], drop[k])``."""
        length = x_plus - x_minus
        dry = np.stack([-x_minus, 1.0 - x_plus], axis=1)[:, :, None] ** _EXPONENTS  # (k, end, d^j)
        monomials = dry[:, :, :, None] * ((1.0 / length)[:, None] ** _EXPONENTS)[:, None, None, :]
        out = monomials.reshape(-1, 32) @ self._table
        return length, out[:, :16].reshape(-1, 4, 4), out[:, 16:].reshape(-1, 4, 4)

    def for_rows(self, x_minus: np.ndarray, x_plus: np.ndarray):
        """:meth:`many` with the monomials as products: each within an ulp of :meth:`many`'s
        powers, in half the time; for the rows of a batch of runs (the single run keeps
        :meth:`many`, whose rounding its recorded numbers carry)."""
        length = x_plus - x_minus
        i1 = 1.0 / length
        inverse = np.stack([np.ones_like(i1), i1, i1 * i1, i1 * i1 * i1], axis=1)  # l^-j
        d = np.stack([-x_minus, 1.0 - x_plus], axis=1)
        d2 = d * d
        dry = np.stack([np.ones_like(d), d, d2, d2 * d], axis=2)  # (k, end, d^j)
        out = (dry[:, :, :, None] * inverse[:, None, None, :]).reshape(-1, 32) @ self._table
        return length, out[:, :16].reshape(-1, 4, 4), out[:, 16:].reshape(-1, 4, 4)

    def shear_columns(self, x_minus, x_plus) -> tuple[np.ndarray, np.ndarray]:
        """The rows' coefficients on w_xxx at each meniscus, (rows 0-1, rows 2-3): how a jump
        in the shear force there (a line force) enters the conditions; (R, 2) each for the
        menisci of R rows."""
        P = self._polynomial[:, :, 3]
        return _powers(-x_minus) @ P[:, :2], _powers(1.0 - x_plus) @ P[:, 2:]


def _powers(d) -> np.ndarray:
    """(1, d, d^2, d^3), along a last axis where ``d`` is an array (the rows of a batch)."""
    return np.stack([np.ones_like(d), d, d * d, d * d * d], axis=-1)
