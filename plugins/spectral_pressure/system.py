"""The drop written in its pressure: a conservative Chebyshev-Galerkin scheme.

The unknowns are the pressure p = w_xxxx at the N + 1 Gauss-Lobatto points of the mapped
drop z = (x - x_-) / l, l = x_+ - x_-, and the menisci x_-, x_+. The deflection is then an
exact integral of the unknowns,

    w = l^4 I4[p](z) + c0 + c1 z + c2 z^2 + c3 z^3,

its four constants fixed by the support's conditions transported to the menisci
(:mod:`bendoframe.toolkit.matching`, eq. S16), and the flux q = -h^3 p_x / (3 |nu|) (eq. S13) is a
first derivative of the unknowns. (In the finite-volume scheme the same flux is a fifth
difference of the state, which limits that scheme for short drops: docs/model.md.)

Each Lagrange polynomial L_j of the nodes tests the mass balance; the kinematic conditions
(eq. S18) are its natural boundary conditions, the flux relative to a meniscus vanishing:

    d/dt (l int L_j h dz) + int L_j' v h dz = -int L_j' h^3 p_z / (3 |nu| l) dz,

with v = (1 - z) dx_-/dt + z dx_+/dt the speed of the mapped frame. The L_j sum to one and
their derivatives to zero, so the drop volume, the sum of the tested masses, is an invariant
of the semi-discrete system and of the BDF formulas that advance it
(:mod:`bendoframe.solver.balance_bdf`). The pressure at each meniscus is the wetting law's (eq. S17),
an algebraic equation: the system is an index-1 DAE. Gauss-Legendre quadrature with
(5N + 12) / 2 points integrates every term exactly in a parallel channel.

The initial state is the flattest one a polynomial pressure allows (:mod:`.initial_state`);
effects add their terms where the finite-volume scheme adds them (body force in the flux,
losses as boundary terms, shear jumps in the dry cubics' conditions); a pinned meniscus
holds its position while its pressure is free (:mod:`.hysteresis`).
"""

from __future__ import annotations

import numpy as np
from bendoframe_plugins.spectral_pressure.balances import GalerkinBalances
from bendoframe_plugins.spectral_pressure.cases import CaseAxis
from bendoframe_plugins.spectral_pressure.galerkin import galerkin_maps
from bendoframe_plugins.spectral_pressure.hysteresis import PinnedMenisci
from bendoframe_plugins.spectral_pressure.initial_state import flattest_state
from bendoframe_plugins.spectral_pressure.narrowest_gap import narrowest_gap
from bendoframe_plugins.spectral_pressure.resolution import CarriedState, ChangesDegree
from bendoframe_plugins.spectral_pressure.strip import Gaps, StripMaps, cubic_at
from bendoframe_plugins.spectral_pressure.support_rows import SupportRows

from bendoframe.interfaces import MeniscusMode, PinningLaw, Side
from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.events import Event
from bendoframe.interfaces.model import Model
from bendoframe.toolkit.effect_terms import EffectTerms
from bendoframe.toolkit.matching import dry_cubic


class SpectralPressureSystem(CaseAxis, StripMaps, GalerkinBalances, PinnedMenisci, ChangesDegree, BalanceSystem):
    """State ``y = (p_0 .. p_N, x_-, x_+)``; rows 0..N the tested masses, N + 1 and N + 2
    the pressures at x_- and x_+."""

    complex_step = True  # every map is holomorphic in y

    def __init__(self, model: Model, degree: int, state: CarriedState | None = None) -> None:
        self.model = model
        self.N = N = degree
        self.resolution = degree
        maps = galerkin_maps(N)
        self.cheb, self.zq, self.wq = maps.cheb, maps.z, maps.w
        self.Dq, self.I4q = maps.D, maps.I4
        self.test, self.test_z, self.h_tests = maps.test, maps.test_z, maps.h_tests
        self.p_maps, self.c_maps = maps.p_maps, maps.c_maps
        self.powers = maps.c_maps[: self.zq.size]  # the cubic's coefficients -> its values at z_q
        nu = model.bendability
        self.mobility = 0.0 if nu == 0.0 else 1.0 / (3.0 * abs(nu))
        self.parallel = model.geometry.is_parallel()
        self._h0_value = float(model.geometry.h0(np.array([0.5]))[0])
        self._h0_ends = np.array([self._h0_value, 0.0, self._h0_value, 0.0])
        self.support = SupportRows(model.conditions)
        self.menisci_index = self.measured = (N + 1, N + 2)
        # Effects: None for the paper's model, which then runs none of their code.
        self.effects = EffectTerms.of(model)
        self.conserves_volume = not (self.effects is not None and self.effects.loss)
        self.volume_rows = np.arange(N + 1)  # the tested masses: the L_j sum to one
        self._volume_weights = self.test.sum(axis=1)  # V = l h @ these: the masses' sum, as the integrator takes it
        self._unit_shift = self.p_maps.sum(axis=1)  # what p -> p + 1 adds to each map
        # Contact-angle hysteresis: None unless the wetting law pins.
        self.modes: dict[Side, MeniscusMode] | None = None
        self._last_gap: tuple[bytes, tuple[float, float]] | None = None
        self._last_speeds: tuple[tuple[float, bytes], tuple[float, float]] | None = None
        self._last_gaps: tuple[bytes, float, Gaps] | None = None
        if state is not None:  # the run goes on at this degree (:mod:`.resolution`)
            self._y0, self.modes, self.initial_modes = state.y, state.modes, state.initial_modes
        elif isinstance(model.wetting, PinningLaw):
            self._y0 = self.start_pinning(self._initial_state)
        else:
            self._y0 = self._initial_state()

    @property
    def y0(self) -> np.ndarray:
        """The flattest state a polynomial pressure allows at t = 0 (:mod:`.initial_state`)."""
        return self._y0

    def _initial_state(self) -> np.ndarray:
        return flattest_state(self)

    # -- what a researcher asks for -----------------------------------------------------

    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        return float(y[self.N + 1]), float(y[self.N + 2])

    def meniscus_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        """dx/dt = q / h at each meniscus, q = -h^3 (p_x - G) / (3 |nu|) (eq. S18), less the
        volume a loss removes there (h dx_-/dt = q + e_-, h dx_+/dt = q - e_+); zero where
        pinned. The last state's are kept: the error estimate and the record ask for the same."""
        if y.dtype != float:
            speeds = self._free_speeds(t, y)
        else:
            key = (t if self.effects is not None else 0.0, y.tobytes())
            if self._last_speeds is None or self._last_speeds[0] != key:
                self._last_speeds = (key, self._free_speeds(t, y))
            speeds = self._last_speeds[1]
        return tuple(0.0 if self.is_pinned(side) else v for side, v in zip(Side, speeds))

    def _free_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        g = self.gaps(y, t)
        ends = g.ends.tolist()  # Python scalars for the arithmetic of two numbers
        h = (ends[0], ends[2])
        p_x = (self.cheb.diff_end @ y[: self.N + 1] / g.length).tolist()
        q = [-self.mobility * hk**3 * pk for hk, pk in zip(h, p_x)]
        losses = (0.0, 0.0)
        if self.effects is not None:
            state = self.effect_state(t, y, g)
            if self.effects.body:
                body = np.asarray(self.effects.body_force(state, y[self.N + 1 :])).tolist()
                q = [qk + self.mobility * hk**3 * bk for qk, hk, bk in zip(q, h, body)]
            if self.effects.loss:
                losses = self.effects.losses(state)
        return float((q[0] + losses[0]) / h[0]), float((q[1] - losses[1]) / h[1])

    def volume(self, y: np.ndarray) -> float:
        g = self.gaps(y)
        return float(g.length * (g.h @ self.wq))

    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return self.profiles(np.asarray(y)[None, :], x.ravel())[0].reshape(x.shape)

    def profiles(self, states: np.ndarray, x: np.ndarray) -> np.ndarray:
        """h = h0 + w on the strip for each state: l^4 I4[p] + the cubic on the drop, the dry
        cubics (eq. S16) beyond it; all states in one pass."""
        N = self.N
        states, x = np.asarray(states, dtype=float), np.asarray(x, dtype=float)
        if states.shape[0] == 0:
            return np.empty((0, x.size))
        strips = [self.gaps(y) for y in states]
        dry = np.array([np.concatenate(self._dry_values(y, g)) for y, g in zip(states, strips)])  # (K, 8)
        length = np.array([g.length for g in strips])[:, None]
        cubic = np.array([g.c for g in strips])
        xm, xp = states[:, N + 1 : N + 2], states[:, N + 2 : N + 3]
        z = np.clip((x - xm) / length, 0.0, 1.0)  # beyond the drop: its ends, then discarded
        on_drop = length**4 * self.cheb.int4_of_many(states[:, : N + 1], z) + cubic_at(cubic, z)
        left, right = dry_cubic(dry[:, None, :4], xm, x), dry_cubic(dry[:, None, 4:], xp, x)
        return self.model.geometry.h0(x) + np.where(x < xm, left, np.where(x > xp, right, on_drop))

    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        """The narrowest gap (:mod:`.narrowest_gap`). Cached: the integrator asks twice per step."""
        key = np.asarray(y, dtype=float).tobytes()  # cheaper than comparing arrays
        if self._last_gap is None or self._last_gap[0] != key:
            self._last_gap = (key, narrowest_gap(self, y))
        return self._last_gap[1]

    def extra_events(self) -> list[Event]:
        """The effects' terminal events (evaporated, ...), and ``pinned`` for a trapped drop."""
        events = []
        if self.effects is not None:
            events += [Event(ev.status, lambda t, y, ev=ev: float(np.real(ev.g(self.effect_state(t, y)))))
                       for ev in self.effects.events]
        return events + super().extra_events()
