"""The analytic Jacobian of the finite-volume scheme (:mod:`.system`), sparse and exact.

The right-hand side (eqs. S28-S29 on the mapped drop) is differentiated by hand in the cell
averages U and by complex step in the two meniscus positions:

* **Ghost closure.** At each meniscus the two support conditions (transported as in
  :func:`bendoframe.toolkit.matching.meniscus_conditions`) and the pressure condition (eq. S17)
  make the three ghosts linear in the three nearest cells, except through the pressure
  p(h, h_x), whose two derivatives come from a complex step of the wetting law. The
  3 x 3 blocks ``G_-`` and ``G_+`` are d(ghosts)/d(cells).
* **Pressure gradient.** D_zzzzz at face f uses six values, so dgrad/dU is a band of
  six diagonals, corrected near the menisci by ``G_-`` and ``G_+``.
* **Fluxes.** Q_f = -(Z_f grad_f + A_f V_f) / l (eq. S27) with the Zhornitskaya-Bertozzi
  Z_f, the face average A_f and the mapping velocity V_f = (1 - z_f) dx_-/dt + z_f dx_+/dt.
  The first two terms give a 7-point band in dU/dt; the third couples every cell to the
  three cells at each meniscus through dx_-/dt and dx_+/dt (eq. S29): a rank-2 term,
  stored as six dense columns.
* **Positions.** The columns for x_- and x_+ (every row depends on l, on the transported
  conditions and, for a taper, on h0 along the drop) are ``Im f(y + i e e_k) / e``: exact
  to round-off for any support, geometry and wetting law, at the cost of two complex
  right-hand sides.

The result has exactly the sparsity pattern of :meth:`FiniteVolumeSystem._sparsity` and is
assembled straight into its compressed columns.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from bendoframe_plugins.finite_volume.differences import fifth_difference
from bendoframe_plugins.finite_volume.small_linalg import solve_2x2
from bendoframe_plugins.finite_volume.transport import separated

from bendoframe.interfaces import MeniscusState, Side

if TYPE_CHECKING:
    from bendoframe_plugins.finite_volume.system import FiniteVolumeSystem

_STEP = 1e-30  # complex step: no subtractive cancellation, so any tiny step is exact


class AnalyticJacobian:
    """``J(t, y)`` for one :class:`FiniteVolumeSystem`, as a CSC matrix on its pattern."""

    def __init__(self, system: FiniteVolumeSystem) -> None:
        self.system = system
        n = system.n
        self.n = n
        pattern = sp.csc_matrix(system.jac_sparsity)
        pattern.sort_indices()
        self.indices, self.indptr = pattern.indices.copy(), pattern.indptr.copy()
        self.shape = pattern.shape
        slot = {}
        for col in range(n + 2):
            for k in range(self.indptr[col], self.indptr[col + 1]):
                slot[(int(self.indices[k]), col)] = k
        # Where each computed value goes: band, rank-2 columns, rows n and n+1, positions.
        j = np.arange(n)[:, None]
        band_cols = j - 3 + np.arange(7)[None, :]
        self.band_valid = (band_cols >= 0) & (band_cols < n)
        rows_b, cols_b = np.broadcast_arrays(j, band_cols)
        self.band_slots = np.array(
            [slot[(int(r), int(c))] for r, c in zip(rows_b[self.band_valid], cols_b[self.band_valid])]
        )
        self.shared = np.array([0, 1, 2, n - 3, n - 2, n - 1])
        self.lowrank_slots = np.array([[slot[(r, int(c))] for c in self.shared] for r in range(n)])
        self.meniscus_slots = np.array([[slot[(r, int(c))] for c in self.shared] for r in (n, n + 1)])
        self.position_slots = np.array([[slot[(r, c)] for c in (n, n + 1)] for r in range(n + 2)])
        self.slots = np.concatenate(
            [self.band_slots, self.lowrank_slots.ravel(), self.meniscus_slots[0, :3], self.meniscus_slots[1, 3:]]
        )
        self.nnz = pattern.nnz
        # Face f's fifth difference uses cells f-3 .. f+2 (0-based).
        g5_cols = np.arange(n + 1)[:, None] - 3 + np.arange(6)[None, :]
        self.g5_base = np.where((g5_cols >= 0) & (g5_cols < n), system.w5[None, :], 0.0)

    # -- the ghost closure and its derivative ------------------------------------------

    def _pressure_slopes(self, side: Side, t: float, x: float, h: float, h_x: float) -> tuple[float, float]:
        """dp/dh and dp/dh_x of the wetting law at a meniscus, by complex step."""
        model = self.system.model
        nu = model.bendability
        law = model.wetting.pressure
        p_h = law(MeniscusState(side=side, x=x, h=h + 1j * _STEP, h_x=h_x, t=t, bendability=nu))
        p_hx = law(MeniscusState(side=side, x=x, h=h, h_x=h_x + 1j * _STEP, t=t, bendability=nu))
        return float(np.imag(p_h)) / _STEP, float(np.imag(p_hx)) / _STEP

    def _h0_at(self, x: float) -> tuple[float, float]:
        """h0 and its slope at a meniscus."""
        s = self.system
        if s.parallel:
            return s._h0_parallel, 0.0
        xs = np.array([x])
        return float(s.model.geometry.h0(xs)[0]), float(s.model.geometry.h0(xs, 1)[0])

    def _ghost_blocks(self, t: float, xm: float, xp: float, D: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``G_-`` = d(D_0, D_1, D_2)/d(D_3, D_4, D_5) and ``G_+`` = d(D_n+3..n+5)/d(D_n..n+2)."""
        s = self.system
        n, w4 = self.n, s.w4
        length = xp - xm
        S = s.stencil4 * (length ** -np.arange(1.0, 5.0))[:, None]
        (Rm, rm), (Rp, rp) = s._transport(xm, xp)  # = bendoframe.toolkit.matching.meniscus_conditions
        Rm, Rp = separated(Rm, rm)[0], separated(Rp, rp)[0]  # as the residual solves them
        l5 = length**5

        C = Rm @ S
        G1 = -solve_2x2(C[:, :2], C[:, 2:])  # d(D1, D2)/d(D3, D4)
        c = S @ D[1:5]
        dc = S[:, :2] @ G1 + S[:, 2:]  # d(w, w', w'', w''' at x_-)/d(D3, D4)
        h0, h0_x = self._h0_at(xm)
        p_h, p_hx = self._pressure_slopes(Side.MINUS, t, xm, h0 + c[0], h0_x + c[1])
        G_minus = np.zeros((3, 3))
        G_minus[1:, :2] = G1
        G_minus[0, :2] = (l5 * (p_h * dc[0] + p_hx * dc[1]) - w4[1:3] @ G1 - w4[3:5]) / w4[0]
        G_minus[0, 2] = -w4[5] / w4[0]

        C = Rp @ S
        G1 = -solve_2x2(C[:, 2:], C[:, :2])  # d(D_n+3, D_n+4)/d(D_n+1, D_n+2)
        c = S @ D[n + 1 : n + 5]
        dc = S[:, :2] + S[:, 2:] @ G1
        h0, h0_x = self._h0_at(xp)
        p_h, p_hx = self._pressure_slopes(Side.PLUS, t, xp, h0 + c[0], h0_x + c[1])
        G_plus = np.zeros((3, 3))
        G_plus[:2, 1:] = G1
        G_plus[2, 0] = -w4[0] / w4[5]
        G_plus[2, 1:] = (l5 * (p_h * dc[0] + p_hx * dc[1]) - w4[1:3] - w4[3:5] @ G1) / w4[5]
        return G_minus, G_plus

    def _fifth_difference_rows(self, G_minus: np.ndarray, G_plus: np.ndarray) -> np.ndarray:
        """dD5_f/dU on the band: entry (f, k) is the derivative in cell f - 3 + k."""
        n, w5 = self.n, self.system.w5
        G5 = self.g5_base.copy()
        for f in range(3):  # faces reaching the ghosts at x_-: ext index e = f + k < 3
            for k in range(3 - f):
                G5[f, 3 - f : 6 - f] += w5[k] * G_minus[f + k]
        for f in range(n - 2, n + 1):  # ext index e = f + k > n + 2
            for k in range(n + 3 - f, 6):
                G5[f, n - f : n - f + 3] += w5[k] * G_plus[f + k - n - 3]
        return G5

    # -- the whole Jacobian ------------------------------------------------------------

    def __call__(self, t: float, y: np.ndarray) -> sp.csc_matrix:
        s, n, dz = self.system, self.n, self.system.dz
        y = np.asarray(y, dtype=float)
        U, xm, xp = y[:n], float(y[n]), float(y[n + 1])
        length = xp - xm
        D, H, _, _ = s.boundary(t, y)
        G_minus, G_plus = self._ghost_blocks(t, xm, xp, D)
        D5 = fifth_difference(D, dz)  # at every face
        k8 = s.mobility / length**8
        grad = k8 * D5
        dgrad = k8 * self._fifth_difference_rows(G_minus, G_plus)  # (n+1) x 6 band

        # Kinematic conditions: dx_-/dt = -u_-^2 grad_0 with u_- = 1.5 U_1 - 0.5 U_2.
        u_m = 1.5 * U[0] - 0.5 * U[1]
        u_p = 1.5 * U[-1] - 0.5 * U[-2]
        dxm, dxp = -u_m * u_m * grad[0], -u_p * u_p * grad[n]
        g_m = -u_m * u_m * dgrad[0, 3:6]  # cells 0, 1, 2
        g_m[:2] += -2.0 * u_m * grad[0] * np.array([1.5, -0.5])
        g_p = -u_p * u_p * dgrad[n, 0:3]  # cells n-3, n-2, n-1
        g_p[1:] += -2.0 * u_p * grad[n] * np.array([-0.5, 1.5])

        # Face values and their slopes in the left (L) and right (R) cell of each face.
        left = np.empty(n + 1)
        right = np.empty(n + 1)
        left[1:], right[:-1] = U, U
        if s.conservative:
            active = np.ones(n + 1, dtype=bool)
            active[0] = active[n] = False
            left[0], right[n] = 1.0, 1.0  # placeholders, masked out below
        else:
            active = np.ones(n + 1, dtype=bool)
            left[0] = D[2] + H[2]
            right[n] = D[n + 3] + H[n + 3]
        a, b = left, right
        Z = 2.0 * a * a * b * b / (a + b)
        Z_a = 2.0 * a * b * b * (a + 2.0 * b) / (a + b) ** 2
        Z_b = 2.0 * a * a * b * (2.0 * a + b) / (a + b) ** 2
        A = 0.5 * (a + b)
        zf = s.z_faces
        V = (1.0 - zf) * dxm + zf * dxp
        scale = np.where(active, -1.0 / length, 0.0)  # dQ_f = scale_f * d(Z grad + A V)

        # dQ_f/dU on the band (f, cell f - 3 + k), k = 0..5, then the ghosts' own slopes.
        dQ = (scale * Z)[:, None] * dgrad
        own_L = scale * (Z_a * grad + 0.5 * V)  # d/d(left value): cell f-1 at k = 2
        own_R = scale * (Z_b * grad + 0.5 * V)  # d/d(right value): cell f at k = 3
        dQ[1:, 2] += own_L[1:]
        dQ[:-1, 3] += own_R[:-1]
        if not s.conservative:  # the outer ghost value at a meniscus face is G_-[2] / G_+[0]
            dQ[0, 3:6] += own_L[0] * G_minus[2]
            dQ[n, 0:3] += own_R[n] * G_plus[0]

        # dU_j/dt = -(Q_{j+1} - Q_j) / dz: a 7-point band, column j - 3 + m.
        band = np.zeros((n, 7))
        band[:, 1:] -= dQ[1:, :]
        band[:, :6] += dQ[:-1, :]
        band /= dz
        # The rank-2 part through the mapping velocity: cells 0..2 and n-3..n-1.
        cm = scale * A * (1.0 - zf)
        cp = scale * A * zf
        lowrank = np.empty((n, 6))
        lowrank[:, :3] = -(cm[1:] - cm[:-1])[:, None] * g_m[None, :] / dz
        lowrank[:, 3:] = -(cp[1:] - cp[:-1])[:, None] * g_p[None, :] / dz

        values = np.concatenate([band[self.band_valid], lowrank.ravel(), g_m, g_p])
        data = np.bincount(self.slots, weights=values, minlength=self.nnz)
        data[self.position_slots[:, 0]] = self._position_column(t, y, n)
        data[self.position_slots[:, 1]] = self._position_column(t, y, n + 1)
        return sp.csc_matrix((data, self.indices, self.indptr), shape=self.shape)

    def _position_column(self, t: float, y: np.ndarray, k: int) -> np.ndarray:
        """df/dy_k by complex step (every row depends on the positions)."""
        yc = y.astype(complex)
        yc[k] += 1j * _STEP
        return self.system.rhs(t, yc).imag / _STEP
