"""The doubly clamped strip (supplement, "The doubly clamped state") in the full model.

Independent checks: the small-drop limit (the point-force beam and the decay time
t_0 = 48 / (|nu| V_hat), eq. S48 with the sign fixed as in the issue), the mirror symmetry
x -> 1 - x of a strip clamped at both ends, and the drop volume.

The finite-volume runs use 16 cells: the dry strip carries the load, the drop region
holds a nearly uniform pressure, and 16 vs 32 cells change t_0.7 by 1e-3 at V_hat = 0.1;
finer grids make the V_hat = 0.05 runs much slower without changing these checks.
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.clamped_clamped import ClampedClamped
from scipy.interpolate import CubicSpline

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.solver.events import MeanSpeedWatch
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings

CELLS = 16
FLUX = {"finite-volume": {"boundary_flux": "conservative"}}


def _scene(nu, volume, x_plus, t_end=3000.0, speed=1e-5, discretiser="finite-volume"):
    return bf.validate(
        {
            "channel": {"support": "clamped-clamped"},
            "drop": {"volume": volume, "x_plus": x_plus},
            "physics": {"bendability": nu},
            # the conservative flux: these long settling runs keep the volume to round-off
            "numerics": {"discretiser": {"name": discretiser, "cells": CELLS, **FLUX.get(discretiser, {})},
                         "rtol": 1e-6, "atol": 1e-9},
            "run": {"t_end": t_end, "equilibrium_speed": speed},
        }
    )


def _centre(r):
    return 0.5 * (r.x_minus + r.x_plus)


def _decay_time(r):
    """-1 / slope of log|x_centre - 1/2| where the law is linear (offset 1e-3 .. 3e-2)."""
    e = np.abs(_centre(r) - 0.5)
    window = (e < 3e-2) & (e > 1e-3)  # f_c linear to 4 (s - 1/2)^2 < 4e-3; well above the noise
    assert window.sum() >= 5, "too few steps in the linear window"
    return -1.0 / np.polyfit(r.t[window], np.log(e[window]), 1)[0]


@pytest.fixture(scope="module")
def runs_01():
    """V_hat = 0.1: nu = 5 from x_centre = 0.35 and its mirror image 0.65, nu = -5 from 0.65."""
    return {
        (5.0, "left"): bf.run_scene(_scene(5.0, 0.1, 0.4)),
        (5.0, "right"): bf.run_scene(_scene(5.0, 0.1, 0.7)),
        (-5.0, "right"): bf.run_scene(_scene(-5.0, 0.1, 0.7)),
    }


def test_support_holds_both_ends():
    c = ClampedClamped().conditions()
    assert np.array_equal(c.at_0.matrix, c.at_1.matrix)  # the same clamp at both ends


@pytest.mark.parametrize("key", [(5.0, "left"), (5.0, "right"), (-5.0, "right")])
def test_drop_settles_at_the_centre(runs_01, key):
    r = runs_01[key]
    assert r.status is bf.Status.EQUILIBRIUM
    assert abs(_centre(r)[-1] - 0.5) < 1e-3
    assert (
        r.volume_drift < 1e-8
    )  # conservative fluxes: the volume is kept to the solver's tolerance


@pytest.mark.parametrize("key", [(5.0, "left"), (5.0, "right"), (-5.0, "right")])
def test_decay_time_is_48_over_nu_V(runs_01, key):
    # measured 1.009 (nu = 5) and 1.019 (nu = -5) at V_hat = 0.1: the O(V_hat) finite-drop
    # correction; 5 % is the issue's bound
    assert _decay_time(runs_01[key]) == pytest.approx(48 / (5.0 * 0.1), rel=0.05)


def test_mirror_image_starts_give_mirror_image_paths(runs_01):
    a, b = runs_01[(5.0, "left")], runs_01[(5.0, "right")]
    t = np.linspace(0.0, min(a.t[-1], b.t[-1]), 300)
    ca = CubicSpline(a.t, _centre(a))(t)
    cb = CubicSpline(b.t, _centre(b))(t)
    la = CubicSpline(a.t, a.x_plus - a.x_minus)(t)
    lb = CubicSpline(b.t, b.x_plus - b.x_minus)(t)
    # x -> 1 - x maps one run onto the other; the two runs take different steps, so they
    # agree to the integration error (rtol 1e-6 over ~8 decay times; measured 3.6e-6 in the
    # centre, 1.4e-8 in the length, both ~5x inside these bounds; 7.6e-7 in the centre at
    # rtol 1e-8), not to round-off
    assert np.max(np.abs((ca - 0.5) + (cb - 0.5))) < 2e-5
    assert np.max(np.abs(la - lb)) < 1e-7


@pytest.mark.parametrize("nu", [5.0, -5.0])
def test_equilibrium_deflection_converges_to_the_point_load(nu):
    """A centred drop is at rest at once; its largest deflection is at x = 1/2 and tends to the
    point-load value nu V_hat / 192 as V_hat -> 0 (measured errors 2.7e-2, 4.4e-3, 1.7e-4 for
    nu = 5 and 4.4e-2, 1.4e-2, 5.0e-3 for nu = -5 at V_hat = 0.2, 0.1, 0.05)."""
    errors = []
    for volume in (0.2, 0.1, 0.05):
        scene = _scene(nu, volume, 0.5 + volume / 2)
        system = default_plugins()["discretiser"].create("finite-volume", {"cells": CELLS}).build(bf.build_model(scene))
        traj = integrate(system, RunSettings(t_end=10.0, rtol=1e-6, atol=1e-9, rest_speed=1e-7))
        assert traj.status is bf.Status.EQUILIBRIUM
        # Symmetry keeps it centred up to round-off, which Newton's iterates carry once their
        # corrections stall at the residual's noise: accepted below half the local error
        # scale, rtol |x| ~ 5e-7 (docs/integrator.md; measured 1.2e-9 .. 3.9e-8)
        assert abs(traj.x_minus[-1] + traj.x_plus[-1] - 1.0) < 0.5 * 1e-6 * 0.5
        x = np.linspace(0.0, 1.0, 2001)
        w = system.profile(traj.y_final, x) - 1.0
        i = int(np.argmax(np.abs(w)))
        assert abs(x[i] - 0.5) <= volume / CELLS  # the profile is piecewise linear between cells
        errors.append(abs(w[i] / (-nu * volume / 192) - 1.0))
    assert errors[0] < 0.05
    assert errors[1] < errors[0] / 2 and errors[2] < errors[1] / 2


X0 = np.array([0.3, 0.4])  # (x_-, x_+) at t = 0


def test_equilibrium_watch_is_the_secant_over_the_latest_half():
    """On x(t) = x0 + 0.1 (1 - e^-t) the watch returns (x(t) - x(t/2)) / (t/2) - speed exactly
    (where the history holds x(t/2) itself, so the interpolation is exact)."""
    watch = MeanSpeedWatch(tuple(X0), speed=1e-3)
    x = lambda t: tuple(X0 + 0.1 * (1 - np.exp(-t)))
    for t in np.arange(0.5, 40.0, 0.5):  # steps of 0.5: x(t/2) is a step end when t is whole
        value = watch(t, x(t))
        if t == int(t):
            exact = 0.1 * (np.exp(-t / 2) - np.exp(-t)) / (t / 2) - 1e-3
            assert value == pytest.approx(exact, rel=1e-12, abs=1e-15)
    # it fires (value <= 0) once the secant is below 1e-3, but the present speed 0.1 e^-t was
    # below it long before: the test is conservative
    fired = next(t for t in np.arange(0.5, 40.0, 0.5) if watch(t, x(t)) <= 0.0)
    assert 0.1 * np.exp(-fired) < 1e-3 * 0.1


def test_speed_tolerance_is_validated():
    with pytest.raises(bf.SceneError, match="run.equilibrium_speed"):
        _scene(5.0, 0.1, 0.4, speed=-1.0)


@pytest.mark.slow
@pytest.mark.parametrize("nu", [5.0, -5.0])
def test_issue_case_V005(nu):
    """The issue's case: V_hat = 0.05, both sides, nu = +-5 (about 15-20 s a run).

    Measured: t_0 / (48 / (|nu| V_hat)) = 1.0044 (nu = 5) and 1.0046 (nu = -5) from the left,
    0.9994 (nu = 5) from the right; runs end with equilibrium at |x_c - 1/2| ~ 2e-4.
    """
    left = bf.run_scene(_scene(nu, 0.05, 0.35, t_end=4000.0))
    right = bf.run_scene(_scene(nu, 0.05, 0.70, t_end=4000.0))
    for r in (left, right):
        assert r.status is bf.Status.EQUILIBRIUM
        assert abs(_centre(r)[-1] - 0.5) < 1e-3
        assert _decay_time(r) == pytest.approx(48 / (abs(nu) * 0.05), rel=0.05)
    t = np.linspace(0.0, min(left.t[-1], right.t[-1]), 300)
    mirror = CubicSpline(left.t, _centre(left))(t) + CubicSpline(right.t, _centre(right))(t) - 1.0
    assert np.max(np.abs(mirror)) < 1e-4


def test_equilibrium_watch_does_not_take_a_drop_gathering_speed_for_rest():
    """From the flat start a drop creeps, then speeds up: x(t) = x0 + 1e-3 t^2. Its secant over
    the latest half is below a speed of 1e-3 until t ~ 0.67, but it is faster than over the
    earlier half (3x for t^2), so it is not at rest; a drop that slows down still is."""
    creeping = MeanSpeedWatch(tuple(X0), speed=1e-3)
    assert all(creeping(t, tuple(X0 + 1e-3 * t**2)) > 0.0 for t in np.linspace(1e-3, 0.6, 50))
    slowing = MeanSpeedWatch(tuple(X0), speed=1e-3)
    x = lambda t: tuple(X0 + 0.1 * (1 - np.exp(-t)))
    assert any(slowing(t, x(t)) <= 0.0 for t in np.arange(0.5, 40.0, 0.5))


def test_equilibrium_watch_waits_until_the_threshold_is_resolved():
    """A drop that has not moved at all is at rest only once a drop at the threshold speed
    would have moved more than the run resolves (atol 1e-8 at a speed of 1e-7: a half-run of
    0.1, so t > 0.2)."""
    watch = MeanSpeedWatch(tuple(X0), speed=1e-7, resolved=1e-8)
    values = {t: watch(t, tuple(X0)) for t in np.arange(0.01, 0.3, 0.01)}
    assert all(value == np.inf for t, value in values.items() if t < 0.2)
    assert all(value <= 0.0 for t, value in values.items() if t > 0.2 + 1e-9)


def test_a_small_drop_is_not_at_rest_in_its_first_steps():
    """V_hat = 1e-3 at rtol 1e-13 used to end `equilibrium` at t ~ 1e-20, in the flat start's
    first steps; it moves (t_0.7 ~ 6 (1 - 0.7) / (5 1e-3 0.7) ~ 500), so it runs to t_end."""
    result = bf.run("example:reference", {"drop.volume": 1e-3, "numerics.rtol": 1e-13,
                                          "numerics.atol": 2e-16, "run.t_end": 5.0})
    assert result.status is bf.Status.T_END
    assert result.x_plus[-1] > result.x_plus[0]
