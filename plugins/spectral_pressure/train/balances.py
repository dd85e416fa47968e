"""A train's balances: every drop's tested masses and fluxes (the single-drop scheme's Galerkin
rows, eqs. S18, S26) and the wetting law's pressure at every meniscus (eq. S17), for a stack of
states at once, with their Jacobian and the volumes held.

:class:`TrainBalances` is a part of :class:`~.system.SpectralTrainSystem`: it reads the
system's test functions, its strip (:meth:`~.system.SpectralTrainSystem.gaps_of`), mobility
and wetting law.

**The Jacobian.** At fixed menisci the gaps are affine in the pressures, so the pressure
columns come from that map (:meth:`TrainBalances.response`: the strip's values with every
drop's I4 end values as columns). The menisci move the strip under every drop; their 2K
columns are complex steps, all evaluated as one stack of 2K states.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import Side

_STEP = 1e-30  # complex step: exact to round-off whatever its size


class TrainBalances:
    """``(Phi, G, F)`` of the tested mass balances and the meniscus rows for one state or a
    stack, their Jacobian, and every drop's volume put back by its own pressure shift."""

    def _laws(self, t, a, b, ends) -> tuple[np.ndarray, np.ndarray]:
        """The wetting law's pressure at every rear and every front meniscus, flat over the
        menisci of ``a`` and ``b`` (..., K); ``t`` (one per state) broadcasts against them,
        ``ends`` is (..., K, 4)."""
        nu, law = self.model.bendability, self.model.wetting.pressures
        t = np.repeat(np.asarray(t, dtype=float), a.size // np.size(t))
        ends = ends.reshape(-1, 4)
        return (law(Side.MINUS, t, a.reshape(-1), ends[:, 0], ends[:, 1], nu),
                law(Side.PLUS, t, b.reshape(-1), ends[:, 2], ends[:, 3], nu))

    def _rows_of(self, t, Y: np.ndarray, g):
        """``(Phi, F, frame weights)`` of every state in the stack ``Y`` (S, P + 2K), whose strip
        is ``g``."""
        p, a, b = self.split(Y)
        S, n, P = Y.shape[0], self.N + 1, self.P
        phi = np.zeros((S, P + 2 * self.K), dtype=g.h.dtype)
        force = np.zeros_like(phi)
        tested = g.h @ self.h_tests  # (S, K, 3n): the tests, then the frame weights (1 - z) L_j', z L_j'
        phi[:, :P] = (g.lengths[..., None] * tested[..., :n]).reshape(S, P)
        minus_flux = (self.mobility / g.lengths)[..., None] * (g.h * g.h * g.h * g.p_z)
        force[:, :P] = -(minus_flux @ self.test_z).reshape(S, P)
        minus, plus = self._laws(t, a, b, g.ends)
        force[:, P::2] = p[..., 0] - minus.reshape(S, -1)
        force[:, P + 1 :: 2] = p[..., -1] - plus.reshape(S, -1)
        return phi, force, tested[..., n:]

    def _frames(self, frame_tested: np.ndarray) -> np.ndarray:
        """The frame matrices G (S, size, size): drop k's rows on its own menisci's columns."""
        S, n, P = frame_tested.shape[0], self.N + 1, self.P
        frame = np.zeros((S, P + 2 * self.K, P + 2 * self.K), dtype=frame_tested.dtype)
        rows = np.arange(P)
        rear = P + 2 * (rows // n)
        frame[:, rows, rear] = frame_tested[..., :n].reshape(S, P)
        frame[:, rows, rear + 1] = frame_tested[..., n:].reshape(S, P)
        return frame

    def balance(self, t: float, y: np.ndarray):
        """``(Phi, G, F)``: every drop's tested masses with their frame terms, the fluxes, and
        the wetting law's pressure at every meniscus (eqs. S17, S18, S26)."""
        g = self.gaps(y)  # the last state's strip is kept: after a step it is the held one
        phi, force, frame_tested = self._rows_of(np.array([t]), y[None, :], self.stacked(g))
        return phi[0], self._frames(frame_tested)[0], force[0]

    def balances(self, t: np.ndarray, y: np.ndarray):
        """:meth:`balance` at several states in one evaluation (the stages of a Radau step)."""
        phi, force, frame_tested = self._rows_of(t, y, self.gaps_of(y))
        return phi, self._frames(frame_tested), force

    def masses(self, t: float, y: np.ndarray) -> np.ndarray:
        """Phi alone: the tested masses (zero on the meniscus rows, as in :meth:`balance`)."""
        g = self.gaps(y)
        phi = np.zeros(self.P + 2 * self.K)
        phi[: self.P] = (g.lengths[:, None] * (g.h @ self.test)).ravel()
        return phi

    def response(self, y: np.ndarray, shifts: bool = False):
        """How the gaps respond to the pressures at fixed menisci: dh/dp at every drop's
        quadrature points (K, Q, m), d(h, h_x)/dp at every meniscus (K, 4, m) and d(v(a_k),
        v(b_k))/dp (K, 8, m), for the m = K (N + 1) pressures, or with ``shifts`` for the K shifts
        of one drop's pressure by a constant (the strip's values with the columns at once)."""
        K = self.K
        g = self.gaps(y)
        drops = np.arange(K)
        own_end = self.cheb.int4_end.sum(axis=1, keepdims=True) if shifts else self.cheb.int4_end
        own_h = self.I4q.sum(axis=1, keepdims=True) if shifts else self.I4q
        m = own_end.shape[1]
        e_p = np.zeros((K, 4, K, m))  # each drop's I4 end values, from its own pressures only
        e_p[drops, :, drops, :] = own_end
        starts, fronts = g.strip.values(e_p.reshape(1, K, 4, K * m))
        h_p = self.powers @ (starts[0] * g.strip.to_cubic[0][..., None])
        h_p.reshape(K, -1, K, m)[drops, :, drops, :] += (g.lengths**4)[:, None, None] * own_h  # its own p
        ends_p = np.concatenate([starts[0, :, :2], fronts[0, :, :2]], axis=1)
        return h_p, ends_p, np.concatenate([starts[0], fronts[0]], axis=1)

    def balance_jacobian(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """dPhi/dy and dF/dy: the pressure columns from the affine map p -> h, the menisci's by
        complex steps, all 2K of them as one stack."""
        K, n, P = self.K, self.N + 1, self.P
        size = P + 2 * K
        h_p, ends_p, _ = self.response(y)
        g = self.gaps(y)
        phi_y, force_y = np.zeros((size, size)), np.zeros((size, size))
        phi_y[:P, :P] = (g.lengths[:, None, None] * (self.test.T @ h_p)).reshape(P, P)
        flux_p = self.test_z.T @ ((3.0 * g.h * g.h * g.p_z)[..., None] * h_p)
        drops = np.arange(K)
        flux_p.reshape(K, n, K, n)[drops, :, drops, :] += self.test_z.T @ ((g.h * g.h * g.h)[..., None] * self.Dq)
        force_y[:P, :P] = (-(self.mobility / g.lengths)[:, None, None] * flux_p).reshape(P, P)
        force_y[P:, :P] = self._pressure_columns(t, y, g, ends_p)
        steps = np.tile(y.astype(complex), (2 * K, 1))
        steps[np.arange(2 * K), P + np.arange(2 * K)] += 1j * _STEP
        phi_c, force_c, _ = self._rows_of(np.full(2 * K, t), steps, self.gaps_of(steps))
        phi_y[:, P:], force_y[:, P:] = phi_c.imag.T / _STEP, force_c.imag.T / _STEP
        return phi_y, force_y

    def _pressure_columns(self, t: float, y: np.ndarray, g, ends_p: np.ndarray) -> np.ndarray:
        """dF/dp of the meniscus rows, p_end - p_law(h, h_x) (2K, P): the law's slopes in h and
        in h_x by complex steps (both at once, as two states), the gaps' response to p from
        ``ends_p``."""
        K, n, P = self.K, self.N + 1, self.P
        _, a, b = self.split(y)
        stepped = np.stack([g.ends, g.ends]).astype(complex)  # step h in the first, h_x in the second
        stepped[0, :, 0::2] += 1j * _STEP
        stepped[1, :, 1::2] += 1j * _STEP
        minus, plus = self._laws(np.array([t, t]), np.stack([a, a]), np.stack([b, b]), stepped)
        slopes = np.stack([minus.reshape(2, K), plus.reshape(2, K)], axis=2).imag / _STEP  # (h | h_x, K, rear | front)
        rows = -(slopes[0, ..., None] * ends_p[:, 0::2] + slopes[1, ..., None] * ends_p[:, 1::2])  # (K, 2, P)
        rows = rows.reshape(2 * K, P)
        rows[np.arange(2 * K), n * np.repeat(np.arange(K), 2) + np.tile([0, n - 1], K)] += 1.0
        return rows

    def holding(self, t: float, y: np.ndarray, volume: float):
        """``y`` with each drop's pressure shifted by its own constant so that every drop holds
        its target volume (each drop's volume is an invariant of its own). At fixed menisci the
        gaps are affine in the shifts, so one solve is exact, and the new state's strip is the
        old one plus the shifts' response, kept for the balance, events and record that ask for
        it next."""
        g = self.gaps(y)
        h_s, ends_s, dry_s = self.response(y, shifts=True)
        weights = self.test.sum(axis=1)  # l h @ these: a drop's volume, as its masses' sum
        now = g.lengths * (g.h @ weights)
        unit = g.lengths[:, None] * (weights @ h_s)
        delta = np.linalg.solve(unit, self.targets - now)
        y = y.copy()
        y[: self.P] += np.repeat(delta, self.N + 1)
        c_s = dry_s[:, :4] * g.strip.to_cubic[0][..., None]
        moved = g._replace(h=g.h + h_s @ delta, ends=g.ends + ends_s @ delta, dry=g.dry + dry_s @ delta,
                           c=g.c + c_s @ delta, p_z=g.p_z + delta[:, None] * self.Dq.sum(axis=1))
        self.keep(y, moved)
        return y, self.masses(t, y)
