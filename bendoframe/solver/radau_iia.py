"""The three-stage Radau IIA method (order 5): its coefficients, the eigen-decomposition that
splits its Newton system, its error estimate and its collocation polynomial.

Hairer & Wanner, *Solving Ordinary Differential Equations II*, section IV.8 (RADAU5). The
stages sit at c = ((4 - sqrt 6) / 10, (4 + sqrt 6) / 10, 1); the last is the step's end
(stiffly accurate, hence L-stable, and the algebraic rows of a DAE hold there).
"""

from __future__ import annotations

import math

import numpy as np

_S6 = math.sqrt(6.0)

#: Stage times as fractions of the step.
C = np.array([(4.0 - _S6) / 10.0, (4.0 + _S6) / 10.0, 1.0])

#: The Radau IIA coefficients: Y_i = y_n + h sum_j A_ij f(Y_j).
A = np.array([
    [(88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0, (-2.0 + 3.0 * _S6) / 225.0],
    [(296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0, (-2.0 - 3.0 * _S6) / 225.0],
    [(16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0],
])

#: A^-1: the collocation polynomial's derivative at the stages, h u'(t_i) = sum_j (A^-1)_ij Z_j.
A_INV = np.linalg.inv(A)

#: The weights of the last stage, y_{n+1} - y_n = h sum_j B_j f(Y_j).
B = A[2]


def _eigen() -> tuple[complex, np.ndarray, np.ndarray]:
    """A^-1 = V diag(gamma, lambda, conj lambda) V^-1 with gamma real and Im lambda > 0."""
    values, vectors = np.linalg.eig(A_INV)
    order = np.argsort(values.imag)  # conj lambda, gamma, lambda
    values, vectors = values[order[[1, 2, 0]]], vectors[:, order[[1, 2, 0]]]
    vectors[:, 0] = vectors[:, 0].real  # the real eigenvector, without round-off's imaginary part
    return values, vectors, np.linalg.inv(vectors)


EIGENVALUES, V, V_INV = _eigen()
#: The real eigenvalue of A^-1, 3 + 3^(2/3) - 3^(1/3), and the complex one with Im > 0.
GAMMA, LAMBDA = float(EIGENVALUES[0].real), complex(EIGENVALUES[1])

#: V^-1 on a real residual in real arithmetic: rows (Re, Re, Im) of V^-1's first two rows,
#: the real system's right side and the complex one's real and imaginary parts.
TO_EIGEN = np.vstack([V_INV[0].real, V_INV[1].real, V_INV[1].imag])
#: Back from (w_real, Re w, Im w) to the stages: V's columns for gamma, lambda and conj lambda
#: summed, V_0 w_real + 2 Re(V_1 w).
FROM_EIGEN = np.column_stack([V[:, 0].real, 2.0 * V[:, 1].real, -2.0 * V[:, 1].imag])

#: The embedded error estimate's weights: err = (gamma M - h J)^-1 (h f(y_n) + sum_i E_i M Z_i).
E = np.array([-13.0 - 7.0 * _S6, -13.0 + 7.0 * _S6, -1.0]) / 3.0

#: Z_i = sum_k Q_k C_i^k (k = 1..3) -> Q = _TO_POWERS @ Z: the collocation polynomial in powers of s.
_TO_POWERS = np.linalg.inv(np.vander(C, 4, increasing=True)[:, 1:])


class CollocationDense:
    """The collocation polynomial of the last step, y(t_n + s h) = y_n + sum_k Q_k s^k,
    through y_n and the three stages (an interpolant of order 3 inside the step, used also
    to predict the next step's stages)."""

    def __init__(self, t_old: float, h: float, y_old: np.ndarray, Z: np.ndarray) -> None:
        self.t_old, self.h, self.y_old = t_old, h, y_old
        self.powers = _TO_POWERS @ Z

    def __call__(self, t: float) -> np.ndarray:
        s = (t - self.t_old) / self.h
        q1, q2, q3 = self.powers
        return self.y_old + s * (q1 + s * (q2 + s * q3))

    def increments(self, t: float, times: np.ndarray) -> np.ndarray:
        """y(times) - y(t), extrapolated past the step: the next step's predicted stages."""
        s = (np.asarray(times) - self.t_old) / self.h
        s0 = (t - self.t_old) / self.h
        powers = np.empty((s.size, 3))
        powers[:, 0] = s - s0
        powers[:, 1] = s * s - s0 * s0
        powers[:, 2] = s * s * s - s0 * s0 * s0
        return powers @ self.powers
