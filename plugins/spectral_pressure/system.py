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

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from bendoframe_plugins.spectral_pressure.galerkin import galerkin_maps
from bendoframe_plugins.spectral_pressure.hysteresis import PinnedMenisci
from bendoframe_plugins.spectral_pressure.initial_state import flattest_state
from bendoframe_plugins.spectral_pressure.narrowest_gap import narrowest_gap
from bendoframe_plugins.spectral_pressure.support_rows import SupportRows
from scipy.linalg import lapack

from bendoframe.interfaces import MeniscusMode, MeniscusState, PinningLaw, Side
from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.events import Event
from bendoframe.interfaces.model import Model
from bendoframe.toolkit.effect_terms import EffectTerms, dry_side
from bendoframe.toolkit.matching import dry_cubic

_STEP = 1e-30  # complex step: exact to round-off whatever its size
_STEPS = (np.array([1j * _STEP, 0.0]), np.array([0.0, 1j * _STEP]))  # in h, then in h_x (two states)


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


class SpectralPressureSystem(PinnedMenisci, BalanceSystem):
    """State ``y = (p_0 .. p_N, x_-, x_+)``; rows 0..N the tested masses, N + 1 and N + 2
    the pressures at x_- and x_+."""

    complex_step = True  # every map is holomorphic in y

    def __init__(self, model: Model, degree: int) -> None:
        self.model = model
        self.N = N = degree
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
        self._last_gaps: tuple[bytes, float, Gaps] | None = None
        if isinstance(model.wetting, PinningLaw):
            self._y0 = self.start_pinning(self._initial_state)
        else:
            self._y0 = self._initial_state()

    @property
    def y0(self) -> np.ndarray:
        """The flattest state a polynomial pressure allows at t = 0 (:mod:`.initial_state`)."""
        return self._y0

    # -- the strip for given menisci -----------------------------------------------------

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
        c = _solve(system, rhs)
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
        c_p = _solve(system, -l4 * (drop @ self.cheb.int4_end))
        Q = self.zq.size
        cubic_p = self.c_maps @ c_p
        h_p = l4 * self.I4q + cubic_p[:Q]
        ends_p = (cubic_p[Q:] + l4 * self.p_maps[2 * Q : 2 * Q + 4]) * _z_to_x(length)[:, None]
        return Shape(length, h_p, ends_p)

    def _pressure(self, side: Side, t: float, x, h, h_x):
        mode = None if self.modes is None else self.modes[side]
        state = MeniscusState(side=side, x=x, h=h, h_x=h_x, t=t, bendability=self.model.bendability, mode=mode)
        return self.model.wetting.pressure(state)

    def _pressures(self, side: Side, t: np.ndarray, x: np.ndarray, h: np.ndarray, h_x: np.ndarray) -> np.ndarray:
        """:meth:`_pressure` at several states of one meniscus (the law's ``pressures``)."""
        mode = None if self.modes is None else self.modes[side]
        return self.model.wetting.pressures(side, t, x, h, h_x, self.model.bendability, mode)

    @property
    def algebraic(self) -> np.ndarray:
        """The end rows are algebraic (the wetting law's pressure) unless their meniscus is pinned."""
        mask = np.zeros(self.N + 3, dtype=bool)
        mask[self.N + 1] = not self.is_pinned(Side.MINUS)
        mask[self.N + 2] = not self.is_pinned(Side.PLUS)
        return mask

    def holding(self, t: float, y: np.ndarray, volume: float) -> tuple[np.ndarray, np.ndarray] | None:
        """``y`` with its pressures shifted by one constant so that the drop holds ``volume``.

        At fixed menisci h is affine in p (unless a shear jump, which depends on the drop,
        enters the dry cubics: then ``None``, and x_- moves instead), so one shift is exact
        and the new state's gaps are the old ones plus the shift's response, kept for the
        events and the record that ask for them next. The menisci do not move: an event
        located at x_+ = 1 stays there."""
        if self.effects is not None and self.effects.shear:
            return None
        N, Q = self.N, self.zq.size
        g = self.gaps(y, t)
        xm, xp = y[N + 1 :].tolist()
        length, system, drop = self.support(xm, xp)
        shift = self._unit_shift
        h, ends, c = self._deflection(length, system, -length**4 * (drop @ shift[2 * Q + 2 :]), shift)
        delta = (volume - length * (g.h @ self._volume_weights)) / (length * (h @ self._volume_weights))
        y = y.copy()
        y[: N + 1] += delta
        moved = Gaps(length, g.h + delta * h, g.ends + delta * ends, g.c + delta * c, g.p_z + delta * shift[Q : 2 * Q], g.jumps)
        self._last_gaps = (y.tobytes(), t if self.effects is not None else 0.0, moved)
        return y, self.masses(t, y)

    @property
    def volume_coordinate(self) -> int | None:
        """Where :meth:`holding` cannot shift the pressures: x_- takes the volume's round-off
        correction (an event at x_+ = 1 then stays there), x_+ if x_- is pinned; none if both
        are pinned."""
        if self.modes is None:
            return self.N + 1
        free = [i for i, side in ((self.N + 1, Side.MINUS), (self.N + 2, Side.PLUS)) if not self.is_pinned(side)]
        return free[0] if free else None

    # -- the DAE ---------------------------------------------------------------------------

    def _rows(self, t: float, y: np.ndarray):
        N = self.N
        p = y[: N + 1]
        g = self.gaps(y, t)
        h, ends = g.h, g.ends
        phi = np.zeros(N + 3, dtype=h.dtype)
        force = np.zeros(N + 3, dtype=h.dtype)
        tested = h @ self.h_tests  # the L_j and the frame weights (1 - z) L_j', z L_j'
        phi[: N + 1] = g.length * tested[: N + 1]
        minus_flux = (self.mobility / g.length) * (h * h * h * g.p_z)  # -q, at the quadrature points
        if self.effects is not None:
            minus_flux, losses = self._effect_terms(t, y, g, minus_flux)
            force[0], force[N] = -losses[0], -losses[1]  # volume leaving through each meniscus
        force[: N + 1] -= minus_flux @ self.test_z
        # The end rows: the wetting law's pressure (algebraic), or for a pinned meniscus
        # (bendoframe.interfaces.pinnable) its position, held by d x/dt = 0 while its pressure is free;
        # the tested balances then make the flux there vanish (their natural condition).
        for row, side, j, k in ((N + 1, Side.MINUS, 0, 0), (N + 2, Side.PLUS, N, 2)):
            if self.is_pinned(side):
                phi[row] = y[row]
            else:
                force[row] = p[j] - self._pressure(side, t, y[row], ends[k], ends[k + 1])
        return phi, force, h, g.p_z, ends, tested[N + 1 :]

    def _effect_terms(self, t: float, y: np.ndarray, g: Gaps, minus_flux: np.ndarray):
        """-q with the body force, q = -h^3 (p_x - G) / (3 |nu|), and the meniscus losses (e_-, e_+)."""
        effects = self.effects
        state = self.effect_state(t, y, g)
        if effects.body:
            xq = y[self.N + 1] + g.length * self.zq
            minus_flux = minus_flux - self.mobility * g.h**3 * effects.body_force(state, xq)
        losses = effects.losses(state) if effects.loss else (0.0, 0.0)
        return minus_flux, losses

    def effect_state(self, t: float, y: np.ndarray, g: Gaps | None = None):
        """What the effects see (:class:`~bendoframe.interfaces.DropState`)."""
        g = g if g is not None else self.gaps(y, t)
        volume = g.length * (g.h @ self.wq)
        return self.effects.state(t, y[self.N + 1], y[self.N + 2], g.ends[0], g.ends[2], volume)

    def masses(self, t: float, y: np.ndarray) -> np.ndarray:
        """Phi alone: the tested masses, and the position of a pinned meniscus (as in :meth:`balance`)."""
        N = self.N
        g = self.gaps(y, t)
        phi = np.zeros(N + 3, dtype=g.h.dtype)
        phi[: N + 1] = g.length * (g.h @ self.test)
        for row, side in ((N + 1, Side.MINUS), (N + 2, Side.PLUS)):
            if self.is_pinned(side):
                phi[row] = y[row]
        return phi

    def balance(self, t: float, y: np.ndarray):
        """``(Phi, G, F)``: tested masses, the frame terms (columns x_-, x_+) and the fluxes."""
        N = self.N
        phi, force, _, _, _, frame_tested = self._rows(t, y)
        frame = np.zeros((N + 3, N + 3), dtype=phi.dtype)
        frame[: N + 1, N + 1 :] = frame_tested.reshape(2, N + 1).T
        return phi, frame, force

    def balances(self, t: np.ndarray, y: np.ndarray):
        """:meth:`balance` at several states in one vectorised evaluation (the stages of a
        Radau step); with effects, the loop over :meth:`balance`."""
        if self.effects is not None:
            return super().balances(t, y)
        N, Q, K = self.N, self.zq.size, y.shape[0]
        xm, xp = y[:, N + 1], y[:, N + 2]
        length, systems, drops = self.support.many(xm, xp)
        l4 = length**4
        mapped = y[:, : N + 1] @ self.p_maps.T
        rhs = self.support.rhs - l4[:, None] * (drops @ mapped[:, 2 * Q + 2 :, None])[:, :, 0]
        c = np.array([_solve(systems[k], rhs[k]) for k in range(K)])  # gesv: cheaper than a stacked solve for 4 x 4
        h = l4[:, None] * mapped[:, :Q] + c @ self.powers.T
        ends = c @ _CUBIC_ENDS.T
        ends[:, 2:] += l4[:, None] * mapped[:, 2 * Q + 2 : 2 * Q + 4]
        ends[:, 1::2] /= length[:, None]
        if self.parallel:
            h, ends = h + self._h0_value, ends + self._h0_ends
        else:
            at = np.stack([xm, xp], axis=1)
            h = h + np.array([self._h0(xm[k] + length[k] * self.zq) for k in range(K)])
            ends = ends + np.stack([self._h0(at), self._h0(at, 1)], axis=2).reshape(K, 4)
        tested = h @ self.h_tests
        phi = np.zeros((K, N + 3))
        force = np.zeros((K, N + 3))
        phi[:, : N + 1] = length[:, None] * tested[:, : N + 1]
        minus_flux = (self.mobility / length)[:, None] * (h * h * h * mapped[:, Q : 2 * Q])
        force[:, : N + 1] = -(minus_flux @ self.test_z)
        for row, side, j, e in ((N + 1, Side.MINUS, 0, 0), (N + 2, Side.PLUS, N, 2)):
            if self.is_pinned(side):
                phi[:, row] = y[:, row]
            else:
                force[:, row] = y[:, j] - self._pressures(side, t, y[:, row], ends[:, e], ends[:, e + 1])
        frame = np.zeros((K, N + 3, N + 3))
        frame[:, : N + 1, N + 1 :] = tested[:, N + 1 :].reshape(K, 2, N + 1).transpose(0, 2, 1)
        return phi, frame, force

    def balance_jacobian(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """d Phi/dy and dF/dy: pressure columns from the affine map, menisci by complex step."""
        N = self.N
        s = self.shape(float(y[N + 1]), float(y[N + 2]))
        _, _, h, p_z, ends, _ = self._rows(t, y)
        phi_y = np.zeros((N + 3, N + 3))
        force_y = np.zeros((N + 3, N + 3))
        phi_y[: N + 1, : N + 1] = s.length * (self.test.T @ s.h_p)
        flux_p = (3.0 * h**2 * p_z)[:, None] * s.h_p + (h**3)[:, None] * self.Dq
        force_y[: N + 1, : N + 1] = -(self.mobility / s.length) * (self.test_z.T @ flux_p)
        for row, pressure_row in self.pressure_rows(t, y, s, ends).items():
            force_y[row, : N + 1] = pressure_row
        for col in (N + 1, N + 2):
            yc = y.astype(complex)
            yc[col] += 1j * _STEP
            phi_c, force_c, _, _, _, _ = self._rows(t, yc)
            phi_y[:, col] = phi_c.imag / _STEP
            force_y[:, col] = force_c.imag / _STEP
        return phi_y, force_y

    def pressure_rows(self, t: float, y: np.ndarray, s: Shape, ends: np.ndarray) -> dict[int, np.ndarray]:
        """dF/dp of each free meniscus's row, p_end - p_law(h, h_x) (the wetting law's slopes
        by complex step, the gaps' response to p from the shape ``s``); ``ends`` is (h, h_x)
        at x_- and x_+ in the state ``y``."""
        N = self.N
        rows = {}
        for row, side, k in ((N + 1, Side.MINUS, 0), (N + 2, Side.PLUS, 2)):
            if self.is_pinned(side):  # Phi = x, F = 0
                continue
            x = float(y[row])
            dh, dhx = self._pressures(side, np.array([t, t]), np.array([x, x]), ends[k] + _STEPS[0],
                                      ends[k + 1] + _STEPS[1]).imag / _STEP
            rows[row] = -(dh * s.ends_p[k] + dhx * s.ends_p[k + 1])
            rows[row][0 if side is Side.MINUS else N] += 1.0
        return rows

    def _initial_state(self) -> np.ndarray:
        return flattest_state(self)

    # -- what a researcher asks for -----------------------------------------------------

    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        return float(y[self.N + 1]), float(y[self.N + 2])

    def meniscus_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        """dx/dt = q / h at each meniscus, q = -h^3 (p_x - G) / (3 |nu|) (eq. S18), less the
        volume a loss removes there (h dx_-/dt = q + e_-, h dx_+/dt = q - e_+)."""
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
        speeds = (float((q[0] + losses[0]) / h[0]), float((q[1] - losses[1]) / h[1]))
        return tuple(0.0 if self.is_pinned(side) else v for side, v in zip(Side, speeds))

    def volume(self, y: np.ndarray) -> float:
        g = self.gaps(y)
        return float(g.length * (g.h @ self.wq))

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
        on_drop = length**4 * self.cheb.int4_of_many(states[:, : N + 1], z) + _cubic_at(cubic, z)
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


#: (w, w_z) at z = 0 and z = 1 of the cubic c0 + c1 z + c2 z^2 + c3 z^3, from (c0 .. c3).
_CUBIC_ENDS = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0], [0.0, 1.0, 2.0, 3.0]])


def _cubic_at(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Row k of ``c`` (c0 .. c3) as c0 + c1 z + c2 z^2 + c3 z^3 at row k of ``z``: the drop's cubic."""
    c0, c1, c2, c3 = (c[:, j : j + 1] for j in range(4))
    return c0 + z * (c1 + z * (c2 + z * c3))


def _z_to_x(length):
    """(h, h_z) at x_- and at x_+ -> (h, h_x): the slopes divided by the drop length."""
    return np.array([1.0, 1.0 / length, 1.0, 1.0 / length])


def _solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """matrix^-1 rhs by LAPACK's gesv directly (numpy's solve costs five times more for 4 x 4)."""
    gesv = lapack.dgesv if matrix.dtype == float and rhs.dtype == float else lapack.zgesv
    _, _, x, info = gesv(matrix, rhs)
    if info != 0:
        raise np.linalg.LinAlgError(f"the support's 4 x 4 system is singular (gesv info {info})")
    return x
