"""The supplement's finite-volume scheme on the mapped drop (section "Numerical solution").

The drop x_- < x < x_+ is mapped to 0 < z < 1, z = (x - x_-) / l with l = x_+ - x_-, and
the unknown is U = l h (eq. S25), so that U_t + Q_z = 0 (eq. S26) with the flux

    Q = -(U / l) [ U^2 D_zzzzz / (3 |nu| l^8) + (1 - z) dx_-/dt + z dx_+/dt ]      (S27)

where D = l (h - h0) is the mapped deflection (D = U - l for the paper's parallel
channel). ``n`` cells of width dz = 1/n hold U_j at their centres; three ghost points at
each end carry the meniscus conditions:

* the gap and its slope at each meniscus are extrapolated from the four nearest cells
  (one-sided, exact for cubics, :mod:`.closure`);
* with them, the two conditions from the support, transported to the meniscus by the core
  (:func:`bendoframe.toolkit.matching.meniscus_conditions`), give w'' and w''' there, and
  the two inner ghosts are the values whose centred differences at the meniscus face
  equal them;
* the pressure condition w_xxxx = p (eq. S17, p from the wetting law at the one-sided h
  and h_x) fixes the outer one.

Face derivatives use centred, second-order stencils (4 points for the second and third
derivatives, 6 points for the fourth and fifth); U^3 at every face is the
Zhornitskaya-Bertozzi average 2 a^2 b^2 / (a + b). The kinematic conditions (eq. S29) use
the one-sided U at the meniscus. This is the authors' scheme term by term: its right-hand
side equals their ``fout`` to ~1e-11 of its size, the rounding of the fifth differences
(``tests/benchmarks/paper_cases.py`` runs the two side by side).

``boundary_flux = "paper"`` (the default) evaluates the flux through the meniscus faces from
the face average and the ghost point as the supplement does, which leaks volume at
O(dz^2); ``"conservative"`` sets it to its exact value, zero, so the discrete volume
dz * sum(U) is invariant. ``fifth_differences = "weighted"`` (the default) forms D_zzzzz as
the supplement's six-point weighted sum; ``"successive"`` as five successive differences,
which keep the round-off of the cells (docs/stability.md). ``meniscus_closure = "centred"``
takes the meniscus values from centred stencils over ghosts and cells instead
(:mod:`.centred_closure`), which stay regular as a meniscus reaches a clamp.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from bendoframe_plugins.finite_volume.centred_closure import CentredClosure
from bendoframe_plugins.finite_volume.closure import inner_ghosts, one_sided
from bendoframe_plugins.finite_volume.differences import (
    fifth_difference,
    ghost_for_fifth_difference,
    weighted_fifth_difference,
)
from bendoframe_plugins.finite_volume.small_linalg import solve_2x2
from bendoframe_plugins.finite_volume.transport import TransportedConditions

from bendoframe.interfaces import (
    DropState,
    MeniscusMode,
    MeniscusState,
    OdeSystem,
    PinnableSystem,
    PinningLaw,
    Side,
)
from bendoframe.interfaces.events import Event
from bendoframe.interfaces.model import Model
from bendoframe.toolkit.effect_terms import EffectTerms, dry_side, jumped_conditions
from bendoframe.toolkit.fd_weights import fd_weights
from bendoframe.toolkit.jacobian import GroupedJacobian
from bendoframe.toolkit.matching import dry_cubic

_FACE6 = np.arange(-2.5, 3.0)  # 6 points
_DRY_SAMPLES = 33  # points per dry region when searching for the narrowest gap


class FiniteVolumeSystem(PinnableSystem, OdeSystem):
    """State ``y = (U_1 .. U_n, x_-, x_+)``; ``rhs`` accepts complex states (complex step)."""

    complex_step = True

    def __init__(self, model: Model, cells: int, conservative: bool = False, successive: bool = False,
                 centred: bool = False) -> None:
        n = cells
        self.model = model
        self.n = self.resolution = n
        self.dz = dz = 1.0 / n
        self.conservative = conservative
        self.successive = successive
        self.centred = CentredClosure(n, dz) if centred else None
        nu = model.bendability
        # nu = 0: no capillary pressure, no deflection, no flow (the walls stay at h0).
        self.mobility = 0.0 if nu == 0.0 else 1.0 / (3.0 * abs(nu))
        self.z_ext = (np.arange(-2, n + 4) - 0.5) * dz  # centres j = -2 .. n+3
        self.z_faces = np.arange(n + 1) * dz
        self.w4 = fd_weights(_FACE6, 4) / dz**4
        self.w5 = fd_weights(_FACE6, 5) / dz**5
        self.parallel = model.geometry.is_parallel()
        self._h0_parallel = float(model.geometry.h0(np.array([0.5]))[0])
        self._transport = TransportedConditions(model.conditions)  # = matching.meniscus_conditions
        self._last_gap: tuple[np.ndarray, tuple[float, float]] | None = None
        length = model.volume
        centres = model.x_minus0 + length * self.z_ext[3:-3]
        self._y0 = np.concatenate([length * model.geometry.h0(centres), [model.x_minus0, model.x_plus0]])
        self.jac_sparsity = self._sparsity()
        # Effects and pinning: both None for the paper's model, which then runs none of
        # their code.
        self.effects = EffectTerms.of(model)
        self.conserves_volume = conservative and not (self.effects is not None and self.effects.loss)
        # The supplement's meniscus-face fluxes leak 0.13 dz^2 of the volume on the reference
        # drop's way out (7.9e-5 at 40 cells, 2.0e-5 at 80, 2.0e-4 at 25): four times that.
        self.volume_leak = 0.0 if conservative else 0.5 * dz * dz
        self.volume_weights = np.concatenate([np.full(n, dz), [0.0, 0.0]])  # V = dz sum(U)
        self.modes: dict[Side, MeniscusMode] | None = None
        if isinstance(model.wetting, PinningLaw):
            y0 = self._y0
            self.start_pinning(lambda: y0)  # the initial state does not depend on the modes
        # Exact to round-off column by column: one complex right-hand side per column group.
        self._jacobian = GroupedJacobian(self.rhs, self.jac_sparsity, complex_step=True)

    @property
    def y0(self) -> np.ndarray:
        """U = l h0 at the cell centres and the menisci where the scene puts them (eq. S19)."""
        return self._y0

    # -- the pieces of the right-hand side -------------------------------------------------

    def _mapped_h0(self, xm: float, length: float) -> np.ndarray:
        """l h0 at every centre, ghosts included."""
        if self.parallel:
            return np.full(self.n + 6, length * self._h0_parallel)
        return length * self.model.geometry.h0(xm + length * self.z_ext)

    def boundary(self, t: float, y: np.ndarray):
        """Fill the ghosts (:mod:`.closure`); return the mapped deflection D (n + 6 points),
        l h0 there, and the meniscus values (w, w', w'', w''') at x_- and x_+."""
        n, dz = self.n, self.dz
        U, xm, xp = y[:n], y[n], y[n + 1]
        length = xp - xm
        H = self._mapped_h0(xm, length)
        D = np.empty(n + 6, dtype=y.dtype)
        D[3 : n + 3] = U - H[3 : n + 3]
        (Rm, rm), (Rp, rp) = self._transport(xm, xp)
        if self.effects is not None and self.effects.shear:
            rm, rp = jumped_conditions(Rm, rm, Rp, rp, *self.effects.jumps(self._drop_state(t, y)))
        if self.centred is not None:
            c_minus, c_plus = self.centred.fill(D, length, ((Rm, rm), (Rp, rp)))
        else:
            c_minus = self._meniscus_values(D[3:7], Rm, rm, length, at_end=False)
            c_plus = self._meniscus_values(D[n - 1 : n + 3], Rp, rp, length, at_end=True)
            # d^k/dx^k (D / l) = D_(kz) / l^(k+1): the mapped D_zz and D_zzz the ghosts carry.
            D[2], D[1] = inner_ghosts(D[3:5], c_minus[2] * length**3, c_minus[3] * length**4, dz, at_end=False)
            D[n + 3], D[n + 4] = inner_ghosts(
                D[n + 2 : n : -1], c_plus[2] * length**3, c_plus[3] * length**4, dz, at_end=True
            )
        if self.modes is not None and self.modes[Side.MINUS] is MeniscusMode.PINNED:
            D[0] = ghost_for_fifth_difference(D[1:6], self._pinned_d5(Side.MINUS, t, y), dz, at_end=False)
        else:
            p = self._pressure(Side.MINUS, t, xm, c_minus)
            D[0] = (p * length**5 - self.w4[1:] @ D[1:6]) / self.w4[0]
        if self.modes is not None and self.modes[Side.PLUS] is MeniscusMode.PINNED:
            D[n + 5] = ghost_for_fifth_difference(D[n : n + 5], self._pinned_d5(Side.PLUS, t, y), dz, at_end=True)
        else:
            p = self._pressure(Side.PLUS, t, xp, c_plus)
            D[n + 5] = (p * length**5 - self.w4[:5] @ D[n : n + 5]) / self.w4[5]
        return D, H, c_minus, c_plus

    def _meniscus_values(self, near: np.ndarray, R: np.ndarray, r: np.ndarray, length, at_end: bool) -> np.ndarray:
        """(w, w', w'', w''') at a meniscus: w and w' one-sided from the four ``near`` values
        of D, w'' and w''' from the support's two transported conditions ``R c = r``."""
        value, slope = one_sided(near, self.dz, at_end)
        c01 = np.array([value / length, slope / length**2])
        c23 = solve_2x2(R[:, 2:], r - R[:, :2] @ c01)
        return np.concatenate([c01, c23])

    def meniscus_gaps(self, U: np.ndarray) -> tuple:
        """The mapped gap l h at x_- and x_+, one-sided from the four nearest cells (the
        kinematic conditions' U, eq. S29); two-point with the centred closure."""
        if self.centred is not None:
            return self.centred.gaps(U)
        return one_sided(U[:4], self.dz, False)[0], one_sided(U[-4:], self.dz, True)[0]

    def _pressure(self, side: Side, t: float, x: float, c: np.ndarray) -> float:
        if self.parallel:
            h0, h0_x = self._h0_parallel, 0.0
        else:
            xs = np.array([x])
            h0, h0_x = self.model.geometry.h0(xs)[0], self.model.geometry.h0(xs, 1)[0]
        state = MeniscusState(
            side=side,
            x=x,
            h=h0 + c[0],
            h_x=h0_x + c[1],
            t=t,
            bendability=self.model.bendability,
            mode=None if self.modes is None else self.modes[side],
        )
        return self.model.wetting.pressure(state)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        n, dz = self.n, self.dz
        U, xm, xp = y[:n], y[n], y[n + 1]
        length = xp - xm
        D, H, _, _ = self.boundary(t, y)
        D5 = self.fifth_difference(D)
        grad = self.mobility * D5 / length**8  # (U^2 D_5z / (3|nu| l^8)) / U^2
        if self.effects is not None and self.effects.body:  # q = -h^3 (p_x - G) / (3|nu|)
            G = self.effects.body_force(self._drop_state(t, y), xm + length * self.z_faces)
            grad = grad - self.mobility * G / length**2
        # Kinematic conditions (S29) with the one-sided U at each meniscus.
        u_minus, u_plus = self.meniscus_gaps(U)
        dxm = -(u_minus**2) * grad[0]
        dxp = -(u_plus**2) * grad[n]
        if self.effects is not None and self.effects.loss:  # h dx/dt = q -/+ e at x_-/x_+
            e_minus, e_plus = self.effects.losses(self._drop_state(t, y))
            dxm = dxm + e_minus * length / u_minus
            dxp = dxp - e_plus * length / u_plus
        if self.modes is not None:  # a pinned meniscus holds still
            if self.modes[Side.MINUS] is MeniscusMode.PINNED:
                dxm = 0.0 * dxm
            if self.modes[Side.PLUS] is MeniscusMode.PINNED:
                dxp = 0.0 * dxp
        Q = np.empty(n + 1, dtype=y.dtype)
        a, b = U[:-1], U[1:]
        zf = self.z_faces[1:n]
        Q[1:n] = -(2.0 * a * a * b * b / (a + b) * grad[1:n] + 0.5 * (a + b) * ((1.0 - zf) * dxm + zf * dxp)) / length
        if self.conservative:
            Q[0] = Q[n] = 0.0
            if self.effects is not None and self.effects.loss:  # exactly the evaporated flux
                Q[0], Q[n] = -e_minus, e_plus
        else:
            g0 = D[2] + H[2]
            gn = D[n + 3] + H[n + 3]
            Q[0] = -(_zb(g0, U[0]) * grad[0] + 0.5 * (g0 + U[0]) * dxm) / length
            Q[n] = -(_zb(U[-1], gn) * grad[n] + 0.5 * (U[-1] + gn) * dxp) / length
        out = np.empty(n + 2, dtype=y.dtype)
        out[:n] = -(Q[1:] - Q[:-1]) / dz
        out[n] = dxm
        out[n + 1] = dxp
        return out

    def fifth_difference(self, D: np.ndarray) -> np.ndarray:
        """D_zzzzz at the faces: the six-point weighted sum, or successive differences."""
        return fifth_difference(D, self.dz) if self.successive else weighted_fifth_difference(D, self.dz)

    def jacobian(self, t: float, y: np.ndarray) -> sp.csc_matrix:
        """df/dy, exact: complex steps over the columns of :meth:`_sparsity`, grouped."""
        return self._jacobian(t, y)

    def _sparsity(self) -> sp.csr_matrix:
        """A 7-point band, plus the columns every row sees through dx_-/dt, dx_+/dt and l
        (the four cells of each one-sided meniscus value, and the positions)."""
        n = self.n
        rows, cols = [], []
        for offset in range(-3, 4):
            i = np.arange(max(0, -offset), min(n, n - offset))
            rows.append(i)
            cols.append(i + offset)
        shared = np.array([0, 1, 2, 3, n - 4, n - 3, n - 2, n - 1, n, n + 1])
        every = np.arange(n + 2)
        rows.append(np.repeat(every, shared.size))
        cols.append(np.tile(shared, n + 2))
        pattern = sp.coo_matrix(
            (np.ones(sum(r.size for r in rows)), (np.concatenate(rows), np.concatenate(cols))),
            shape=(n + 2, n + 2),
        ).tocsr()
        pattern.data[:] = 1.0
        return pattern

    # -- what a researcher asks for -----------------------------------------------------

    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        return float(y[self.n]), float(y[self.n + 1])

    def volume(self, y: np.ndarray) -> float:
        return float(self.dz * np.sum(y[: self.n]))

    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        n = self.n
        x = np.asarray(x, dtype=float)
        xm, xp = float(y[n]), float(y[n + 1])
        _, _, c_minus, c_plus = self.boundary(0.0, y)
        if self.effects is not None and self.effects.shear:  # the dry cubics start past the jump
            c_minus, c_plus = dry_side(c_minus, c_plus, *self.effects.jumps(self._drop_state(0.0, y)))
        h0 = self.model.geometry.h0
        length = xp - xm
        z_nodes = np.concatenate([[0.0], self.z_ext[3:-3], [1.0]])
        h_nodes = np.concatenate(
            [h0(np.array([xm])) + c_minus[0], y[:n] / length, h0(np.array([xp])) + c_plus[0]]
        )
        h = np.interp((x - xm) / length, z_nodes, h_nodes)
        left, right = x < xm, x > xp
        h[left] = h0(x[left]) + dry_cubic(c_minus, xm, x[left])
        h[right] = h0(x[right]) + dry_cubic(c_plus, xp, x[right])
        return h

    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        # The integrator asks twice per step for the same state (event, then record).
        if self._last_gap is not None and np.array_equal(self._last_gap[0], y):
            return self._last_gap[1]
        gap = self._min_gap(y)
        self._last_gap = (np.array(y, copy=True), gap)
        return gap

    def _min_gap(self, y: np.ndarray) -> tuple[float, float]:
        xm, xp = float(y[self.n]), float(y[self.n + 1])
        x = np.concatenate(
            [
                np.linspace(0.0, xm, _DRY_SAMPLES),
                xm + (xp - xm) * self.z_ext[3:-3],
                np.linspace(xp, 1.0, _DRY_SAMPLES),
            ]
        )
        h = self.profile(y, x)
        i = int(np.argmin(h))
        return float(h[i]), float(x[i])

    # -- effects and pinning -------------------------------------------------------------

    def _drop_state(self, t: float, y: np.ndarray) -> DropState:
        """What the effects see: one-sided meniscus gaps as in the kinematic conditions."""
        n = self.n
        U, xm, xp = y[:n], y[n], y[n + 1]
        length = xp - xm
        u_minus, u_plus = self.meniscus_gaps(U)
        return self.effects.state(t, xm, xp, u_minus / length, u_plus / length, self.dz * np.sum(U))

    def _pinned_d5(self, side: Side, t: float, y: np.ndarray):
        """The mapped D_zzzzz at a pinned meniscus that makes its dx/dt vanish."""
        n = self.n
        U, length = y[:n], y[n + 1] - y[n]
        d5 = 0.0 * length
        if self.effects is None:
            return d5
        state = self._drop_state(t, y)
        if self.effects.body:
            xs = y[n : n + 1] if side is Side.MINUS else y[n + 1 : n + 2]
            d5 = d5 + length**6 * np.broadcast_to(self.effects.body_force(state, xs), xs.shape)[0]
        if self.effects.loss:
            e_minus, e_plus = self.effects.losses(state)
            u_minus, u_plus = self.meniscus_gaps(U)
            if side is Side.MINUS:
                grad = e_minus * length / u_minus**3
            else:
                grad = -e_plus * length / u_plus**3
            d5 = d5 + length**8 * grad / self.mobility
        return d5

    def meniscus_state(self, side: Side, t: float, y: np.ndarray) -> MeniscusState:
        """The wetting law's view of one meniscus (real), in its present mode."""
        n = self.n
        _, _, c_minus, c_plus = self.boundary(t, y)
        x = float(y[n].real) if side is Side.MINUS else float(y[n + 1].real)
        c = np.real(c_minus if side is Side.MINUS else c_plus)
        xs = np.array([x])
        geometry = self.model.geometry
        return MeniscusState(
            side=side, x=x, h=float(geometry.h0(xs)[0] + c[0]), h_x=float(geometry.h0(xs, 1)[0] + c[1]),
            t=t, bendability=self.model.bendability, mode=None if self.modes is None else self.modes[side],
        )

    def pinned_pressure(self, side: Side, t: float, y: np.ndarray) -> float:
        """w_xxxx at the meniscus from the ghosts: the pressure that holds a pinned one still."""
        n = self.n
        D, _, _, _ = self.boundary(t, y)
        length = y[n + 1] - y[n]
        stencil = D[0:6] if side is Side.MINUS else D[n : n + 6]
        return float(np.real(self.w4 @ stencil / length**5))

    def extra_events(self) -> list[Event]:
        events = []
        if self.effects is not None:
            for ev in self.effects.events:
                g = lambda t, y, ev=ev: float(np.real(ev.g(self._drop_state(t, y))))
                events.append(Event(ev.status, g))
        return events + super().extra_events()  # and ``pinned`` for a trapped drop


def _zb(a: float, b: float) -> float:
    """The Zhornitskaya-Bertozzi face value of U^3: 2 a^2 b^2 / (a + b)."""
    return 2.0 * a * a * b * b / (a + b)
