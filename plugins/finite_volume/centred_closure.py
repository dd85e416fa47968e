"""The centred meniscus closure, a variant of the supplement's (``meniscus_closure = "centred"``).

The two inner ghosts at each meniscus are solved so that the support's transported
conditions hold for (w, w', w'', w''') taken from centred four-point stencils about the
meniscus face (ghosts and cells together), rather than for a one-sided w, w' from the cells
(:mod:`.closure`). At a clamp the conditions then stay regular as the dry length d goes
to zero (the one-sided closure's w'' grows like w / d^2 there, and a drop cannot reach the
clamp); the conditions are first separated (:func:`.transport.separated`) so that the
ghosts carry only the cells' round-off. The kinematic conditions then use the two-point,
second-order U at the meniscus.
"""

from __future__ import annotations

import numpy as np
from bendoframe_plugins.finite_volume.small_linalg import solve_2x2
from bendoframe_plugins.finite_volume.transport import separated

from bendoframe.toolkit.fd_weights import fd_weights

_FACE4 = np.arange(-1.5, 2.0)  # stencil offsets about a face, 4 points


class CentredClosure:
    """Inner ghosts and meniscus values from centred stencils, for ``n`` cells of width ``dz``."""

    def __init__(self, n: int, dz: float) -> None:
        self.n = n
        self.stencil4 = np.array([fd_weights(_FACE4, k) / dz**k for k in range(4)])

    def fill(self, D: np.ndarray, length, conditions) -> tuple[np.ndarray, np.ndarray]:
        """Set D[1], D[2], D[n+3], D[n+4]; return (w, w', w'', w''') at x_- and x_+."""
        n = self.n
        inv = 1.0 / length  # d^k/dx^k (D / l) = D_(kz) / l^(k+1)
        S = self.stencil4 * np.array([inv, inv * inv, inv**3, inv**4])[:, None]
        (Rm, rm), (Rp, rp) = (separated(R, r) for R, r in conditions)
        C = Rm @ S
        D[1:3] = solve_2x2(C[:, :2], rm - C[:, 2:] @ D[3:5])
        C = Rp @ S
        D[n + 3 : n + 5] = solve_2x2(C[:, 2:], rp - C[:, :2] @ D[n + 1 : n + 3])
        return S @ D[1:5], S @ D[n + 1 : n + 5]

    @staticmethod
    def gaps(U: np.ndarray) -> tuple:
        """The two-point, second-order U at x_- and x_+."""
        return 1.5 * U[0] - 0.5 * U[1], 1.5 * U[-1] - 0.5 * U[-2]
