"""The spectral-pressure scheme's evaluations for many cases of one layout in one pass.

A batch of runs advanced in lockstep (B cases, a leading case axis) calls the ``cases_*``
methods of :class:`~bendoframe.interfaces.balance.BalanceSystem` and
:class:`~bendoframe.interfaces.resolution.Resolvable` on its first case. Cases of one layout
(:meth:`CaseAxis.batch_layout`: the same degree and support, the same kinds of geometry,
wetting law and effects, any of their parameters, any nu and any drop) share every fixed map,
so each evaluation here is one vectorised pass over all their rows (:mod:`.case_rows`,
:mod:`.case_gaps`); a case with pinning menisci, or with an effect that is not ``batched``,
has no layout, and its methods are the base class's loops over the single-case ones.
"""

from __future__ import annotations

import functools
from collections.abc import Hashable, Sequence

import numpy as np
from bendoframe_plugins.spectral_pressure.case_gaps import row_min_gaps
from bendoframe_plugins.spectral_pressure.case_rows import (
    RowStrips,
    frames,
    row_balances,
    row_jacobians,
    row_speeds,
    row_strips,
)
from bendoframe_plugins.spectral_pressure.resolution import (
    DECAY_CAP,
    ESTIMATED_FROM,
    PLATEAU,
    STEP_DOWN,
    carry_map,
)
from bendoframe_plugins.spectral_pressure.row_plugins import RowCases


class CaseAxis:
    """Mixed into :class:`~bendoframe_plugins.spectral_pressure.system.SpectralPressureSystem`:
    the ``cases_*`` evaluations, vectorised over the cases where they share a layout."""

    def _shared(self) -> bool:
        """True where the rows of several cases can go through one evaluation: no meniscus
        modes (a pinning law's state is per case), and effects only if each declares
        ``batched``."""
        return self.modes is None and all(type(e).batched for e in self.model.effects)

    def batch_layout(self) -> Hashable | None:
        """``(class, degree, support, geometry's class, its constant gap if parallel, wetting
        law's class, effects' classes)``: what the cases evaluated together share, the support
        with its parameters (they fix the maps), the geometry, law and effects without theirs
        (each row evaluates its own case's: :class:`.row_plugins.RowCases`); ``None`` with a
        pinning law, an effect the rows do not carry (:meth:`_shared`), or a law whose
        ``pressures`` takes one nu for all rows (not ``batched``)."""
        model = self.model
        if not self._shared() or not type(model.wetting).batched:
            return None
        flat = self._h0_value if self.parallel else None  # the rows' gap where it is one number
        return (type(self), self.N, repr(model.support), type(model.geometry), flat, type(model.wetting),
                tuple(type(e) for e in model.effects))

    @functools.cached_property
    def plugin_key(self) -> tuple:
        """The geometry, wetting law and effects with their parameters: cases with equal keys
        evaluate as one group of rows (:class:`.row_plugins.RowCases`; a repr costs microseconds,
        and a batch asks for every case's at every evaluation)."""
        model = self.model
        return repr(model.geometry), repr(model.wetting), tuple(repr(e) for e in model.effects)

    def _strips(self, systems: Sequence, y: np.ndarray, t=None) -> RowStrips:
        """The strip of each case's state (:func:`.case_rows.row_strips`), its shear jumps at
        ``t`` (at t = 0 where the single case's ``gaps(y)`` does not say)."""
        t = np.zeros(y.shape[0]) if t is None else np.asarray(t, dtype=float)
        return row_strips(self, y, t, RowCases.of(systems))

    def cases_balances(self, systems: Sequence, t: np.ndarray, y: np.ndarray):
        """``(Phi, G, F)`` of every case's states ``y[b, k]`` at ``t[b, k]`` (eq. S26 tested,
        eq. S17 at the menisci), as ``systems[b].balances``: one pass over the B * K rows."""
        if not self._shared():
            return super().cases_balances(systems, t, y)
        B, K, n = y.shape
        phi, force, _, tested = row_balances(self, RowCases.of(systems, K), np.asarray(t, dtype=float).reshape(B * K),
                                             y.reshape(B * K, n))
        return phi.reshape(B, K, n), frames(self, tested).reshape(B, K, n, n), force.reshape(B, K, n)

    def cases_jacobians(self, systems: Sequence, t: np.ndarray, y: np.ndarray):
        """``(dPhi/dy, dF/dy)`` of each case, as ``systems[b].balance_jacobian``."""
        if not self._shared():
            return super().cases_jacobians(systems, t, y)
        return row_jacobians(self, RowCases.of(systems), np.asarray(t, dtype=float), y)

    def cases_masses(self, systems: Sequence, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Phi of each case: the tested masses (and zeros in the wetting law's rows)."""
        if not self._shared():
            return super().cases_masses(systems, t, y)
        g = self._strips(systems, y, t)
        phi = np.zeros(y.shape, dtype=g.h.dtype)
        phi[:, : self.N + 1] = g.length[:, None] * (g.h @ self.test)
        return phi

    def cases_holding(self, systems: Sequence, t: np.ndarray, y: np.ndarray, volume: np.ndarray):
        """Each case's pressures shifted by one constant so that its drop holds ``volume[b]``
        (exact: h is affine in p at fixed menisci), and its masses there, as ``systems[b].holding``;
        ``None`` with a shear jump, as there."""
        if not self._shared():
            return super().cases_holding(systems, t, y, volume)
        if self.effects is not None and self.effects.shear:
            return None
        N, Q, B = self.N, self.zq.size, y.shape[0]
        g = self._strips(systems, y, t)
        length, matrices, drops = self.support.for_rows(y[:, N + 1], y[:, N + 2])
        shift = self._unit_shift
        l4 = length**4
        c = np.linalg.solve(matrices, (-l4[:, None] * (drops @ shift[2 * Q + 2 :]))[:, :, None])[:, :, 0]
        h_shift = l4[:, None] * shift[:Q] + c @ self.powers.T  # how h responds to p -> p + 1
        weights = self._volume_weights
        delta = (np.asarray(volume, dtype=float) - length * (g.h @ weights)) / (length * (h_shift @ weights))
        held = y.copy()
        held[:, : N + 1] += delta[:, None]
        phi = np.zeros((B, N + 3))
        phi[:, : N + 1] = length[:, None] * ((g.h + delta[:, None] * h_shift) @ self.test)
        return held, phi

    def cases_min_gaps(self, systems: Sequence, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The narrowest half-gap of each case and where it is (:mod:`.case_gaps`)."""
        if not self._shared():
            return super().cases_min_gaps(systems, y)
        y, cases = np.asarray(y, dtype=float), RowCases.of(systems)
        return row_min_gaps(self, y, row_strips(self, y, np.zeros(y.shape[0]), cases), cases)

    def cases_speeds(self, systems: Sequence, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(dx_-/dt, dx_+/dt) of each case (eq. S18), (B, 2)."""
        if not self._shared():
            return super().cases_speeds(systems, t, y)
        return row_speeds(self, RowCases.of(systems), np.asarray(y, dtype=float), None, np.asarray(t, dtype=float))

    def cases_volumes(self, systems: Sequence, y: np.ndarray) -> np.ndarray:
        """The drop volume of each case, l int h dz by the quadrature."""
        if not self._shared():
            return super().cases_volumes(systems, y)
        g = self._strips(systems, np.asarray(y, dtype=float))
        return g.length * (g.h @ self.wq)

    def cases_spatial_errors(self, systems: Sequence, t: np.ndarray, y: np.ndarray):
        """:meth:`.resolution.ChangesDegree.spatial_error` of each case in one pass: the
        plateau test on the pressure's Chebyshev coefficients, else the rates and narrowest
        gap against the companion degree N - 4, scaled by q / (1 - q) (q capped)."""
        if not self._shared():
            return super().cases_spatial_errors(systems, t, y)
        N, B = self.N, y.shape[0]
        y = np.asarray(y, dtype=float)
        if N < ESTIMATED_FROM:
            nan = np.full(B, np.nan)
            return nan, nan.copy(), nan.copy(), np.zeros(B, dtype=bool)
        a = np.abs(y[:, : N + 1] @ self.cheb._coeffs.T)
        envelope = np.maximum.accumulate(a[:, ::-1], axis=1)[:, ::-1]  # the largest coefficient from k on
        plateau = envelope[:, N] <= PLATEAU * envelope[:, 0]
        below = np.where(plateau, 1.0, envelope[:, N - STEP_DOWN])  # a plateau's is not used (and may vanish)
        q = np.minimum(DECAY_CAP, envelope[:, N] / below)
        factor = q / (1.0 - q)
        lower = self._companion(N - STEP_DOWN)
        y_low = np.concatenate([y[:, : N + 1] @ carry_map(N, lower.N).T, y[:, N + 1 :]], axis=1)
        cases, t = RowCases.of(systems), np.asarray(t, dtype=float)
        here_strips, there_strips = row_strips(self, y, t, cases), row_strips(lower, y_low, t, cases)
        here = row_speeds(self, cases, y, here_strips, t)
        there = row_speeds(lower, cases, y_low, there_strips, t)
        speed = np.maximum(np.abs(here).max(axis=1), np.finfo(float).tiny)
        if self.effects is not None and self.effects.shear:  # the gaps as ``min_gap(y)`` sees them: at t = 0
            here_strips, there_strips = row_strips(self, y, np.zeros(B), cases), row_strips(lower, y_low, np.zeros(B), cases)
        gap, gap_low = row_min_gaps(self, y, here_strips, cases)[0], row_min_gaps(lower, y_low, there_strips, cases)[0]
        rates = np.where(plateau, 0.0, factor * np.abs(here - there).max(axis=1) / speed)
        gaps = np.where(plateau, 0.0, factor * np.abs(gap - gap_low) / np.abs(gap))
        decay = np.where(plateau, PLATEAU ** (1.0 / N), q ** (1.0 / STEP_DOWN))
        return rates, gaps, decay, np.ones(B, dtype=bool)
