"""Walls-touching thresholds of bendotaxis by an independent code (numpy + scipy only).

    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/independent_thresholds.py --cells 200 --jobs 2 \
        --out tests/benchmarks/results/independent_thresholds.csv

Model: the dimensionless problem of the supplement of Bradley et al. (PRL 2019),
eqs. (E:Eq_left)-(E:IC): beam equation h_xxxx = 0 outside the drop, lubrication
h_t = (h^3 h_xxxxx)_x / (3|nu|) inside it, clamped at x = 0, free at x = 1, pressure
h_xxxx = -nu/h at the menisci (E:BC_pressure), kinematic conditions (E:KBC), h = 1 at t = 0.

Discretisation (written for this check, sharing no code with bendoframe): finite volumes for
the paper's flux-conservative form (eqn:FluxCons, E:Qflux) of U(z, t) = (x_+ - x_-) h on
z = (x - x_-)/(x_+ - x_-), with three ghost cells at each end.
* U_zzzzz at the cell edges is five composed first differences (cell -> edge -> cell ...),
  which on a smooth grid is second order and, as edge/cell differences are adjoint, keeps the
  interior operator dissipative; the mobility U^3 uses U interpolated linearly to the edge.
* The ghost values solve the meniscus conditions (E:numeric_BC-), (E:numeric_BC+), written
  for U, with U, U_z, .., U_zzzz at the meniscus from the same composed differences and h in
  -nu/h extrapolated (cubic) from the four nearest cells.
* The edge fluxes at z = 0, 1 are zero, which is (E:KBC) in conservative form, so
  sum(U dz) (the drop volume) is conserved exactly by the semi-discrete scheme; the meniscus
  speeds (E:NumEq2) are (E:KBC) with the edge U_zzzzz.
* Grid: 1 - z = (e^(b(1-s)) - 1)/(e^b - 1) on equal cells in s (b = 0: equal cells in z), with
  b chosen from the state so that the front cell is ~RESOLVE/n of the length h/|h_x| over
  which the gap closes at the front meniscus; when that b has grown by STRETCH_STEP the state
  is moved to the new grid (cubic spline, volume kept) and the integration restarted. The
  front is where the gap becomes small (the walls touch at the free end x = 1, just ahead of
  it), and refining it only then keeps the stiffness, ~h^3/dz^6, within reach.
* scipy's BDF with a sparse Jacobian by complex-step differentiation over column groups (as
  in the paper; finite-difference Jacobians stall the Newton iteration of this stiff
  system); the right-hand side is evaluated in long double (the ghost closure of a
  sixth-order operator loses ~n^4 of relative precision).
Everything is second order in 1/n; the script measures the order.

The walls touch when the smallest half-gap over the whole strip (drop, menisci, the dry cubic
(E:non-wetted) on 0 < x < x_-, the dry straight part x_+ < x < 1) reaches TOUCH_GAP before
x_+ = 1. The threshold nu* is bisected at n and 2n cells and Richardson-extrapolated.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from scipy.sparse import csc_matrix

TOUCH_GAP = 1e-3
T_END = 1e4
RTOL, ATOL = 1e-7, 1e-10
#: front cells of the stretched grid: about RESOLVE/n of the front length scale h/|h_x|
RESOLVE = 10.0
STRETCH_STEP = 0.5  # regrid when the wanted stretching has grown by this much
MAX_CELLS_PER_VOLUME = 1400  # see resolutions()

#: (V_hat, x_+(0)) -> the framework's converged threshold, for comparison only.
FRAMEWORK = {(0.2, 0.6): 8.3336, (0.3, 0.6): 7.9345, (0.4, 0.6): 7.9053, (0.5, 0.6): 7.9803,
             (0.3, 0.7): 8.0503, (0.4, 0.7): 9.2242}


def lagrange(nodes: np.ndarray, at) -> np.ndarray:
    """Weights w with w @ f(nodes) = value at `at` of the polynomial through the nodes."""
    others = [np.delete(nodes, i) for i in range(len(nodes))]
    return np.array([np.prod((at - q) / (p - q)) for p, q in zip(nodes, others, strict=True)])


def differences(v: np.ndarray, gaps: np.ndarray, widths: np.ndarray) -> list[np.ndarray]:
    """Composed first differences of cell values v (along axis 0): D1 at the edges between
    cells, D2 at the cells inside, D3 at edges, D4 at cells, D5 at edges, each stage losing one
    point. gaps[k] = centre k+1 - centre k, widths[k] = width of cell k. On a smooth grid each
    D_m is a second-order approximation of d^m/dz^m; edge-to-cell and cell-to-edge differences
    are (minus) adjoint in the inner products weighted by widths and gaps, so the interior
    operator is dissipative like d^6/dz^6; and repeated differencing keeps rounding errors
    relative to each stage's (small) result."""
    out, d, size = [], v, len(v)
    for m in range(1, 6):
        h = m // 2
        step = gaps[h:size - 1 - h] if m % 2 else widths[h:size - h]
        d = np.diff(d, axis=0) / (step if d.ndim == 1 else step[:, None])
        out.append(d)
    return out


def _solve3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a @ x = b for a 3 x 3 system by Cramer's rule (any dtype, incl. long double)."""
    def det3(m: np.ndarray):
        return (m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
                - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
                + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]))

    full = det3(a)
    out = []
    for k in range(3):
        m = a.copy()
        m[:, k] = b
        out.append(det3(m) / full)
    return np.array(out)


def grid(s: np.ndarray, stretch: float) -> np.ndarray:
    """z(s): 1 - z = (e^(b(1-s)) - 1)/(e^b - 1), b = stretch, cells shrinking geometrically
    towards the front meniscus z = 1, where the gap closes (b = 0: equal cells). Smooth, so the
    scheme stays second order in 1/n."""
    if stretch == 0:
        return s
    b = np.longdouble(stretch)
    return 1 - np.expm1(b * (1 - s)) / np.expm1(b)


class Drop:
    """The semi-discrete system y = (U_1..U_n, x_-, x_+) for one bendability nu.

    Cell j = 1..n has edges z(s_{j-1/2}), z(s_{j+1/2}) with s_{j+1/2} = j/n, and centre
    z(s_j); three ghost cells continue the map beyond each end. Index k of the extended values
    v (ghosts and cells) is cell j = k - 2.
    """

    def __init__(self, cells: int, nu: float, stretch: float) -> None:
        n = self.n = cells
        self.nu = np.longdouble(nu)
        k = np.arange(-2, n + 4, dtype=np.longdouble)
        centres = grid((k - np.longdouble(0.5)) / n, stretch)
        edges = grid(np.arange(-3, n + 4, dtype=np.longdouble) / n, stretch)  # around v
        self.centres, self.stretch = centres, stretch
        self.gaps, self.widths = np.diff(centres), np.diff(edges)
        self.width = self.widths[3:n + 3]
        self.z_edges = edges[4:n + 3]  # interior edges z_{j+1/2}, j = 1..n-1
        # interior edges: linear interpolation between the neighbouring centres
        self.theta = (self.z_edges - centres[3:n + 2]) / self.gaps[3:n + 2]
        # meniscus edges: U, U_z, .., U_zzzz from the six-cell window (two ghosts-and-cells
        # windows v[0:6], v[n:n+6]) as linear functionals, and h (for -nu/h) by cubic
        # extrapolation from the four nearest cells
        self.d_left = self._edge_functionals(centres[:6], edges[3], slice(0, 6))
        self.d_right = self._edge_functionals(centres[n:], edges[n + 3], slice(n, n + 6))
        self.ext_left = lagrange(centres[3:7], edges[3])
        self.ext_right = lagrange(centres[n - 1:n + 3], edges[n + 3])
        # (E:numeric_BC+) in U: U_zz = 0, U_zzz = 0, U_zzzz = -nu L^6 / U; ghosts are columns 3..5
        right = self.d_right[2:5]
        self.right_inner = right[:, :3]
        self.right_ghost_inv = np.array([_solve3(right[:, 3:], e) for e in np.eye(3)]).T
        self._jac_setup()

    def _edge_functionals(self, centres: np.ndarray, edge, window: slice) -> np.ndarray:
        """Rows r[m] with r[m] @ v[window] = d^m U/dz^m at the meniscus edge (middle of the
        window), m = 0..4, from the same composed differences as the interior."""
        gaps = self.gaps[window.start:window.stop - 1]
        widths = self.widths[window]
        d1, d2, d3, d4, _ = differences(np.eye(6, dtype=np.longdouble), gaps, widths)

        def at_edge(a: np.ndarray, b: np.ndarray, za, zb) -> np.ndarray:
            return a + (edge - za) / (zb - za) * (b - a)

        return np.array([at_edge(*np.eye(6, dtype=np.longdouble)[2:4], *centres[2:4]),
                         d1[2], at_edge(d2[1], d2[2], *centres[2:4]), d3[1],
                         at_edge(d4[0], d4[1], *centres[2:4])])

    def _state(self, y: np.ndarray) -> tuple[np.ndarray, object, object]:
        """U, x_-, L in long double (complex for the complex step): the ghost closure of this
        sixth-order operator loses ~n^4 of relative precision, which in double precision is
        comparable with the Newton tolerance at a few hundred cells."""
        y = y.astype(np.clongdouble if np.iscomplexobj(y) else np.longdouble)
        return y[:self.n], y[self.n], y[self.n + 1] - y[self.n]

    def ghosts(self, u: np.ndarray, xm, length) -> tuple[np.ndarray, np.ndarray]:
        """Ghost values (U_-2, U_-1, U_0) and (U_n+1, U_n+2, U_n+3) from (E:numeric_BC-/+).

        With h = U/L and d/dx = (1/L) d/dz, (E:numeric_BC-) reads
        U_zz = (2/x_-^2)(2 x_- L U_z - 3 L^2 U + 3 L^3),
        U_zzz = (6/x_-^3)(x_- L^2 U_z - 2 L^3 U + 2 L^4), U_zzzz = -nu L^6 / U.
        """
        d, nu = self.d_left, self.nu
        a, b = 2 / xm**2, 6 / xm**3
        rows = np.array([d[2] - a * (2 * xm * length * d[1] - 3 * length**2 * d[0]),
                         d[3] - b * (xm * length**2 * d[1] - 2 * length**3 * d[0]),
                         d[4]])
        pressure_l = -nu * length**6 / (self.ext_left @ u[:4])
        pressure_r = -nu * length**6 / (self.ext_right @ u[-4:])
        rhs_l = np.array([3 * a * length**3, 2 * b * length**4, pressure_l]) - rows[:, 3:] @ u[:3]
        left = _solve3(rows[:, :3], rhs_l)
        rhs_r = np.array([0 * pressure_r, 0 * pressure_r, pressure_r]) - self.right_inner @ u[-3:]
        return left, self.right_ghost_inv @ rhs_r

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """(E:NumEq1) with the flux (E:Qflux) and (E:NumEq2)."""
        n = self.n
        u, xm, length = self._state(y)
        left, right = self.ghosts(u, xm, length)
        v = np.concatenate((left, u, right))
        u5 = differences(v, self.gaps, self.widths)[4]  # U_zzzzz at the edges j+1/2, j = 0..n
        mobility = 1 / (3 * self.nu * length**8)
        dxm = -mobility * (self.d_left[0] @ v[:6]) ** 2 * u5[0]  # (E:NumEq2)
        dxp = -mobility * (self.d_right[0] @ v[-6:]) ** 2 * u5[-1]
        u_edge = v[3:n + 2] + self.theta * (v[4:n + 3] - v[3:n + 2])
        frame = (1 - self.z_edges) * dxm + self.z_edges * dxp
        flux = -(u_edge / length) * (mobility * u_edge**2 * u5[1:n] + frame)
        zero = np.zeros(1, dtype=flux.dtype)
        flux = np.concatenate((zero, flux, zero))  # no flux through the menisci: (E:KBC)
        f = np.concatenate((-np.diff(flux) / self.width, [dxm, dxp]))
        return f.astype(np.complex128 if np.iscomplexobj(f) else np.float64)

    def volume(self, y: np.ndarray) -> float:
        """Drop volume int U dz = int h dx, conserved by the scheme."""
        return float(self.width @ y[:self.n].astype(np.longdouble))

    def _jac_setup(self) -> None:
        """Column groups with disjoint row supports: interior U columns touch rows within 3
        (the seven-point stencil), the four U columns at each end and x_-, x_+ touch every row
        (through the meniscus speeds and L)."""
        n = self.n
        size = n + 2
        dense = [*range(4), *range(n - 4, n), n, n + 1]
        rows = [np.arange(size) for _ in dense]
        cols = [np.full(size, c) for c in dense]
        group_of = {c: k for k, c in enumerate(dense)}
        for c in range(4, n - 4):
            g = len(dense) + c % 7
            group_of[c] = g
            r = np.arange(c - 3, c + 4)
            rows.append(r)
            cols.append(np.full(r.size, c))
        self.jac_groups = np.zeros((len(dense) + 7, size))
        for c, g in group_of.items():
            self.jac_groups[g, c] = 1.0
        self.jac_rows, self.jac_cols = np.concatenate(rows), np.concatenate(cols)
        self.jac_pick = np.array([group_of[c] for c in self.jac_cols])

    def jac(self, t: float, y: np.ndarray) -> csc_matrix:
        """Sparse Jacobian by complex-step differentiation, one rhs per column group."""
        step = 1e-30
        parts = np.array([self.rhs(t, y + 1j * step * g).imag / step for g in self.jac_groups])
        vals = parts[self.jac_pick, self.jac_rows]
        return csc_matrix((vals, (self.jac_rows, self.jac_cols)), shape=(self.n + 2,) * 2)

    def extended(self, y: np.ndarray) -> np.ndarray:
        """Ghost and cell values v (long double)."""
        u, xm, length = self._state(y)
        left, right = self.ghosts(u, xm, length)
        return np.concatenate((left, u, right))

    def wanted_stretch(self, y: np.ndarray) -> float:
        """The stretching b whose front cells are RESOLVE/n of the front length scale
        h/|h_x| at x_+ (the gap closes linearly towards the front; b = 0 while that scale
        exceeds RESOLVE/n of the drop). It depends on the state, not on n, so grids at n and
        2n cells are one family."""
        v = self.extended(y)[-6:]
        length = y[self.n + 1] - y[self.n]
        slope = -float(self.d_right[1] @ v) / length  # -h_x L at the front, in z
        scale = float(self.d_right[0] @ v) / max(slope, 1e-300)  # (h/|h_x|)/L
        if RESOLVE * scale >= 1:
            return 0.0
        # front cell / uniform cell = b/(e^b - 1) = RESOLVE * scale
        return brentq(lambda b: b / np.expm1(b) - RESOLVE * scale, 1e-12, 700.0)

    def regrid(self, y: np.ndarray, stretch: float) -> tuple[Drop, np.ndarray]:
        """The same state on a grid of another stretching: U at the new centres from the cubic
        spline through the old ghost and cell values, scaled to keep the volume exactly."""
        new = Drop(self.n, float(self.nu), stretch)
        spline = CubicSpline(self.centres.astype(float), self.extended(y).astype(float))
        u = spline(new.centres[3:-3].astype(float))
        u *= self.volume(y) / float(new.width @ u)
        return new, np.concatenate((u, y[self.n:]))

    def gap_parts(self, y: np.ndarray) -> dict[str, float]:
        """Smallest half-gap in each part of 0 <= x <= 1: the drop (cells and menisci), the dry
        cubic (E:non-wetted) on (0, x_-), and the dry straight part on (x_+, 1), smallest at
        the free end when the strip slopes inwards there."""
        xp = y[self.n + 1]
        u, xm, length = self._state(y)
        left, right = self.ghosts(u, xm, length)
        vl, vr = np.concatenate((left, u[:3])), np.concatenate((u[-3:], right))
        hm, hm_x = self.d_left[0] @ vl / length, self.d_left[1] @ vl / length**2
        hp, hp_x = self.d_right[0] @ vr / length, self.d_right[1] @ vr / length**2
        # the cubic a r^3 + b r^2 + 1, r = x/x_-, has its turning point at r = -2b/(3a)
        a, b = xm * hm_x - 2 * hm + 2, 3 * hm - xm * hm_x - 3
        r = -2 * b / (3 * a) if a != 0 else 0
        clamped = min(1, hm, a * r**3 + b * r**2 + 1) if 0 < r < 1 else min(1, hm)
        return {"drop": float(min(u.min() / length, hm, hp)), "clamped side": float(clamped),
                "free end": float(min(hp, hp + (1 - xp) * hp_x))}

    def min_gap(self, y: np.ndarray) -> float:
        """Smallest half-gap on 0 <= x <= 1."""
        return min(self.gap_parts(y).values())


@dataclass
class Outcome:
    """One run: touched (min gap reached TOUCH_GAP), left (x_+ reached 1), or neither (T_END);
    `where` is the part of the strip with the smallest gap at the end."""

    nu: float
    cells: int
    touched: bool
    left: bool
    t: float
    min_gap: float
    where: str
    volume_drift: float
    steps: int
    final_stretch: float
    wall: float = 0.0


def run(nu: float, volume: float, x_plus0: float, cells: int, rtol: float = RTOL,
        atol: float = ATOL) -> Outcome:
    """From h = 1 (E:IC) until the walls touch, x_+ = 1, or T_END, regridding (and restarting
    the integrator) whenever the wanted stretching has grown by STRETCH_STEP: a grid fine at
    the front only once the gap there is small keeps the stiffness, ~h^3/dz^6, bounded."""
    drop = Drop(cells, nu, 0.0)
    y = np.concatenate((np.full(cells, volume), [x_plus0 - volume, x_plus0]))
    t, steps, gap = 0.0, 0, 1.0

    def touch(t: float, y: np.ndarray) -> float:
        return drop.min_gap(y) - TOUCH_GAP

    def leave(t: float, y: np.ndarray) -> float:
        return y[cells + 1] - 1.0

    def refine(t: float, y: np.ndarray) -> float:
        return drop.wanted_stretch(y) - drop.stretch - STRETCH_STEP

    for event in (touch, leave, refine):
        event.terminal = True
    touch.direction, leave.direction, refine.direction = -1, 1, 1
    while True:
        sol = solve_ivp(drop.rhs, (t, T_END), y, method="BDF", rtol=rtol, atol=atol,
                        jac=drop.jac, events=(touch, leave, refine))
        if sol.status < 0:
            raise RuntimeError(f"nu={nu} V={volume} x+={x_plus0} n={cells}: {sol.message}")
        t, y, steps = sol.t[-1], sol.y[:, -1], steps + sol.t.size
        gap = min(gap, *(drop.min_gap(sol.y[:, k]) for k in range(sol.y.shape[1])))
        if sol.status == 0 or sol.t_events[2].size == 0:
            break
        drop, y = drop.regrid(y, drop.wanted_stretch(y))
    parts = drop.gap_parts(y)
    return Outcome(nu, cells, sol.t_events[0].size > 0, sol.t_events[1].size > 0, t, gap,
                   min(parts, key=parts.get), drop.volume(y) - volume, steps, drop.stretch)


def richardson(coarse: float, fine: float) -> float:
    """Extrapolate from n and 2n cells for an error ~ n^-2."""
    return fine + (fine - coarse) / 3


def resolutions(volume: float, cells: int) -> tuple[int, int]:
    """(n, 2n) with 2n = 2 cells, but at most MAX_CELLS_PER_VOLUME V_hat: the Newton matrix of
    BDF, factorised in double precision, loses ~ eps h lambda_max ~ (n/V_hat)^6 of relative
    accuracy, and beyond that bound the integrator stalls on its Newton iterations."""
    fine = min(2 * cells, 2 * int(MAX_CELLS_PER_VOLUME * volume / 2))
    return fine // 2, fine


def bisect(volume: float, x_plus0: float, cells: int, low: float, high: float,
           width: float) -> tuple[float, float, Outcome, Outcome]:
    """Bisect the touching threshold in nu: `low` must not touch and `high` must touch; a
    bracket end that fails is moved out by its distance to the other end."""
    below, above = run(low, volume, x_plus0, cells), run(high, volume, x_plus0, cells)
    while below.touched:
        low, high, above = low - (high - low), low, below
        below = run(low, volume, x_plus0, cells)
    while not above.touched:
        low, high, below = high, high + (high - low), above
        above = run(high, volume, x_plus0, cells)
    while high - low > width:
        mid = run(0.5 * (low + high), volume, x_plus0, cells)
        if mid.touched:
            high, above = mid.nu, mid
        else:
            low, below = mid.nu, mid
    return low, high, below, above


def threshold_case(volume: float, x_plus0: float, cells: int, width: float) -> list[dict]:
    """Thresholds at n and 2n cells (resolutions()), bisected from [7.5, 10.5] at n and from
    the n bracket widened by 0.02 each side at 2n (both ends checked, moved out if they
    fail), and their Richardson extrapolation."""
    rows, low, high = [], 7.5, 10.5
    for k, n in enumerate(resolutions(volume, cells)):
        if k:
            low, high = low - 0.02, high + 0.02
        t0 = time.time()
        low, high, below, above = bisect(volume, x_plus0, n, low, high, width)
        rows.append({"volume": volume, "x_plus": x_plus0, "cells": n, "threshold_low": low,
                     "threshold_high": high, "gap_at_low": below.min_gap, "t_at_low": below.t,
                     "t_at_high": above.t, "touch_at": above.where,
                     "volume_drift": max(abs(below.volume_drift), abs(above.volume_drift)),
                     "wall": time.time() - t0})
    mids = [0.5 * (r["threshold_low"] + r["threshold_high"]) for r in rows]
    for r in rows:
        r["threshold_extrapolated"] = richardson(*mids)
        # from the bracket half-widths, weighted as in richardson()
        widths = [q["threshold_high"] - q["threshold_low"] for q in rows]
        r["extrapolation_bracket_error"] = (4 * widths[1] + widths[0]) / 6
    return rows


def time_to_leave(nu: float, volume: float, x_plus0: float, cells: int) -> Outcome:
    """One run, timed (for the convergence checks)."""
    t0 = time.time()
    out = run(nu, volume, x_plus0, cells)
    out.wall = time.time() - t0
    return out


def report_convergence(title: str, outs: list[Outcome], reference: tuple[float, float] | None
                       ) -> None:
    """Observed orders and Richardson values of t (x_+ = 1) and the smallest gap."""
    print(title)
    for o in outs:
        print(f"  n={o.cells:4d}  t={o.t:.9f}  min gap={o.min_gap:.7f} ({o.where})  "
              f"left={o.left}  volume drift={o.volume_drift:+.1e}  steps={o.steps}  "
              f"final stretch={o.final_stretch:.1f}  {o.wall:.1f} s")
    for name in ("t", "min_gap"):
        vals = [getattr(o, name) for o in outs]
        for k in range(len(vals) - 2):
            a, b, c = vals[k:k + 3]
            print(f"  {name}: n={outs[k].cells}..{outs[k + 2].cells} observed order "
                  f"{math.log2(abs((a - b) / (b - c))):.2f}")
        print(f"  {name}: Richardson (n={outs[-2].cells},{outs[-1].cells}) "
              f"{richardson(vals[-2], vals[-1]):.7f}")
    if reference:
        print(f"  framework: t={reference[0]:.7f}  min gap={reference[1]:.7f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cells", type=int, default=200,
                        help="coarse cell count n (fine: 2n; see resolutions())")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--width", type=float, default=0.002, help="final bracket width in nu")
    parser.add_argument("--convergence", type=int, nargs="*", default=[50, 100, 200, 400],
                        help="cell counts of the convergence study (none to skip)")
    parser.add_argument("--out", type=Path,
                        default=Path("tests/benchmarks/results/independent_thresholds.csv"))
    args = parser.parse_args()
    start = time.time()
    with ProcessPoolExecutor(args.jobs) as pool:
        cases = [pool.submit(threshold_case, v, xp, args.cells, args.width) for v, xp in FRAMEWORK]
        study = [pool.submit(time_to_leave, 5.0, 0.3, 0.7, n) for n in args.convergence]
        check = [pool.submit(time_to_leave, 7.9, 0.5, 0.6, n)
                 for n in (args.cells // 2, *resolutions(0.5, args.cells))]
        if study:
            report_convergence("convergence: nu=5, V=0.3, x_+(0)=0.7 (time to x_+ = 1)",
                               [f.result() for f in study], None)
        report_convergence("check: nu=7.9, V=0.5, x_+(0)=0.6", [f.result() for f in check],
                           (0.7712394, 0.0049629))
        rows = [r for f in cases for r in f.result()]
    fields = ["volume", "x_plus", "cells", "threshold_low", "threshold_high",
              "threshold_extrapolated", "extrapolation_bracket_error", "gap_at_low",
              "t_at_low", "t_at_high", "touch_at", "volume_drift", "wall"]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as fh:
        fh.write("# command: python " + " ".join(sys.argv) + "\n")
        writer = csv.DictWriter(fh, fields)
        writer.writeheader()
        writer.writerows(rows)
    print(f"\n{'V':>4} {'x+0':>4} {'n':>4} {'bracket (no touch, touch)':>20} {'mid':>7} "
          f"{'Richardson':>15} {'framework':>9} {'diff':>7}  touch at")
    for coarse, fine in zip(rows[::2], rows[1::2], strict=True):
        ref = FRAMEWORK[(coarse["volume"], coarse["x_plus"])]
        for r in (coarse, fine):
            mid = 0.5 * (r["threshold_low"] + r["threshold_high"])
            extrap = (f"{r['threshold_extrapolated']:8.4f}+-{r['extrapolation_bracket_error']:.4f}"
                      f" {ref:9.4f} {r['threshold_extrapolated'] - ref:+7.4f}" if r is fine
                      else f"{'':>33}")
            print(f"{r['volume']:4.1f} {r['x_plus']:4.1f} {r['cells']:4d} "
                  f"[{r['threshold_low']:.4f}, {r['threshold_high']:.4f}] {mid:7.4f} "
                  f"{extrap}  {r['touch_at']}")
    print(f"total wall time {time.time() - start:.0f} s")


if __name__ == "__main__":
    main()
