"""The small-drop (point-force) discretiser against the supplement's closed forms.

The beam is built from each support's own end conditions, so the printed solutions
(eq. S42 for clamped/free, the fixed-fixed point-load beam for clamped/clamped) are
independent checks of it; the speeds are then checked against eq. S43 and the issue's
clamped/clamped law, the times against eq. S45 and the decay time 48 / (|nu| V_hat).
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.clamped_clamped import ClampedClamped
from bendoframe_plugins.clamped_free import ClampedFree
from bendoframe_plugins.equal_angles import EqualAngles
from bendoframe_plugins.linear_taper import LinearTaper, LinearTaperParams
from bendoframe_plugins.parallel import Parallel
from bendoframe_plugins.point_force import PointForce
from bendoframe_plugins.point_force.beam import deflection, point_load
from bendoframe_plugins.profile_geometry import Profile, ProfileParams
from hypothesis import given
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.interfaces.model import Model
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings

positions = st.floats(0.02, 0.98)
bendabilities = st.floats(0.1, 10.0).flatmap(lambda a: st.sampled_from([a, -a]))
volumes = st.floats(1e-3, 0.3)
ROUND_OFF = 1e-13  # a few ulps of O(1) numbers after a 4 x 4 solve


def _system(support, geometry=None, nu=5.0, volume=0.05, x_plus=0.7):
    model = Model(
        bendability=nu,
        volume=volume,
        x_plus0=x_plus,
        support=support,
        geometry=geometry or Parallel(),
        wetting=EqualAngles(),
    )
    return PointForce().build(model)


def _scene(support="clamped-free", nu=5.0, volume=0.05, x_plus=0.7, rtol=1e-11, **run):
    return bf.validate(
        {
            "channel": {"support": support},
            "drop": {"volume": volume, "x_plus": x_plus},
            "physics": {"bendability": nu},
            "numerics": {
                "discretiser": "point-force",
                "method": "Radau",
                "rtol": rtol,
                "atol": rtol * 1e-3,
            },
            "run": {"t_end": 1e6, **run},
        }
    )


def f_c(s):
    """The supplement's doubly clamped function (eq. S47)."""
    return s**2 * (2 * s - 1) * (s - 1) ** 2 / 2


# -- the beam ------------------------------------------------------------------------------


@given(a=positions, force=st.floats(-10, 10), x=st.floats(0.0, 1.0))
def test_clamped_free_beam_is_the_printed_solution_S42(a, force, x):
    # eq. S42 with the jump [f'''] = -nu, i.e. force = -nu: w = (force / 6)(3 a x^2 - x^3) for
    # x < a, (force / 6)(3 a^2 (x - a) + 2 a^3) beyond
    expected = (
        force / 6 * (3 * a * x**2 - x**3) if x < a else force / 6 * (3 * a**2 * (x - a) + 2 * a**3)
    )
    got = deflection(ClampedFree().conditions(), a, force, np.array([x]))[0]
    assert got == pytest.approx(expected, abs=ROUND_OFF * max(1.0, abs(force)))


@given(a=positions, force=st.floats(-10, 10))
def test_clamped_clamped_beam_is_the_fixed_fixed_point_load(a, force):
    # The textbook fixed-fixed beam under a point load P at a, b = 1 - a (unit E I and L):
    # deflection under the load P a^3 b^3 / 3, slope there P a^2 b^2 (b - a) / 2, moments at
    # the ends -P a b^2 and -P a^2 b; here P = force, the jump in w'''.
    b = 1.0 - a
    left, right = point_load(ClampedClamped().conditions(), a, force)
    scale = ROUND_OFF * max(1.0, abs(force))
    assert left[0] == pytest.approx(force * a**3 * b**3 / 3, abs=scale)
    assert left[1] == pytest.approx(force * a**2 * b**2 * (b - a) / 2, abs=scale)
    assert right[3] - left[3] == pytest.approx(force, abs=scale)
    w = deflection(ClampedClamped().conditions(), a, force, np.array([0.0, 1.0]))
    assert np.allclose(w, 0.0, atol=scale)


@given(a=positions)
def test_clamped_clamped_beam_is_mirror_symmetric(a):
    # x -> 1 - x maps a clamped/clamped strip loaded at a onto one loaded at 1 - a
    x = np.linspace(0.0, 1.0, 41)
    w = deflection(ClampedClamped().conditions(), a, -1.0, x)
    w_mirror = deflection(ClampedClamped().conditions(), 1.0 - a, -1.0, 1.0 - x)
    assert np.allclose(w, w_mirror, atol=ROUND_OFF)


def test_centred_load_bends_the_centre_most():
    """At equilibrium (drop at 1/2) the largest deflection is at the centre: 1/192 per unit load."""
    x = np.linspace(0.0, 1.0, 2001)
    w = deflection(ClampedClamped().conditions(), 0.5, -1.0, x)
    assert x[np.argmin(w)] == pytest.approx(0.5, abs=1e-12)
    assert w.min() == pytest.approx(-1.0 / 192.0, rel=1e-12)  # P L^3 / (192 E I)


def test_off_centre_load_bends_most_between_load_and_centre():
    """The supplement says the largest deflection is at x = 1/2 whatever the drop position; for a
    fixed-fixed beam it is not: it lies at x = 2a / (1 + 2a) for a load at a > 1/2 (textbook)."""
    a = 0.7
    x = np.linspace(0.0, 1.0, 100001)
    w = deflection(ClampedClamped().conditions(), a, -1.0, x)
    assert x[np.argmin(w)] == pytest.approx(2 * a / (1 + 2 * a), abs=2e-5)  # grid spacing 1e-5


# -- speeds --------------------------------------------------------------------------------


@given(x=positions, nu=bendabilities, volume=volumes)
def test_clamped_free_speed_is_S43(x, nu, volume):
    system = _system(ClampedFree(), nu=nu, volume=min(volume, x), x_plus=x)
    dx = system.rhs(0.0, system.y0)
    expected = abs(nu) * min(volume, x) * x**2 / 6  # eq. S43
    assert dx[1] == pytest.approx(expected, rel=ROUND_OFF)
    assert dx[0] == dx[1]  # parallel channel: the drop keeps its length


@given(x=positions, nu=bendabilities, volume=volumes)
def test_clamped_clamped_speed_moves_drops_to_the_centre(x, nu, volume):
    v = min(volume, x)
    system = _system(ClampedClamped(), nu=nu, volume=v, x_plus=x)
    dx = system.rhs(0.0, system.y0)[1]
    # the law: (|nu| V / 6) s^2 (1 - s)^2 (1 - 2 s) = -(|nu| V / 3) f_c(s)
    assert dx == pytest.approx(-abs(nu) * v / 3 * f_c(x), rel=1e-12, abs=ROUND_OFF * abs(nu) * v)
    assert np.sign(dx) == np.sign(0.5 - x) or abs(x - 0.5) < 1e-12


def test_complex_step_jacobian_is_the_derivative_of_S43():
    """The point-force rhs is holomorphic: its complex-step Jacobian is exact."""
    from bendoframe.toolkit.jacobian import GroupedJacobian

    system = _system(ClampedFree(), nu=4.0, volume=0.1, x_plus=0.6)
    jac = GroupedJacobian(system.rhs, system.jac_sparsity, True)(0.0, system.y0).toarray()
    # d/dx_+ of |nu| V x^2 / 6 with V = x_+ - x_- through the point force: the speed is
    # |nu| (x_+ - x_-) x_+^2 / 6, so d/dx_+ = |nu| (2 V x_+ + x_+^2) / 6, d/dx_- = -|nu| x_+^2 / 6
    assert jac[1, 1] == pytest.approx(4.0 * (2 * 0.1 * 0.6 + 0.36) / 6, rel=1e-14)
    assert jac[1, 0] == pytest.approx(-4.0 * 0.36 / 6, rel=1e-14)


# -- runs ----------------------------------------------------------------------------------


@pytest.mark.parametrize("nu", [5.0, -5.0])
def test_clamped_free_time_is_S45(nu):
    r = bf.run_scene(_scene(nu=nu, volume=0.05, x_plus=0.7))
    assert r.status is bf.Status.REACHED_X1
    exact = 6 * (1 - 0.7) / (abs(nu) * 0.05 * 0.7)  # eq. S45
    assert r.t_X(0.7) == pytest.approx(exact, rel=1e-8)  # Radau at rtol 1e-11
    # and the whole path is eq. S44, x_+ = 6 X / (6 - |nu| V X t)
    path = 6 * 0.7 / (6 - abs(nu) * 0.05 * 0.7 * r.t)
    assert np.allclose(r.x_plus, path, rtol=1e-8)
    assert r.volume_drift < 1e-12  # the drop keeps its length exactly in a parallel channel


def test_clamped_free_time_converges_with_the_tolerance():
    """t_X's error falls with the integrator's tolerance: the law is integrated, not fitted."""
    exact = 6 * (1 - 0.7) / (5.0 * 0.05 * 0.7)
    errors = []
    for rtol in (1e-5, 1e-9):
        scene = _scene(nu=5.0, volume=0.05, x_plus=0.7).model_copy(deep=True)
        scene.numerics.rtol = rtol
        errors.append(abs(bf.run_scene(scene).t_X(0.7) / exact - 1))
    assert errors[1] < 1e-2 * errors[0] or errors[1] < 1e-12


@pytest.mark.parametrize(("nu", "x_plus"), [(5.0, 0.3), (-5.0, 0.8)])
def test_clamped_clamped_settles_at_the_centre(nu, x_plus):
    r = bf.run_scene(
        _scene(
            "clamped-clamped", nu=nu, volume=0.05, x_plus=x_plus, rtol=1e-9, equilibrium_speed=1e-8
        )
    )
    assert r.status is bf.Status.EQUILIBRIUM
    # the mean speed over [t/2, t] is below 1e-8 and the decay is exponential with t_0 = 192,
    # so the drop sits within ~1e-8 * t_0 of its equilibrium x_+ = 1/2
    assert abs(r.x_plus[-1] - 0.5) < 1e-8 * 192 * 2


def test_clamped_clamped_decay_time_is_48_over_nu_V():
    r = bf.run_scene(
        _scene(
            "clamped-clamped", nu=5.0, volume=0.05, x_plus=0.3, rtol=1e-9, equilibrium_speed=1e-9
        )
    )
    e = np.abs(r.x_plus - 0.5)
    window = (e < 1e-2) & (e > 1e-6)  # where f_c is linear to 4 (s - 1/2)^2 < 4e-4
    rate = -np.polyfit(r.t[window], np.log(e[window]), 1)[0]
    assert 1 / rate == pytest.approx(48 / (5.0 * 0.05), rel=1e-3)  # linearisation error <= 4e-4


# -- geometry ------------------------------------------------------------------------------


@given(nu=bendabilities, alpha=st.floats(-0.5, 0.5), x=st.floats(0.2, 0.9))
def test_rigid_taper_speed_is_minus_sign_nu_alpha_over_3(nu, alpha, x):
    """A vanishing drop feels only the taper: wetting goes to the narrow end, non-wetting to the wide."""
    system = _system(
        ClampedFree(), LinearTaper(LinearTaperParams(alpha=alpha)), nu=nu, volume=1e-12, x_plus=x
    )
    dx = system.rhs(0.0, system.y0)
    assert dx[1] == pytest.approx(-np.sign(nu) * alpha / 3, abs=1e-11)
    assert dx[0] * (1 + alpha * (x - 1e-12)) == pytest.approx(dx[1] * (1 + alpha * x), rel=1e-12)


def test_taper_run_conserves_the_undeformed_volume():
    geometry = LinearTaper(LinearTaperParams(alpha=0.3))
    system = _system(ClampedFree(), geometry, nu=-5.0, volume=0.1, x_plus=0.5)
    r = integrate(system, RunSettings(t_end=2.0, method="Radau", rtol=1e-10, atol=1e-13))
    v = np.array(r.volume)
    # d/dt of the integral of h0 over the drop vanishes identically; drift is the tolerance
    assert np.max(np.abs(v / v[0] - 1)) < 1e-8
    assert r.x_plus[-1] > r.x_plus[0]  # non-wetting: to the wide (free) end


def test_profile_geometry_gives_the_linear_taper_speed():
    """A table sampled from h0 = 1 + 0.2 x is interpolated exactly (not-a-knot spline)."""
    points = [[x, 1 + 0.2 * x] for x in np.linspace(0, 1, 6)]
    a = _system(
        ClampedFree(), Profile(ProfileParams(points=points)), nu=3.0, volume=0.1, x_plus=0.6
    )
    b = _system(
        ClampedFree(), LinearTaper(LinearTaperParams(alpha=0.2)), nu=3.0, volume=0.1, x_plus=0.6
    )
    assert np.allclose(a.rhs(0.0, a.y0), b.rhs(0.0, b.y0), rtol=1e-13, atol=1e-15)


def test_refuses_other_wetting_laws():
    """The model is derived for p = -nu / h: its capabilities name that law and refuse others."""
    from bendoframe.interfaces import WettingLaw

    def model(wetting):
        return Model(bendability=5.0, volume=0.05, x_plus0=0.7, support=ClampedFree(),
                     geometry=Parallel(), wetting=wetting)

    assert PointForce.capabilities.refusal(model(EqualAngles()), "point-force") is None

    class Constant(WettingLaw):
        name = "constant"

        def pressure(self, state):
            return -1.0

    refusal = PointForce.capabilities.refusal(model(Constant()), "point-force")
    assert "'point-force'" in refusal and "equal-angles" in refusal and "'constant'" in refusal


def test_profile_and_min_gap_are_the_point_load_beam():
    system = _system(ClampedClamped(), nu=5.0, volume=0.05, x_plus=0.5)
    x = np.linspace(0, 1, 11)
    h = system.profile(system.y0, x)
    assert np.allclose(
        h, 1 + deflection(ClampedClamped().conditions(), 0.5, -5.0 * 0.05, x), atol=1e-15
    )
    gap, where = system.min_gap(system.y0)
    assert gap == pytest.approx(1 - 5.0 * 0.05 / 192, rel=1e-14)
    assert where == pytest.approx(0.5)


# -- the full model tends to it as V_hat -> 0 ------------------------------------------------


def _full(support, nu, volume, x_plus, t_end=1e3):
    return bf.run_scene(
        bf.validate(
            {
                "channel": {"support": support},
                "drop": {"volume": volume, "x_plus": x_plus},
                "physics": {"bendability": nu},
                "numerics": {
                    "discretiser": {"name": "finite-volume", "cells": 16},
                    "rtol": 1e-6,
                    "atol": 1e-9,
                },
                "run": {"t_end": t_end},
            }
        )
    )


def test_full_model_tends_to_S45_clamped_free():
    """nu V_hat t_0.7 -> 6 (0.3) / 0.7 (the supplement's small-V figure): measured t_0.7 / S45 =
    0.644 and 0.878 at V_hat = 0.2 and 0.1 (16 cells; 32 cells change them by 1e-3)."""
    errors = []
    for volume in (0.2, 0.1):
        r = _full("clamped-free", 5.0, volume, 0.7)
        errors.append(abs(r.t_X(0.7) / (6 * 0.3 / (5.0 * volume * 0.7)) - 1))
    assert errors[1] < 0.15
    assert errors[1] < errors[0] / 2  # at least first order in V_hat


def test_full_model_tends_to_the_clamped_clamped_law():
    """The drift toward the centre over 0 < t < 20 from x_centre = 0.3 + V_hat / 2: the full
    model's drop centre against the point load placed there. The error falls as V_hat^2
    (measured 3.9e-2, 9.8e-3, 2.0e-3 at V_hat = 0.2, 0.1, 0.05): a centred load is the
    symmetric choice, so the O(V_hat) offset between front and centre drops out."""
    errors = []
    for volume in (0.2, 0.1, 0.05):
        full = _full("clamped-clamped", 5.0, volume, 0.3 + volume, t_end=20.0)
        small = bf.run_scene(
            _scene("clamped-clamped", nu=5.0, volume=volume, x_plus=0.3 + volume / 2, t_end=20.0)
        )
        moved = 0.5 * (full.x_plus[-1] + full.x_minus[-1] - full.x_plus[0] - full.x_minus[0])
        errors.append(abs(moved / (small.x_plus[-1] - small.x_plus[0]) - 1))
    assert errors[0] < 0.06
    assert errors[1] < errors[0] / 3 and errors[2] < errors[1] / 3  # second order in V_hat


def test_a_scene_with_effects_is_refused_by_name():
    """The point-force model has no terms for extra effects: a tilted scene is a SceneError."""
    scene = bf.validate({
        "drop": {"volume": 0.05, "x_plus": 0.7},
        "physics": {"bendability": 5.0, "effects": [{"name": "inclination", "bond": 0.1, "angle": 30.0}]},
        "numerics": {"discretiser": "point-force"},
    })
    with pytest.raises(bf.SceneError, match="numerics.discretiser.*inclination"):
        bf.run_scene(scene)
