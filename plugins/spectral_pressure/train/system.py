"""A train of drops in the pressure scheme: each drop the single-drop scheme's Galerkin balances,
all of them on one strip (:mod:`.strip`).

State ``y = (p_1, ..., p_K, a_1, b_1, ..., a_K, b_K)``: each drop's pressure at the N + 1
Gauss-Lobatto points of its own mapped interval (one degree N for the train), then the menisci
in order along the strip. Rows: each drop's N + 1 tested masses (differential; their sum is its
volume, an invariant of its own), then the wetting law's pressure at every meniscus
(algebraic), in the menisci's order. The drops interact only through the strip: each one's
gap depends on every pressure through the cubics' coefficients, so the Jacobian's pressure
columns couple them (from the affine map p -> h at fixed menisci), and its menisci columns are
taken by complex step.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from bendoframe_plugins.spectral_pressure.galerkin import galerkin_maps
from bendoframe_plugins.spectral_pressure.strip import cubic_at
from bendoframe_plugins.spectral_pressure.train.moves import TrainMoves
from bendoframe_plugins.spectral_pressure.train.strip import TrainStrip, end_values, train_strip

from bendoframe.interfaces import MeniscusState, Side
from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.model import Model
from bendoframe.toolkit.matching import dry_cubic

_STEP = 1e-30  # complex step: exact to round-off whatever its size


class TrainGaps(NamedTuple):
    """The strip in one state, per drop: lengths, h at the quadrature points, (h, h_x) at a_k
    and at b_k, p_z at the quadrature points, and (w, w', w'', w''') where the dry cubics
    start, at a_k and at b_k, and the cubic on the drop."""

    lengths: np.ndarray
    h: np.ndarray
    ends: np.ndarray
    p_z: np.ndarray
    dry: np.ndarray
    c: np.ndarray


class SpectralTrainSystem(TrainMoves, BalanceSystem):
    """K drops (``model.drops``) at one degree ``degree``; ``labels`` name them by their place
    in the scene's list (a merged drop keeps the lower), ``targets`` are their volumes."""

    complex_step = True

    def __init__(self, model: Model, degree: int, labels: tuple[int, ...], y0: np.ndarray,
                 targets: np.ndarray) -> None:
        self.model, self.N, self.resolution, self.labels = model, degree, degree, tuple(labels)
        self.K = K = len(model.drops)
        maps = galerkin_maps(degree)
        self.cheb, self.zq, self.wq, self.Dq = maps.cheb, maps.z, maps.w, maps.D
        self.test, self.test_z, self.h_tests, self.p_maps = maps.test, maps.test_z, maps.h_tests, maps.p_maps
        self.I4q, self.powers = maps.I4, maps.c_maps[: maps.z.size]
        nu = model.bendability
        self.mobility = 0.0 if nu == 0.0 else 1.0 / (3.0 * abs(nu))
        n = degree + 1
        self.P = K * n  # where the menisci start in y
        self.measured = tuple(range(self.P, self.P + 2 * K))
        self.menisci_index = (self.P, self.P + 2 * K - 1)
        self.algebraic = np.zeros(self.P + 2 * K, dtype=bool)
        self.algebraic[self.P :] = True
        self.volume_rows = np.arange(self.P)
        self.targets = np.asarray(targets, dtype=float)
        self._y0 = np.asarray(y0, dtype=float)
        self._last: tuple[bytes, TrainGaps] | None = None

    @property
    def y0(self) -> np.ndarray:
        """The state the train starts from (the flattest one at t = 0, :mod:`.initial_state`)."""
        return self._y0

    # -- the strip -----------------------------------------------------------------------

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(pressures (K, N + 1), a (K), b (K)) of a state."""
        p = y[: self.P].reshape(self.K, self.N + 1)
        return p, y[self.P :: 2], y[self.P + 1 :: 2]

    def gaps(self, y: np.ndarray) -> TrainGaps:
        """The strip in the state ``y`` (the last real state's is kept)."""
        if y.dtype == float:
            key = y.tobytes()
            if self._last is not None and self._last[0] == key:
                return self._last[1]
            out = self._gaps(y)
            self._last = (key, out)
            return out
        return self._gaps(y)

    def _gaps(self, y: np.ndarray) -> TrainGaps:
        p, a, b = self.split(y)
        Q = self.zq.size
        strip = train_strip(self.model.conditions, a, b)
        mapped = p @ self.p_maps.T  # (K, 2Q + 6): I4 and p_z at z_q, then (0, 0, I4 .. I4_zzz at 1)
        e = mapped[:, 2 * Q + 2 :]
        c = np.linalg.solve(strip.matrix, strip.rhs - strip.drop_rows @ e.ravel()).reshape(self.K, 4)
        return self._assemble(strip, a, mapped, c, e)

    def _assemble(self, strip: TrainStrip, a, mapped, c, e) -> TrainGaps:
        Q = self.zq.size
        geometry = self.model.geometry
        lengths = strip.lengths
        h = (lengths**4)[:, None] * mapped[:, :Q] + c @ self.powers.T
        h = h + geometry.h0(a[:, None] + lengths[:, None] * self.zq)
        dry = np.array([np.concatenate(end_values(strip, k, c[k], e[k])) for k in range(self.K)])
        ends = np.empty((self.K, 4), dtype=h.dtype)
        at_a, at_b = a, a + lengths
        ends[:, 0] = dry[:, 0] + geometry.h0(at_a)
        ends[:, 1] = dry[:, 1] + geometry.h0(at_a, 1)
        ends[:, 2] = dry[:, 4] + geometry.h0(at_b)
        ends[:, 3] = dry[:, 5] + geometry.h0(at_b, 1)
        return TrainGaps(lengths, h, ends, mapped[:, Q : 2 * Q], dry, c)

    def response(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """How the gaps respond to the pressures at fixed menisci: dh/dp at every drop's
        quadrature points (K, Q, K (N + 1)) and d(h, h_x)/dp at every meniscus (K, 4, K (N + 1))."""
        _, a, b = self.split(y)
        n, K = self.N + 1, self.K
        strip = train_strip(self.model.conditions, a, b)
        lengths = strip.lengths
        ends_map = self.cheb.int4_end  # (4, n): p -> e
        e_p = np.zeros((4 * K, K * n))
        for k in range(K):
            e_p[4 * k : 4 * k + 4, k * n : (k + 1) * n] = ends_map
        c_p = -np.linalg.solve(strip.matrix, strip.drop_rows @ e_p).reshape(K, 4, K * n)
        h_p = np.einsum("qj,kjm->kqm", self.powers, c_p)
        ends_p = np.zeros((K, 4, K * n))
        for k in range(K):
            h_p[k, :, k * n : (k + 1) * n] += lengths[k] ** 4 * self.I4q
            start, end = end_values(strip, k, c_p[k], e_p[4 * k : 4 * k + 4])  # every column at once
            ends_p[k] = np.stack([start[0], start[1], end[0], end[1]])
        return h_p, ends_p

    # -- the balances --------------------------------------------------------------------

    def _pressure(self, k: int, side: Side, t: float, x, h, h_x):
        state = MeniscusState(side=side, x=x, h=h, h_x=h_x, t=t, bendability=self.model.bendability)
        return self.model.wetting.pressure(state)

    def _rows(self, t: float, y: np.ndarray):
        g = self.gaps(y)
        p, a, b = self.split(y)
        n, K = self.N + 1, self.K
        dtype = g.h.dtype
        phi = np.zeros(self.P + 2 * K, dtype=dtype)
        force = np.zeros(self.P + 2 * K, dtype=dtype)
        tested = g.h @ self.h_tests  # (K, 3n): the tests, then the frame weights (1 - z) L_j', z L_j'
        phi[: self.P] = (g.lengths[:, None] * tested[:, :n]).ravel()
        minus_flux = (self.mobility / g.lengths)[:, None] * (g.h**3 * g.p_z)
        force[: self.P] = -(minus_flux @ self.test_z).ravel()
        for k in range(K):
            force[self.P + 2 * k] = p[k, 0] - self._pressure(k, Side.MINUS, t, a[k], g.ends[k, 0], g.ends[k, 1])
            force[self.P + 2 * k + 1] = p[k, -1] - self._pressure(k, Side.PLUS, t, b[k], g.ends[k, 2], g.ends[k, 3])
        return phi, force, tested[:, n:], g

    def balance(self, t: float, y: np.ndarray):
        """``(Phi, G, F)``: every drop's tested masses with their frame terms, the fluxes, and
        the wetting law's pressure at every meniscus (eqs. S17, S18, S26)."""
        phi, force, frame_tested, _ = self._rows(t, y)
        n = self.N + 1
        frame = np.zeros((phi.size, phi.size), dtype=phi.dtype)
        for k in range(self.K):
            rows = slice(k * n, (k + 1) * n)
            frame[rows, self.P + 2 * k] = frame_tested[k, :n]
            frame[rows, self.P + 2 * k + 1] = frame_tested[k, n:]
        return phi, frame, force

    def masses(self, t: float, y: np.ndarray) -> np.ndarray:
        return self._rows(t, y)[0]

    def balance_jacobian(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """dPhi/dy and dF/dy: the pressure columns from the affine map p -> h, the menisci by
        complex step."""
        n, K, P = self.N + 1, self.K, self.P
        h_p, ends_p = self.response(y)
        _, _, _, g = self._rows(t, y)
        size = P + 2 * K
        phi_y, force_y = np.zeros((size, size)), np.zeros((size, size))
        for k in range(K):
            rows = slice(k * n, (k + 1) * n)
            phi_y[rows, :P] = g.lengths[k] * (self.test.T @ h_p[k])
            flux_p = (3.0 * g.h[k] ** 2 * g.p_z[k])[:, None] * h_p[k]
            flux_p[:, k * n : (k + 1) * n] += (g.h[k] ** 3)[:, None] * self.Dq
            force_y[rows, :P] = -(self.mobility / g.lengths[k]) * (self.test_z.T @ flux_p)
        self._pressure_columns(t, y, g, ends_p, force_y)
        for col in range(P, size):
            yc = y.astype(complex)
            yc[col] += 1j * _STEP
            phi_c, force_c, _, _ = self._rows(t, yc)
            phi_y[:, col], force_y[:, col] = phi_c.imag / _STEP, force_c.imag / _STEP
        return phi_y, force_y

    def _pressure_columns(self, t, y, g: TrainGaps, ends_p, force_y) -> None:
        """dF/dp of the meniscus rows, p_end - p_law(h, h_x): the law's slopes by complex step."""
        n, P = self.N + 1, self.P
        _, a, b = self.split(y)
        for k in range(self.K):
            for j, (side, x) in enumerate(((Side.MINUS, a[k]), (Side.PLUS, b[k]))):
                h, h_x = g.ends[k, 2 * j], g.ends[k, 2 * j + 1]
                dh = self._pressure(k, side, t, x, h + 1j * _STEP, h_x).imag / _STEP
                dhx = self._pressure(k, side, t, x, h, h_x + 1j * _STEP).imag / _STEP
                row = -(dh * ends_p[k, 2 * j] + dhx * ends_p[k, 2 * j + 1])
                row[k * n + (0 if j == 0 else n - 1)] += 1.0
                force_y[P + 2 * k + j, :P] = row

    def holding(self, t: float, y: np.ndarray, volume: float):
        """``y`` with each drop's pressure shifted by its own constant so that every drop holds
        its target volume (each drop's volume is an invariant of its own; affine in the shifts at
        fixed menisci, so one solve is exact)."""
        n, K = self.N + 1, self.K
        h_p, _ = self.response(y)
        g = self.gaps(y)
        weights = self.test.sum(axis=1)  # l h @ these: a drop's volume, as its masses' sum
        now = g.lengths * (g.h @ weights)
        unit = np.zeros((K, K))
        for j in range(K):
            shift = np.zeros(K * n)
            shift[j * n : (j + 1) * n] = 1.0
            unit[:, j] = g.lengths * ((h_p @ shift) @ weights)
        y = y.copy()
        y[: self.P] += np.repeat(np.linalg.solve(unit, self.targets - now), n)
        return y, self.masses(t, y)

    # -- what a researcher asks for ------------------------------------------------------

    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        """The train's outermost menisci: the first drop's rear, the last drop's front."""
        return float(y[self.P]), float(y[-1])

    def drop_menisci(self, y: np.ndarray) -> np.ndarray:
        return np.real(y[self.P :]).reshape(self.K, 2).astype(float)

    def drop_speeds(self, t: float, y: np.ndarray) -> np.ndarray:
        """dx/dt = q / h at every meniscus, q = -h^3 p_x / (3 |nu|) (eq. S18)."""
        g = self.gaps(y)
        p, _, _ = self.split(y)
        p_x = (p @ self.cheb.diff_end.T) / g.lengths[:, None]  # (K, 2): at z = 0 and z = 1
        h = g.ends[:, ::2]
        return np.real(-self.mobility * h**2 * p_x)

    def meniscus_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        speeds = self.drop_speeds(t, y)
        return float(speeds[0, 0]), float(speeds[-1, 1])

    def drop_volumes(self, y: np.ndarray) -> np.ndarray:
        g = self.gaps(y)
        return g.lengths * (g.h @ self.wq)

    def volume(self, y: np.ndarray) -> float:
        return float(self.drop_volumes(y).sum())

    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        """h on the strip: each drop's l^4 I4[p] + cubic, the dry cubics between and beyond."""
        x = np.asarray(x, dtype=float)
        flat = x.ravel()
        g = self.gaps(y)
        p, a, b = self.split(y)
        c = g.c
        w = dry_cubic(g.dry[0, :4], a[0], flat)  # before the first drop
        for k in range(self.K):
            on = (flat >= a[k]) & (flat <= b[k])
            z = (flat[on] - a[k]) / g.lengths[k]
            w[on] = g.lengths[k] ** 4 * self.cheb.int4_of_many(p[k : k + 1], z[None, :])[0] + cubic_at(c[k : k + 1], z[None, :])[0]
            after = flat > b[k]
            w[after] = dry_cubic(g.dry[k, 4:], b[k], flat[after])
        return (self.model.geometry.h0(flat) + w).reshape(x.shape)

    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        """The narrowest half-gap: every drop's quadrature points and menisci, every dry cubic
        at its ends and turning points."""
        from bendoframe_plugins.spectral_pressure.narrowest_gap import quadratic_roots

        g = self.gaps(y)
        _, a, b = self.split(y)
        i = np.unravel_index(int(np.argmin(g.h)), g.h.shape)
        candidates = [(float(g.h[i]), float(a[i[0]] + g.lengths[i[0]] * self.zq[i[1]]))]
        candidates += [(float(g.ends[k, 0]), float(a[k])) for k in range(self.K)]
        candidates += [(float(g.ends[k, 2]), float(b[k])) for k in range(self.K)]
        regions = [(g.dry[0, :4], a[0], 0.0, a[0])] + [
            (g.dry[k, 4:], b[k], b[k], a[k + 1] if k + 1 < self.K else 1.0) for k in range(self.K)]
        geometry = self.model.geometry
        for values, x0, lo, hi in regions:
            c0, c1, c2, c3 = (float(v) for v in values)
            xs = [x for x in (lo, hi, *(x0 + d for d in quadratic_roots(c3 / 2.0, c2, c1))) if lo <= x <= hi]
            for x in xs:
                d = x - x0
                w = c0 + d * (c1 + d * (c2 / 2.0 + d * c3 / 6.0))
                candidates.append((float(geometry.h0(np.array([x]))[0] + w), float(x)))
        return min(candidates)
