"""The spectral-pressure scheme's balances: each Lagrange polynomial L_j of the nodes tests the
mass balance (eq. S26 in Galerkin form, the kinematic conditions eq. S18 its natural boundary
conditions), and the wetting law's pressure at each free meniscus (eq. S17) closes the end rows.

:class:`GalerkinBalances` is a part of
:class:`~bendoframe_plugins.spectral_pressure.system.SpectralPressureSystem`: it reads the
system's test functions (``test``, ``test_z``, ``h_tests``), its strip (:class:`.strip.StripMaps`),
mobility, effects and meniscus modes.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
from bendoframe_plugins.spectral_pressure.strip import CUBIC_ENDS, Gaps, Shape, solve_4x4

from bendoframe.interfaces import MeniscusState, PluginReturnError, Side

_STEP = 1e-30  # complex step: exact to round-off whatever its size
_STEPS = (np.array([1j * _STEP, 0.0]), np.array([0.0, 1j * _STEP]))  # in h, then in h_x (two states)


class GalerkinBalances:
    """``(Phi, G, F)`` of the tested mass balances and the meniscus rows, their Jacobian, the
    stages of a Radau step at once, and the volume put back by a uniform pressure shift."""

    def _pressure(self, side: Side, t: float, x, h, h_x):
        mode = None if self.modes is None else self.modes[side]
        state = MeniscusState(side=side, x=x, h=h, h_x=h_x, t=t, bendability=self.model.bendability, mode=mode)
        return self._finite(self.model.wetting.pressure(state), side, t, x, h, h_x)

    def _pressures(self, side: Side, t: np.ndarray, x: np.ndarray, h: np.ndarray, h_x: np.ndarray) -> np.ndarray:
        """:meth:`_pressure` at several states of one meniscus (the law's ``pressures``)."""
        mode = None if self.modes is None else self.modes[side]
        return self._finite(self.model.wetting.pressures(side, t, x, h, h_x, self.model.bendability, mode),
                            side, t, x, h, h_x)

    def _finite(self, pressure, side: Side, t, x, h, h_x):
        """The law's ``pressure``, checked: not a number is the law's bug, a non-finite one its
        numerical failure at this state (a FloatingPointError: the run ends ``failed``)."""
        # the common cases first, at the cost of a comparison (this runs at every evaluation)
        if isinstance(pressure, float):
            if math.isfinite(pressure):
                return pressure
        elif isinstance(pressure, complex):  # a complex step through the law
            if cmath.isfinite(pressure):
                return pressure
        elif isinstance(pressure, np.ndarray) and pressure.dtype.kind in "fc" and np.isfinite(pressure).all():
            return pressure
        law = self.model.wetting
        try:
            finite = bool(np.all(np.isfinite(pressure)))
        except TypeError:  # a string, None, an object: isfinite takes numbers only
            raise PluginReturnError(law, f"wetting law {law.name!r} returned {pressure!r} "
                                         f"({type(pressure).__name__}), not a pressure") from None
        if not finite:
            raise FloatingPointError(
                f"wetting law {law.name!r} gave the pressure {pressure} at the {side.value} meniscus "
                f"(t = {np.real(t)}, x = {np.real(x)}, h = {np.real(h)}, h_x = {np.real(h_x)})")
        return pressure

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
        c = np.array([solve_4x4(systems[k], rhs[k]) for k in range(K)])  # gesv: cheaper than a stacked solve for 4 x 4
        h = l4[:, None] * mapped[:, :Q] + c @ self.powers.T
        ends = c @ CUBIC_ENDS.T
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
