"""Properties of the physics, proved over many runs with hypothesis.

Each property is checked against something the code does not compute itself: a
conservation law, a symmetry, or a limit from the supplement (section "Asymptotics for
small droplets", eqs. for x_+(t) and t_X; section "The doubly clamped state"). Every
failing example prints its scene (``note``), so it can be rerun with ``bendoframe run``.

Simulations cost ~0.3-2 s each, so the strategies draw small grids (20-30 cells) and a
loose tolerance (rtol = 1e-5), and keep to the parameter range where the scheme is
resolved in double precision (see :func:`roundoff_ratio` and ``docs/stability.md``).
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, note
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline
from strategies import SIMULATIONS, geometries, signed_nu, supports

import bendoframe as bf
from bendoframe.host.manager import default_plugins

RTOL = 1e-5
ENDS = {bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH, bf.Status.REACHED_X0,
        bf.Status.EQUILIBRIUM, bf.Status.T_END, bf.Status.FAILED}


#: The scheme's variants these properties were established with (docs/stability.md, "The
#: scheme's variants"): zero flux at the meniscus faces (the volume an invariant of the
#: ODEs), and the evaluation kept to the cells' round-off, which ``roundoff_ratio`` measures.
VARIANTS = {"boundary_flux": "conservative", "fifth_differences": "successive", "meniscus_closure": "centred"}


def make_scene(nu: float, volume: float, x_plus: float, cells: int = 24, t_end: float = 200.0,
               support: str = "clamped-free", geometry: Any = "parallel", rtol: float = RTOL) -> dict:
    return {
        "channel": {"support": support, "geometry": geometry},
        "drop": {"volume": volume, "x_plus": x_plus},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": {"name": "finite-volume", "cells": cells, **VARIANTS}, "rtol": rtol, "atol": 1e-9},
        "run": {"t_end": t_end},
    }


def run(scene: dict) -> bf.Result:
    """Run ``scene``, printing it (on failure) so that the example can be rerun."""
    note(f"scene: {json.dumps(scene)}")
    result = bf.run_scene(bf.validate(scene))
    note(f"ended: {result.status.value} {result.message} at t={result.t[-1]:.6g}")
    return result


def roundoff_ratio(nu: float, volume: float, cells: int, x_plus: float) -> float:
    """Round-off noise in dx_+/dt over the small-drop speed |nu| V X^2 / 6 (an estimate).

    The kinematic condition (S30) differentiates U = l h five times over cells of width
    l / n: one ulp of U (~1e-16 l) moves dx_+/dt by ~6e-17 (n / l)^5 (5 / |nu|), measured
    by perturbing U at random by one ulp (``docs/stability.md``). Above ~1e-2 the
    integrator's steps collapse; the properties keep to runs well inside that.
    """
    noise = 5.7e-17 * (cells / volume) ** 5 * 5.0 / abs(nu)
    return noise / (abs(nu) * volume * x_plus**2 / 6.0)


def assert_finite(result: bf.Result) -> None:
    for name in ("t", "x_minus", "x_plus", "volume", "min_gap"):
        assert np.all(np.isfinite(getattr(result, name))), f"{name} holds NaN or inf"


# -- volume -------------------------------------------------------------------------------------


@SIMULATIONS
@given(
    support=supports,
    geometry=geometries,
    nu=signed_nu,
    volume=st.floats(0.15, 0.5),
    x_plus=st.floats(0.3, 0.95),
    cells=st.integers(20, 30),
)
def test_volume_is_conserved_however_the_run_ends(support, geometry, nu, volume, x_plus, cells):
    """The drop volume (eq. S21: the integral of h over the drop) is invariant."""
    assume(x_plus > volume + 0.01)
    assume(roundoff_ratio(nu, volume, cells, x_plus) < 1e-2)
    result = run(make_scene(nu, volume, x_plus, cells, t_end=20.0, support=support, geometry=geometry))
    assert result.status in ENDS
    assert_finite(result)
    # The conservative flux makes dz * sum(U) a linear invariant of the ODEs, which BDF
    # keeps up to round-off in its Newton updates: measured <= 1e-11 over a few hundred
    # steps in this range; 1e-9 leaves a factor 100 for the accumulation of round-off.
    assert result.volume_drift < 1e-9, f"volume drift {result.volume_drift:.3g}"


# -- direction and monotonicity -----------------------------------------------------------------


@SIMULATIONS
@given(nu=signed_nu, volume=st.floats(0.1, 0.5), x_plus=st.floats(0.25, 0.9), cells=st.integers(20, 30))
def test_a_drop_moves_toward_the_free_end_whatever_the_sign_of_nu(nu, volume, x_plus, cells):
    """Bendotaxis: toward the free end for wetting and non-wetting drops alike.

    Monotonicity: the meniscus that leads the motion never moves back. For a wetting drop
    (nu > 0) the walls close, the drop lengthens and x_+ never decreases. For a
    non-wetting drop (nu < 0) the walls open and the drop shortens first (volume is
    conserved), so x_+ retreats at the start while x_- never decreases: the issue's
    "x_+(t) is non-decreasing" holds for nu > 0 only.
    """
    assume(x_plus > volume + 0.01)
    assume(roundoff_ratio(nu, volume, cells, x_plus) < 1e-2)
    result = run(make_scene(nu, volume, x_plus, cells))
    assert_finite(result)
    # closing walls can touch before the drop leaves; opening ones cannot
    allowed = {bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH} if nu > 0 else {bf.Status.REACHED_X1}
    assert result.status in allowed, result.message
    middle = 0.5 * (result.x_minus + result.x_plus)
    assert middle[-1] > middle[0], "the drop's middle did not move toward the free end"
    leading = result.x_plus if nu > 0 else result.x_minus
    # The sixth-order relaxation of the first ~1e-3 time units has an oscillatory kernel
    # (no maximum principle), so the leading meniscus can wiggle back by ~1e-7 while the
    # walls first bend (measured: 8.7e-8 for nu = 2, V = 0.22, x_+(0) = 0.5). 1e-6 allows
    # that and still catches real backward motion: x_+ of a non-wetting drop retreats by
    # 2e-4 to 6e-3 in this range.
    assert np.diff(leading).min() >= -1e-6, "the leading meniscus moved back"
    length = result.x_plus - result.x_minus
    if nu > 0:
        assert length.min() >= volume * (1 - 1e-9)  # walls closed: h <= 1, so l >= V
    else:
        assert length.max() <= volume * (1 + 1e-9)  # walls opened: h >= 1, so l <= V


# -- mirror symmetry of a doubly clamped strip ----------------------------------------------------


def _support_registered(name: str) -> bool:
    return name in default_plugins()["support"]


@pytest.mark.skipif(not _support_registered("clamped-clamped"),
                    reason="the clamped-clamped support (plugins/clamped_clamped.py) is not registered yet")
@SIMULATIONS
@given(nu=signed_nu, volume=st.floats(0.15, 0.4), offset=st.floats(0.05, 0.3), cells=st.integers(20, 30))
def test_clamped_clamped_runs_from_mirror_positions_are_mirror_images(nu, volume, offset, cells):
    """Both ends clamped: the problem is symmetric under x -> 1 - x, so a drop started at
    x_+(0) = a and one started with x_-(0) = 1 - a move as mirror images,
    x_-'(t) = 1 - x_+(t), and both settle at the centre (supplement, "doubly clamped state")."""
    a = 0.5 + volume / 2 + offset * (1 - volume)  # off centre toward x = 1, still inside
    assume(a < 0.995)
    assume(roundoff_ratio(nu, volume, cells, a) < 1e-2)
    # up to t = 50: long enough for a visible drift, the doubly clamped decay time being
    # t_0 = 48 / (|nu| V) (supplement), between 12 and 320 here
    right = run(make_scene(nu, volume, a, cells, t_end=50.0, support="clamped-clamped"))
    left = run(make_scene(nu, volume, 1.0 - a + volume, cells, t_end=50.0, support="clamped-clamped"))
    for result in (right, left):
        assert result.status in {bf.Status.T_END, bf.Status.EQUILIBRIUM}, result.message
        assert_finite(result)
    t_common = min(right.t[-1], left.t[-1])
    # through the positions alone: the recorded speeds of these slow drifts (~1e-4) are
    # fifth differences of the cells and carry their round-off, up to ~1e-3 at 20-30 cells
    # (docs/stability.md), which a Hermite spline would turn into errors of 1e-3 in x
    spline = CubicSpline(right.t, right.x_plus)
    keep = left.t <= t_common
    mirrored = 1.0 - left.x_minus[keep]
    # two independent runs, each with error ~ rtol (1e-5) relative on positions ~0.5-1; the
    # dynamics contract toward the centre, so errors do not grow, but each run's Newton
    # iterations stop at their own tolerance, so the two errors are independent and add:
    # measured up to 4e-5 (nu = -16.6, V = 0.21, 30 cells; each run within 4e-5 of an
    # rtol 1e-9 reference, and those two mirror each other to 1e-6); 5e-4 is 50 rtol
    np.testing.assert_allclose(spline(left.t[keep]), mirrored, atol=5e-4, rtol=0,
                               err_msg="the mirror-image runs differ")
    # the drift is toward the centre and never past it (the sign of f_c, supplement); the
    # drop's middle is not monotone, since the drop's lengthening or shortening while the
    # walls first bend is not symmetric about it
    centre = 0.5 * (right.x_minus + right.x_plus)
    assert centre[-1] < centre[0], "the drop did not drift toward the centre"
    assert centre.min() > 0.5 - 1e-4, "the drop overshot the centre"  # 1e-4: the mirror tolerance


# -- limits from the supplement (deterministic: the values are compared across runs) -----------


def t07(nu: float, volume: float, cells: int = 8, rtol: float = RTOL) -> float:
    result = bf.run_scene(bf.validate(make_scene(nu, volume, 0.7, cells, t_end=1e7, rtol=rtol)))
    assert result.status == bf.Status.REACHED_X1, (nu, volume, result.message)
    assert result.volume_drift < 1e-6
    return result.t_X(0.7)


@pytest.fixture(scope="module")
def rigid_limit() -> dict[float, float]:
    """|nu| t_0.7 for nu = +-0.1, +-0.01, +-0.001 (V = 0.3, 8 cells: the limit's existence
    and rate do not depend on the grid)."""
    return {nu: abs(nu) * t07(nu, 0.3, rtol=1e-6) for nu in (0.1, -0.1, 0.01, -0.01, 0.001, -0.001)}


def test_the_speed_vanishes_continuously_in_the_rigid_limit(rigid_limit):
    """As nu -> 0 the deflection is linear in nu, the pressure difference across the drop
    is O(nu^2) and the speed O(|nu|) (eq. S: dx_+/dt = -(nu/|nu|) eps/3 f_x): t_0.7 grows
    like 1/|nu|, |nu| t_0.7 tends to a constant, and the first correction is O(nu)."""
    c = rigid_limit
    assert all(np.isfinite(v) and v > 0 for v in c.values())
    for sign in (1.0, -1.0):
        coarse = abs(c[0.1 * sign] - c[0.01 * sign])
        fine = abs(c[0.01 * sign] - c[0.001 * sign])
        # a correction linear in nu shrinks tenfold per decade; 0.2 allows for O(nu^2)
        assert fine < 0.2 * coarse, (sign, coarse, fine)
    # the two signs approach the same limit, their gap linear in nu (0.1 per decade)
    gaps = [abs(c[nu] - c[-nu]) for nu in (0.1, 0.01, 0.001)]
    assert gaps[1] < 0.2 * gaps[0] and gaps[2] < 0.2 * gaps[1], gaps


@pytest.fixture(scope="module")
def small_drops() -> dict[tuple[float, float], float]:
    """The arrival time rescaled by the supplement's small-drop result,
    r = t_0.7 / t_X with t_X = 6 (1 - X) / (|nu| V X) (eq. S-asy), for nu = +-4 and
    V = 0.03, 0.06 (8 cells: t_0.7 changes by < 2e-4 relative from 8 to 16 cells here)."""
    out = {}
    for nu in (4.0, -4.0):
        for volume in (0.03, 0.06):
            t_asym = 6 * (1 - 0.7) / (abs(nu) * volume * 0.7)
            out[(nu, volume)] = t07(nu, volume) / t_asym
    return out


def test_small_drops_collapse_onto_the_asymptotic_law(small_drops):
    """Time rescaled by |nu| V: r -> 1 as V -> 0, with an O(V) error (the asymptotics
    neglect O(eps^2) terms, eps ~ nu V, and the drop length change)."""
    for nu in (4.0, -4.0):
        err_big, err_small = small_drops[(nu, 0.06)] - 1.0, small_drops[(nu, 0.03)] - 1.0
        assert abs(err_big) < 0.3, (nu, err_big)  # within 30 % at V = 0.06 (|nu| V = 0.24)
        # first order in V: halving V halves the error; [0.35, 0.65] allows O(V^2)
        assert 0.35 < err_small / err_big < 0.65, (nu, err_small, err_big)


def test_nu_and_minus_nu_have_the_same_speed_to_leading_order(small_drops):
    """Wetting closes and non-wetting opens the channel, but the drop speed depends on
    |nu| only at leading order (dx_+/dt = |nu| V x_+^2 / 6): t_0.7(nu) / t_0.7(-nu) -> 1,
    with a gap linear in V."""
    gap_big = small_drops[(4.0, 0.06)] - small_drops[(-4.0, 0.06)]
    gap_small = small_drops[(4.0, 0.03)] - small_drops[(-4.0, 0.03)]
    assert 0.35 < gap_small / gap_big < 0.65, (gap_small, gap_big)
