"""Numerically hard corners of parameter space: each runs to a clean named status.

Every case ends with a named status (no exception), keeps every recorded number finite
and its volume drift under 1e-6, and is checked against something independent: an
asymptotic law of the supplement, a grid-convergence order, a boundary condition or a
symmetry. Where the scheme cannot be made stable in double precision (tiny drops, very
fine grids), the test pins down *how* it ends: ``failed`` with the solver's message,
quickly and, where the round-off allows (V = 0.01), on the physical path up to then.
``docs/stability.md`` explains each limit and lists the measured steps, wall times and
drifts. The near-rigid case (|nu| = 1e-4) can be made stable, and was; its test fails
while the regression described there is open.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings

DRIFT = 1e-6  # the bound on the relative volume drift
#: The scheme's variants for hard cases (docs/stability.md, "The scheme's variants"): zero
#: flux through the meniscus faces keeps the volume to round-off (the supplement's face
#: average leaks O(dz^2), past DRIFT), and successive fifth differences keep the cells' own
#: round-off, which the short drops here need.
ROBUST = {"boundary_flux": "conservative", "fifth_differences": "successive"}


def scene(nu: float = 5.0, volume: float = 0.3, x_plus: float = 0.7, cells: int = 30,
          rtol: float = 1e-5, t_end: float = 1e7, support: str = "clamped-free", **run) -> dict:
    return {
        "channel": {"support": support},
        "drop": {"volume": volume, "x_plus": x_plus},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": {"name": "finite-volume", "cells": cells, **ROBUST}, "rtol": rtol, "atol": 1e-9},
        "run": {"t_end": t_end, **run},
    }


def run(data: dict) -> bf.Result:
    result = bf.run_scene(bf.validate(data))
    for name in ("t", "x_minus", "x_plus", "dx_plus", "volume", "min_gap", "min_gap_x"):
        assert np.all(np.isfinite(getattr(result, name))), f"{name} is not finite: {json.dumps(data)}"
    assert result.volume_drift < DRIFT, f"drift {result.volume_drift:.3g}: {json.dumps(data)}"
    return result


def integrate_unchecked(data: dict, **options):
    """Integrate a scene's finite-volume system directly, past the scheme's refusal of
    settings beyond its round-off floor: how the scheme itself behaves there."""
    cells = data["numerics"]["discretiser"]["cells"]
    system = (default_plugins()["discretiser"].create("finite-volume", {"cells": cells, **ROBUST})
              .build(bf.build_model(bf.validate(data))))
    return integrate(system, RunSettings(t_end=data["run"]["t_end"], rtol=data["numerics"]["rtol"], atol=1e-9, max_steps=100_000, max_volume_drift=DRIFT), **options)


def small_drop_x_plus(t: np.ndarray, nu: float, volume: float, x0: float) -> np.ndarray:
    """x_+(t) = 6 X / (6 - |nu| V X t): the supplement's small-drop law."""
    return 6 * x0 / (6 - abs(nu) * volume * x0 * t)


# -- tiny drops: beyond double precision with this scheme -------------------------------------


@pytest.mark.parametrize("volume, cells", [(0.005, 8), (0.01, 8), (0.01, 30)])
def test_tiny_drops_are_refused_before_a_run(volume, cells):
    """V = 0.005, 0.01: one ulp of U moves dx_+/dt by 5 to 5000 times the drop's speed
    (docs/stability.md). Run, they failed after thousands of collapsing steps or drifted
    in volume; the scheme now refuses them, naming the field and the remedy."""
    with pytest.raises(bf.SceneError, match=r"^numerics\.discretiser\.cells = .*spectral-pressure"):
        bf.run_scene(bf.validate(scene(volume=volume, cells=cells)))


def test_a_tiny_drop_moves_at_the_small_drop_speed_until_it_fails():
    """V = 0.01: after the start-up (the walls bend within t ~ 1e-6, x_+ jumps by ~3e-5)
    x_+ advances at dx_+/dt = |nu| V x_+^2 / 6 (supplement) until the run fails.

    Not for V = 0.005: there one ulp of U moves dx_+/dt by ~400 times the drop's speed
    (``docs/stability.md``), and the path before the failure is ~25 % off the law."""
    traj = integrate_unchecked(scene(volume=0.01, cells=8))
    t, x_plus = np.array(traj.t), np.array(traj.x_plus)
    started = np.searchsorted(t, 1e-4)
    assert t[-1] > 10 * t[started], "failed before the start-up was over"
    moved = x_plus[-1] - x_plus[started]
    predicted = (small_drop_x_plus(t[-1] - t[started], 5.0, 0.01, x_plus[started])
                 - x_plus[started])
    # the asymptotic law's relative error is O(|nu| V) = 5 % here: 10 % is a real check
    assert moved == pytest.approx(predicted, rel=0.1), (moved, predicted)


# -- a drop against the clamp ----------------------------------------------------------------


def test_a_drop_starting_against_the_clamp():
    """x_-(0) = 1e-3: the dry-region conditions at x_- carry 1/x_-^2 and 1/x_-^3 (S22).
    The clamp conditions h(0) = 1, h_x(0) = 0 must still hold, and the drop must leave."""
    result = run(scene(x_plus=0.301, t_end=20.0, profiles=5, profile_points=401))
    assert result.status == bf.Status.REACHED_X1
    assert result.x_minus.min() > 0.0  # never pulled into the clamp
    assert result.x_minus[-1] > result.x_minus[0]
    h, x = result.profile_h, result.profile_x
    assert h.shape[0] >= 4  # profiles at t = 0, 5, 10, 15 (the drop leaves at t ~ 19.4)
    # the clamp: h(0) = 1 exactly (a cubic matched to the meniscus values, S22)...
    np.testing.assert_allclose(h[:, 0], 1.0, atol=1e-12)
    # ...and zero slope: a one-sided difference over dx = 1/400 is O(dx) h_xx ~ 1e-3
    slope = (h[:, 1] - h[:, 0]) / (x[1] - x[0])
    assert np.all(np.abs(slope) < 5e-3), slope


# -- strong bendability ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def strongly_wetting():
    """nu = 50 at 20, 40 and 80 cells: the free ends close and touch."""
    return {n: run(scene(nu=50.0, cells=n)) for n in (20, 40, 80)}


def test_strongly_wetting_drop_makes_the_free_ends_touch(strongly_wetting):
    for cells, result in strongly_wetting.items():
        assert result.status == bf.Status.WALLS_TOUCH, cells
        summary = result.summary()
        # reported with the time and the position: the touch is the run's last state
        assert summary["min_gap_t"] == pytest.approx(result.t[-1])
        assert summary["min_gap"] == pytest.approx(1e-3, abs=1e-9)  # the scene's touch_gap
        # the strips close at their free ends, x = 1, beyond the drop (cubic dry region)
        assert summary["min_gap_x"] == pytest.approx(1.0)
        assert result.x_plus[-1] < 1.0
        assert result.x_plus[-1] > result.x_plus[0]  # it was moving toward the free end


def test_the_touch_time_converges_at_second_order(strongly_wetting):
    """The scheme is second order in dz: successive differences of t_touch shrink ~4x."""
    t = {n: r.t[-1] for n, r in strongly_wetting.items()}
    ratio = (t[20] - t[40]) / (t[40] - t[80])
    assert 3.0 < ratio < 5.5, t  # 2^2 = 4; the range allows the next term, O(dz^3)


def test_strongly_non_wetting_drop_reaches_the_free_end():
    """nu = -50: the walls open (h > 1), the drop shortens and still leaves by x = 1."""
    result = run(scene(nu=-50.0))
    assert result.status == bf.Status.REACHED_X1
    length = result.x_plus - result.x_minus
    assert length.max() <= 0.3 + 1e-12 and length[-1] < 0.3  # volume: h > 1 means l < V
    assert result.x_minus[-1] > result.x_minus[0]


# -- near-rigid walls --------------------------------------------------------------------------


@pytest.mark.parametrize("nu", [1e-4, -1e-4])
def test_near_rigid_walls(nu):
    """|nu| = 1e-4: the deflection is ~1e-5 of the gap, and the motion ~1e5 times slower
    than for nu ~ 1. At 8 cells and rtol = 1e-6 the run is clean; the rigid limit says
    |nu| t_0.7 -> 12.84 for V = 0.3 (tests/physics/test_properties.py measures the limit from
    nu = 1e-1 .. 1e-3, converging linearly in nu, so nu = 1e-4 must sit within ~1e-3)."""
    result = run(scene(nu=nu, cells=8, rtol=1e-6))
    # the steps reach ~1e3 here, and the volume is kept only because the integrator
    # restores it after each step (docs/stability.md, "Near-rigid walls")
    assert result.status == bf.Status.REACHED_X1, f"{result.status.value}: {result.message}"
    limit = {True: 12.8413, False: 12.8436}[nu > 0]  # |nu| t_0.7 at nu = +-1e-3, 8 cells
    # the nu -> 0 correction is ~0.1 per unit nu (12.73 at 0.1, 12.83 at 0.01) and the
    # run's own tolerance error ~1e-4 relative: 2e-3 relative covers both with margin
    assert abs(nu) * result.t_X(0.7) == pytest.approx(limit, rel=2e-3)


# -- a long doubly clamped run ---------------------------------------------------------------


def _clamped_clamped_trajectory(x_plus: float, t_end: float = 1e4):
    data = scene(volume=0.3, x_plus=x_plus, cells=20, support="clamped-clamped")
    system = (default_plugins()["discretiser"].create("finite-volume", {"cells": 20, **ROBUST})
              .build(bf.build_model(bf.validate(data))))
    # rest is not watched: the run's equilibrium event would stop it long before t = 1e4
    traj = integrate(system, RunSettings(t_end=t_end, rtol=1e-5, atol=1e-9, rest_speed=None))
    t = np.array(traj.t)
    middle = 0.5 * (np.array(traj.x_minus) + np.array(traj.x_plus))
    volume = np.array(traj.volume)
    assert np.all(np.isfinite(middle)) and np.all(np.isfinite(volume))
    assert np.max(np.abs(volume / volume[0] - 1)) < DRIFT
    return traj, t, middle


needs_clamped_clamped = pytest.mark.skipif(
    "clamped-clamped" not in default_plugins()["support"],
    reason="the clamped-clamped support (plugins/clamped_clamped.py) is not registered yet",
)


@needs_clamped_clamped
def test_doubly_clamped_drop_at_the_centre_stays_there_to_t_1e4():
    """At the centre the drop is in equilibrium (f_c(1/2) = 0, supplement): to t = 1e4 it
    must not drift and the solver must not slowly blow up (few, growing steps)."""
    traj, t, middle = _clamped_clamped_trajectory(0.65)
    assert traj.status == bf.Status.T_END and t[-1] == pytest.approx(1e4)
    # rtol 1e-5 on positions ~0.5 with the symmetric start: measured 1.5e-8
    assert np.max(np.abs(middle - 0.5)) < 1e-6
    assert traj.stats["steps"] < 200  # measured 46: steps grow as the state settles


@needs_clamped_clamped
def test_doubly_clamped_drop_relaxes_to_the_centre_at_the_predicted_rate():
    """Off centre, the drop drifts to x = 1/2 like exp(-t / t_0), t_0 = 48 / (|nu| V)
    (supplement; 32 for nu = 5, V = 0.3), and then stays there to t = 1e4."""
    traj, t, middle = _clamped_clamped_trajectory(0.8)
    assert traj.status == bf.Status.T_END
    distance = np.abs(middle - 0.5)
    assert distance[-1] < 1e-6
    late = (t > 100) & (t < 300)
    rate = -np.polyfit(t[late], np.log(distance[late]), 1)[0]
    # the small-drop rate |nu| V / 48 has an O(V) error at V = 0.3 (measured t_0 ~ 36-40)
    assert rate == pytest.approx(5.0 * 0.3 / 48, rel=0.35), 1 / rate


# -- grids -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def coarse_grids():
    return {n: run(scene(cells=n)) for n in (8, 16, 32)}


def test_the_coarsest_grid_runs_and_the_scheme_is_second_order(coarse_grids):
    """8 cells (the discretiser's minimum) reaches the end, and t_0.7 from 8, 16, 32 cells
    converges at second order (the supplement's centred differences, O(dz^2))."""
    assert default_plugins()["discretiser"].get("finite-volume").resolution_range()[0] == 8
    t = {n: r.t_X(0.7) for n, r in coarse_grids.items()}
    assert all(r.status == bf.Status.REACHED_X1 for r in coarse_grids.values())
    order = np.log2((t[8] - t[16]) / (t[16] - t[32]))
    assert 1.6 < order < 2.6, t  # 2 expected; 8 cells is barely asymptotic


def test_a_1600_cell_grid_is_refused_before_a_run():
    """1600 cells: one ulp of U moves dx_+/dt by ~300, 2500 times the drop's speed, and the
    steps collapsed to ~1e-8 until numerics.max_steps (docs/stability.md). The predicted
    floor refuses it, with the most cells the scheme resolves at this drop."""
    with pytest.raises(bf.SceneError, match=r"^numerics\.discretiser\.cells = 1600: .*use at most \d+ cells"):
        bf.run_scene(bf.validate(scene(cells=1600, rtol=1e-6)))


# -- what to use instead for tiny drops ------------------------------------------------------

needs_point_force = pytest.mark.skipif(
    "point-force" not in default_plugins()["discretiser"],
    reason="the point-force discretiser (plugins/point_force) is not registered",
)


@needs_point_force
@pytest.mark.parametrize("volume", [0.005, 0.01])
def test_tiny_drops_run_with_the_point_force_model(volume):
    """Below the finite-volume envelope the supplement's small-drop model is the tool:
    it must give t_X = 6 (1 - X) / (|nu| V X) (eq. S-asy) to the integrator's tolerance."""
    data = scene(volume=volume, cells=8, rtol=1e-8)
    data["numerics"]["discretiser"] = "point-force"
    result = run(data)
    assert result.status == bf.Status.REACHED_X1
    assert result.t_X(0.7) == pytest.approx(6 * 0.3 / (5.0 * volume * 0.7), rel=1e-5)


@needs_point_force
def test_the_two_models_meet_where_both_are_resolved():
    """At V = 0.03 the finite-volume scheme is still resolved (8 cells): it and the
    point-force model differ by the asymptotics' own O(|nu| V) = 15 % at most."""
    finite_volume = run(scene(volume=0.03, cells=8)).t_X(0.7)
    data = scene(volume=0.03, cells=8, rtol=1e-8)
    data["numerics"]["discretiser"] = "point-force"
    point_force = run(data).t_X(0.7)
    assert finite_volume == pytest.approx(point_force, rel=5.0 * 0.03)  # measured 2.6 %


def test_the_volume_guard_keeps_only_the_trusted_path():
    """V = 0.005 at 8 cells, its volume kept only by the solves, trips
    numerics.max_volume_drift: every state kept, the profiles included, is within the
    bound, and the message names the setting to change."""
    data = scene(volume=0.005, cells=8, t_end=50.0)
    system = (default_plugins()["discretiser"].create("finite-volume", {"cells": 8, **ROBUST})
              .build(bf.build_model(bf.validate(data))))
    # A scheme that declares its volume linear has it restored after every step, and its
    # drift never grows; the guard watches the schemes that do not.
    system.volume_weights = None
    traj = integrate(system, RunSettings(t_end=50.0, rtol=data["numerics"]["rtol"], atol=1e-9, max_steps=100_000,
                                         max_volume_drift=DRIFT, profiles=200, profile_x=np.linspace(0.0, 1.0, 5)))
    assert traj.status == bf.Status.FAILED
    assert "numerics.max_volume_drift" in traj.message
    assert traj.profile_t.size and traj.profile_t[-1] <= traj.t[-1]
    assert max(abs(v / traj.volume[0] - 1.0) for v in traj.volume) <= DRIFT
