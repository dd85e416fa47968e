"""A train of drops in the pressure scheme: each drop the single-drop scheme's Galerkin balances,
all of them on one strip (:mod:`.strip`).

State ``y = (p_1, ..., p_K, a_1, b_1, ..., a_K, b_K)``: each drop's pressure at the N + 1
Gauss-Lobatto points of its own mapped interval (one degree N for the train), then the menisci
in order along the strip. Rows: each drop's N + 1 tested masses (differential; their sum is its
volume, an invariant of its own), then the wetting law's pressure at every meniscus
(algebraic), in the menisci's order. The drops interact only through the strip: each one's
gap depends on every pressure through the cubics' coefficients (:mod:`.balances` has the rows
and their Jacobian).

Every drop is computed at once: the strip of several states (a Radau step's stages, a
Jacobian's complex steps) is one stack of linear systems, each drop's gaps and fluxes one
array operation over the drops, so a train costs a few times one drop, not K times its Python.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from bendoframe_plugins.spectral_pressure.galerkin import galerkin_maps
from bendoframe_plugins.spectral_pressure.narrowest_gap import quadratic_roots
from bendoframe_plugins.spectral_pressure.strip import cubic_at
from bendoframe_plugins.spectral_pressure.train.balances import TrainBalances
from bendoframe_plugins.spectral_pressure.train.moves import TrainMoves
from bendoframe_plugins.spectral_pressure.train.strip import StripBuilder, TrainStrip

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.model import Model
from bendoframe.toolkit.effect_terms import EffectTerms
from bendoframe.toolkit.matching import dry_cubic


class TrainGaps(NamedTuple):
    """The strip in S states, per drop (a leading axis of S): lengths, h at the quadrature
    points, (h, h_x) at a_k and at b_k, p_z at the quadrature points, (w, w', w'', w''') where
    the dry cubics start, at a_k and at b_k, and the cubic on the drop; and the strip's systems."""

    lengths: np.ndarray
    h: np.ndarray
    ends: np.ndarray
    p_z: np.ndarray
    dry: np.ndarray
    c: np.ndarray
    strip: TrainStrip


class SpectralTrainSystem(TrainMoves, TrainBalances, BalanceSystem):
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
        self._last_gap: tuple[bytes, tuple[float, float]] | None = None
        self.strips = StripBuilder(model.conditions, K)
        self.parallel = model.geometry.is_parallel()
        self._h0_value = float(model.geometry.h0(np.array([0.5]))[0])
        self._h0_ends = np.array([self._h0_value, 0.0, self._h0_value, 0.0])

    def batch_layout(self):
        """Trains of as many drops at one degree, on one support, geometry and wetting law,
        share a layout (their evaluations are the per-case loop of :class:`BalanceSystem`)."""
        if EffectTerms.of(self.model) is not None:
            return None
        m = self.model
        return (type(self), self.N, self.K, repr(m.support), repr(m.geometry), repr(m.wetting))

    @property
    def y0(self) -> np.ndarray:
        """The state the train starts from (the flattest one at t = 0, :mod:`.initial_state`)."""
        return self._y0

    # -- the strip -----------------------------------------------------------------------

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(pressures (..., K, N + 1), a (..., K), b (..., K)) of a state or a stack of them."""
        p = y[..., : self.P].reshape(y.shape[:-1] + (self.K, self.N + 1))
        return p, y[..., self.P :: 2], y[..., self.P + 1 :: 2]

    def gaps(self, y: np.ndarray) -> TrainGaps:
        """The strip in the state ``y``, without the stack's axis (the last real state's is kept:
        the integrator, the events and the record ask for the same state)."""
        if y.dtype == float and self._last is not None and self._last[0] == y.tobytes():
            return self._last[1]
        g = self.gaps_of(y[None, :])
        out = TrainGaps(*(field[0] for field in g[:-1]), g.strip)
        if y.dtype == float:
            self.keep(y, out)
        return out

    def keep(self, y: np.ndarray, g: TrainGaps) -> None:
        """Keep ``g`` as the strip of the real state ``y``."""
        self._last = (y.tobytes(), g)

    @staticmethod
    def stacked(g: TrainGaps) -> TrainGaps:
        """One state's strip as a stack of one."""
        return TrainGaps(*(field[None] for field in g[:-1]), g.strip)

    def gaps_of(self, Y: np.ndarray) -> TrainGaps:
        """The strip in each state of the stack ``Y`` (S, P + 2K), real or complex."""
        p, a, b = self.split(Y)
        Q = self.zq.size
        strip = self.strips(Y[:, self.P :])
        mapped = p @ self.p_maps.T  # (S, K, 2Q + 6): I4 and p_z at z_q, then (0, 0, I4 .. I4_zzz at 1)
        starts, fronts = strip.values(mapped[..., 2 * Q + 2 :])
        c = starts * strip.to_cubic
        lengths = strip.lengths
        h = (lengths**4)[..., None] * mapped[..., :Q] + c @ self.powers.T
        ends = np.concatenate([starts[..., :2], fronts[..., :2]], axis=-1)
        if self.parallel:
            h, ends = h + self._h0_value, ends + self._h0_ends
        else:
            geometry = self.model.geometry
            h = h + geometry.h0(a[..., None] + lengths[..., None] * self.zq)
            ends = ends + np.stack([geometry.h0(a), geometry.h0(a, 1), geometry.h0(b), geometry.h0(b, 1)], axis=-1)
        return TrainGaps(lengths, h, ends, mapped[..., Q : 2 * Q], np.concatenate([starts, fronts], axis=-1), c, strip)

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
        x = np.asarray(x, dtype=float)
        return self.profiles(np.asarray(y)[None, :], x.ravel())[0].reshape(x.shape)

    def profiles(self, states: np.ndarray, x: np.ndarray) -> np.ndarray:
        """h = h0 + w on the strip for each state: each drop's l^4 I4[p] + cubic on
        a_k <= x <= b_k, the dry cubics (eq. S16) before the first drop and after each; all
        states and drops in one pass."""
        states, x = np.asarray(states, dtype=float), np.asarray(x, dtype=float).ravel()
        if states.shape[0] == 0:
            return np.empty((0, x.size))
        S, K, n = states.shape[0], self.K, self.N + 1
        g = self.gaps_of(states)
        p, a, b = self.split(states)
        a_, b_, lengths = a[..., None], b[..., None], g.lengths[..., None]  # (S, K, 1) against x
        z = np.clip((x - a_) / lengths, 0.0, 1.0)  # beyond a drop: its ends, then discarded
        on_drop = (lengths**4 * self.cheb.int4_of_many(p.reshape(S * K, n), z.reshape(S * K, -1)).reshape(z.shape)
                   + cubic_at(g.c.reshape(S * K, 4), z.reshape(S * K, -1)).reshape(z.shape))
        after = dry_cubic(g.dry[:, :, None, 4:], b_, x)  # (S, K, X): the dry cubic after drop k
        before = dry_cubic(g.dry[:, 0, None, :4], a[:, :1], x)  # (S, X)
        started, ended = np.sum(x >= a_, axis=1), np.sum(x > b_, axis=1)  # drops begun and ended at x
        on = started > ended  # on drop started - 1; else past drop ended - 1, or before the first
        w = np.where(on, np.take_along_axis(on_drop, np.maximum(started - 1, 0)[:, None], axis=1)[:, 0],
                     np.where(ended == 0, before,
                              np.take_along_axis(after, np.maximum(ended - 1, 0)[:, None], axis=1)[:, 0]))
        return self.model.geometry.h0(x) + w

    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        """The narrowest half-gap: every drop's quadrature points and menisci, every dry cubic
        at its ends and turning points. Kept for the last state: the events and the record ask
        for it twice a step."""
        key = np.asarray(y, dtype=float).tobytes()
        if self._last_gap is None or self._last_gap[0] != key:
            self._last_gap = (key, self._narrowest(y))
        return self._last_gap[1]

    def _narrowest(self, y: np.ndarray) -> tuple[float, float]:
        g = self.gaps(y)
        _, a, b = self.split(y)
        i = np.unravel_index(int(np.argmin(g.h)), g.h.shape)
        candidates = [(float(g.h[i]), float(a[i[0]] + g.lengths[i[0]] * self.zq[i[1]]))]
        candidates += [(float(h), float(x)) for h, x in zip(g.ends[:, 0], a)]
        candidates += [(float(h), float(x)) for h, x in zip(g.ends[:, 2], b)]
        regions = [(g.dry[0, :4], a[0], 0.0, a[0])] + [
            (g.dry[k, 4:], b[k], b[k], a[k + 1] if k + 1 < self.K else 1.0) for k in range(self.K)]
        xs, ws = [], []
        for values, x0, lo, hi in regions:
            c0, c1, c2, c3 = values.tolist()
            for x in (lo, hi, *(x0 + d for d in quadratic_roots(c3 / 2.0, c2, c1))):
                if lo <= x <= hi:
                    d = x - x0
                    xs.append(float(x))
                    ws.append(c0 + d * (c1 + d * (c2 / 2.0 + d * c3 / 6.0)))
        h = self.model.geometry.h0(np.array(xs)) + np.array(ws)
        candidates += list(zip(h.tolist(), xs))
        return min(candidates)
