"""The spectral-pressure scheme's strip and balances on many rows at once, the rows states of
many cases of one layout (:meth:`.cases.CaseAxis.batch_layout`).

The cases share the degree, the support and the geometry, so the Galerkin maps, the
support's rows and the undeformed gap are those of the layout's first system ``s`` for every
row; what is each case's own comes with the rows (:class:`.row_plugins.RowCases`): nu,
through the mobility 1 / (3 |nu|) (eq. S13), the initial volume, and its wetting law's and
effects' parameters. Each function is the single-case one of :class:`.strip.StripMaps` or
:class:`.balances.GalerkinBalances` with a leading row axis, real or complex (the Jacobian's
complex steps), and no pinned menisci; the effects' body forces, meniscus losses and shear
jumps where each effect declares ``batched`` (a case with others has no layout and is
evaluated alone), each row's effects seeing its own entry of one
:class:`~bendoframe.interfaces.DropState`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from bendoframe_plugins.spectral_pressure.row_plugins import RowCases
from bendoframe_plugins.spectral_pressure.strip import CUBIC_ENDS

from bendoframe.interfaces import Side

_STEP = 1e-30  # complex step: exact to round-off whatever its size


def end_rows(N: int) -> tuple[tuple[int, Side, int, int], ...]:
    """The wetting law's two rows: (row of y, side, node of its end pressure, index of its h in the ends)."""
    return (N + 1, Side.MINUS, 0, 0), (N + 2, Side.PLUS, N, 2)


class RowStrips(NamedTuple):
    """The strip of each row: drop length (R,), h at the quadrature points (R, Q), (h, h_x) at
    x_- and x_+ (R, 4), the support's cubic (R, 4), the Galerkin maps of p (R, 2Q + 6) and,
    where an effect gives one, the shear jumps [w_xxx] at x_- and x_+ (R, 2)."""

    length: np.ndarray
    h: np.ndarray
    ends: np.ndarray
    c: np.ndarray
    mapped: np.ndarray
    jumps: np.ndarray | None = None


def row_strips(s, y: np.ndarray, t, cases: RowCases) -> RowStrips:
    """w = l^4 I4[p] + the cubic the support's conditions fix (eq. S16), h = h0 + w (each
    row's own h0: ``cases``), for every row of ``y`` (R, N + 3), as
    :meth:`.strip.StripMaps._gaps`: with a shear jump, the dry cubics start past it (the
    conditions solved again), the jumps of each row's effects seeing its drop as it is
    without them at its ``t``."""
    N, Q = s.N, s.zq.size
    xm, xp = y[:, N + 1], y[:, N + 2]
    length, systems, drops = s.support.for_rows(xm, xp)
    l4 = length**4
    mapped = y[:, : N + 1] @ s.p_maps.T
    rhs = s.support.rhs - l4[:, None] * (drops @ mapped[:, 2 * Q + 2 :, None])[:, :, 0]
    g = _strips(s, y, length, systems, rhs, mapped, cases)
    if s.effects is None or not s.effects.shear:
        return g
    jumps = np.stack([np.broadcast_to(j, length.shape) for j in cases.jumps(row_state(s, t, y, g, cases))], axis=1)
    minus_rows, plus_rows = s.support.shear_columns(xm, xp)
    rhs = rhs + np.concatenate([minus_rows * jumps[:, :1], -plus_rows * jumps[:, 1:]], axis=1)
    return _strips(s, y, length, systems, rhs, mapped, cases)._replace(jumps=jumps)


def _strips(s, y: np.ndarray, length, systems, rhs, mapped, cases: RowCases) -> RowStrips:
    """The strip of each row for the support's ``rhs``: :meth:`.strip.StripMaps._strip`."""
    N, Q, R = s.N, s.zq.size, y.shape[0]
    xm = y[:, N + 1]
    l4 = length**4
    c = np.linalg.solve(systems, rhs[:, :, None])[:, :, 0]  # one stacked LU for every row
    h = l4[:, None] * mapped[:, :Q] + c @ s.powers.T
    ends = c @ CUBIC_ENDS.T
    ends[:, 2:] += l4[:, None] * mapped[:, 2 * Q + 2 : 2 * Q + 4]
    ends[:, 1::2] *= (1.0 / length)[:, None]
    if s.parallel:
        return RowStrips(length, h + s._h0_value, ends + s._h0_ends, c, mapped)
    x = xm[:, None] + length[:, None] * s.zq
    at = np.stack([xm, xm + length], axis=1)  # as the single case: x_+ = x_- + l
    h = h + cases.h0(x)
    ends = ends + np.stack([cases.h0(at), cases.h0(at, 1)], axis=2).reshape(R, 4)
    return RowStrips(length, h, ends, c, mapped)


def row_state(s, t, y: np.ndarray, g: RowStrips, cases: RowCases):
    """What the effects see at each row: one :class:`~bendoframe.interfaces.DropState` whose
    numbers are arrays, one entry per row."""
    N = s.N
    return s.effects.state_rows(t, y[:, N + 1], y[:, N + 2], g.ends[:, 0], g.ends[:, 2], g.length * (g.h @ s.wq),
                                cases.initial, cases.bendability)


def row_balances(s, cases: RowCases, t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, RowStrips, np.ndarray]:
    """``(Phi, F, strips, tested)`` at every row (each its case's ``cases`` entries and ``t``):
    the tested mass balances (eq. S26) and the wetting law's rows (eq. S17), as
    :meth:`.balances.GalerkinBalances._rows`; ``tested`` is h against the tests and frame weights."""
    N, Q = s.N, s.zq.size
    g = row_strips(s, y, t, cases)
    h = g.h
    tested = h @ s.h_tests
    phi = np.zeros(y.shape, dtype=h.dtype)
    force = np.zeros(y.shape, dtype=h.dtype)
    phi[:, : N + 1] = g.length[:, None] * tested[:, : N + 1]
    minus_flux = (cases.mobility / g.length)[:, None] * (h * h * h * g.mapped[:, Q : 2 * Q])
    if s.effects is not None:
        state = row_state(s, t, y, g, cases)
        if s.effects.body:  # -q = h^3 (p_x - G) / (3 |nu|)
            xq = y[:, N + 1, None] + g.length[:, None] * s.zq
            minus_flux = minus_flux - cases.mobility[:, None] * h**3 * cases.body_force(state, xq)
        if s.effects.loss:  # the volume leaving through each meniscus
            losses = cases.losses(state)
            force[:, 0], force[:, N] = -losses[0], -losses[1]
    force[:, : N + 1] -= minus_flux @ s.test_z
    for row, side, j, e in end_rows(N):
        force[:, row] = y[:, j] - cases.pressures(s, side, t, y[:, row], g.ends[:, e], g.ends[:, e + 1])
    return phi, force, g, tested


def frames(s, tested: np.ndarray) -> np.ndarray:
    """The frame matrices G (R, n, n): the tested frame weights in the columns of x_-, x_+."""
    N, R = s.N, tested.shape[0]
    frame = np.zeros((R, N + 3, N + 3), dtype=tested.dtype)
    frame[:, : N + 1, N + 1 :] = tested[:, N + 1 :].reshape(R, 2, N + 1).transpose(0, 2, 1)
    return frame


def row_speeds(s, cases: RowCases, y: np.ndarray, g: RowStrips | None = None, t=None) -> np.ndarray:
    """(dx_-/dt, dx_+/dt) = q / h at each meniscus, q = -h^3 (p_x - G) / (3 |nu|) (eq. S18),
    less the volume a loss removes there (h dx_-/dt = q + e_-, h dx_+/dt = q - e_+), (R, 2);
    ``t`` per row where the effects need it."""
    g = g if g is not None else row_strips(s, y, t, cases)
    h = g.ends[:, ::2]
    p_x = (y[:, : s.N + 1] @ s.cheb.diff_end.T) / g.length[:, None]
    q = -cases.mobility[:, None] * h**3 * p_x
    if s.effects is None:
        return q / h
    state = row_state(s, t, y, g, cases)
    if s.effects.body:
        q = q + cases.mobility[:, None] * h**3 * cases.body_force(state, y[:, s.N + 1 :])
    if s.effects.loss:
        losses = cases.losses(state)
        q = q + np.stack([losses[0], -losses[1]], axis=-1)
    return q / h


def pressure_slopes(s, t, y: np.ndarray, g: RowStrips, cases: RowCases):
    """d p_law / dh and d p_law / dh_x at each meniscus of each row, by complex steps through
    the law: two arrays (R, 2), column 0 at x_-, 1 at x_+."""
    N, R = s.N, y.shape[0]
    dh, dhx = np.empty((R, 2)), np.empty((R, 2))
    for k, (row, side, _, e) in enumerate(end_rows(N)):
        h, h_x = g.ends[:, e], g.ends[:, e + 1]
        dh[:, k] = cases.pressures(s, side, t, y[:, row], h + 1j * _STEP, h_x.astype(complex)).imag / _STEP
        dhx[:, k] = cases.pressures(s, side, t, y[:, row], h.astype(complex), h_x + 1j * _STEP).imag / _STEP
    return dh, dhx


def row_jacobians(s, cases: RowCases, t: np.ndarray, y: np.ndarray):
    """``(dPhi/dy, dF/dy)`` (R, n, n) at every row, as :meth:`.balances.GalerkinBalances.balance_jacobian`:
    the pressure columns from the strip's affine response to p (a body force left out, as
    there), the menisci's by complex step."""
    N, Q, R = s.N, s.zq.size, y.shape[0]
    g = row_strips(s, y, t, cases)
    length, systems, drops = s.support.for_rows(y[:, N + 1], y[:, N + 2])
    l4 = length**4
    c_p = np.linalg.solve(systems, -l4[:, None, None] * (drops @ s.cheb.int4_end))  # (R, 4, N + 1)
    cubic_p = s.c_maps @ c_p
    h_p = l4[:, None, None] * s.I4q + cubic_p[:, :Q]
    to_x = np.stack([np.ones(R), 1.0 / length, np.ones(R), 1.0 / length], axis=1)
    ends_p = (cubic_p[:, Q:] + l4[:, None, None] * s.p_maps[2 * Q : 2 * Q + 4]) * to_x[:, :, None]
    phi_y = np.zeros((R, N + 3, N + 3))
    force_y = np.zeros((R, N + 3, N + 3))
    phi_y[:, : N + 1, : N + 1] = length[:, None, None] * (s.test.T @ h_p)
    h, p_z = g.h, g.mapped[:, Q : 2 * Q]
    flux_p = (3.0 * h**2 * p_z)[:, :, None] * h_p + (h**3)[:, :, None] * s.Dq
    force_y[:, : N + 1, : N + 1] = -(cases.mobility / length)[:, None, None] * (s.test_z.T @ flux_p)
    dh, dhx = pressure_slopes(s, t, y, g, cases)
    for k, (row, _, j, e) in enumerate(end_rows(N)):
        force_y[:, row, : N + 1] = -(dh[:, k, None] * ends_p[:, e] + dhx[:, k, None] * ends_p[:, e + 1])
        force_y[:, row, j] += 1.0
    stepped = np.repeat(y[:, None, :].astype(complex), 2, axis=1)  # (R, 2, n): a step in x_-, then in x_+
    stepped[:, 0, N + 1] += 1j * _STEP
    stepped[:, 1, N + 2] += 1j * _STEP
    phi_c, force_c, _, _ = row_balances(s, cases.repeat(2), np.repeat(t, 2), stepped.reshape(2 * R, N + 3))
    phi_y[:, :, N + 1 :] = (phi_c.imag / _STEP).reshape(R, 2, N + 3).transpose(0, 2, 1)
    force_y[:, :, N + 1 :] = (force_c.imag / _STEP).reshape(R, 2, N + 3).transpose(0, 2, 1)
    return phi_y, force_y
