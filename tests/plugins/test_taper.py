"""Tapered channels: the linear taper and the tabulated profile.

Independent checks: alpha = 0 is the parallel channel; a rigid taper alone moves a short
drop at dx/dt = -sign(nu) alpha / 3 (toward the narrow end when it wets, the wide end when
it does not, the paper's closing remark), which bendotaxis opposes for a wetting drop in a
channel opening toward the free end and for a non-wetting drop in one narrowing toward it;
a tabulated profile interpolates exactly what a not-a-knot cubic spline can represent.
"""

from __future__ import annotations

import numerics
import numpy as np
import pytest
from bendoframe_plugins.linear_taper import LinearTaper, LinearTaperParams
from bendoframe_plugins.profile_geometry import Profile, ProfileParams
from hypothesis import given
from hypothesis import strategies as st
from paths import DOCS
from scipy.interpolate import CubicSpline

import bendoframe as bf

CELLS = 16  # 16 vs 32 cells move t_0.7 by 1e-3 at V_hat = 0.1 (parallel channel)
#: Zero flux through the meniscus faces (volume to round-off) and the centred closure, which
#: stays regular as a meniscus reaches the clamp (the supplement's one-sided one does not:
#: docs/stability.md, "The scheme's variants").
ROBUST = {"boundary_flux": "conservative", "meniscus_closure": "centred"}


def _scene(geometry, nu=5.0, volume=0.2, x_plus=0.6, discretiser="finite-volume", t_end=1000.0, scheme=None):
    return bf.validate(
        {
            "channel": {"geometry": geometry},
            "drop": {"volume": volume, "x_plus": x_plus},
            "physics": {"bendability": nu},
            "numerics": {"discretiser": {**numerics.discretiser(discretiser, CELLS), **(scheme or {})},
                         "rtol": 1e-6, "atol": 1e-9},
            "run": {"t_end": t_end},
        }
    )


# -- linear taper --------------------------------------------------------------------------


def test_zero_taper_is_the_parallel_channel():
    a = bf.run_scene(_scene({"name": "linear-taper", "alpha": 0.0}, volume=0.3, x_plus=0.7))
    b = bf.run_scene(_scene("parallel", volume=0.3, x_plus=0.7))
    assert a.status is b.status is bf.Status.REACHED_X1
    # h0 = 1 exactly, so both runs take the same steps through the same arithmetic
    assert np.array_equal(a.t, b.t) and np.array_equal(a.x_plus, b.x_plus)


def test_tiny_taper_is_a_small_perturbation():
    """The tapered code path (h0 evaluated along the drop) is continuous at alpha = 0."""
    a = bf.run_scene(_scene({"name": "linear-taper", "alpha": 1e-7}, volume=0.3, x_plus=0.7))
    b = bf.run_scene(_scene("parallel", volume=0.3, x_plus=0.7))
    # t_0.7 moves by O(alpha) (the taper speed alpha / 3 against O(1) speeds) plus the
    # solver's tolerance 1e-6
    assert a.t_X(0.7) == pytest.approx(b.t_X(0.7), rel=1e-5)


@given(alpha=st.floats(-0.9, 5.0), x=st.floats(-0.1, 1.1), step=st.floats(-0.1, 0.1))
def test_linear_taper_is_holomorphic(alpha, x, step):
    g = LinearTaper(LinearTaperParams(alpha=alpha))
    z = np.array([x + 1e-30j])
    assert g.h0(z).imag[0] / 1e-30 == pytest.approx(
        alpha, rel=1e-15, abs=1e-300
    )  # complex step = h0'
    assert g.h0(np.array([x + step]))[0] == pytest.approx(1 + alpha * (x + step), rel=1e-15)


def test_taper_parameter_is_validated():
    with pytest.raises(bf.SceneError, match=r"channel\.geometry.*alpha|alpha"):
        _scene({"name": "linear-taper", "alpha": -1.5})


# Outcomes of the competition at V_hat = 0.2, x_+(0) = 0.6 (the figure's case). The
# small-drop estimate of the balance is alpha ~ nu V_hat x^2 / 2 = 0.18 for |nu| = 5 (the
# full model's boundary is near 0.15); weak and strong tapers sit either side of it.
CASES = [
    # (nu, alpha, where it goes)
    (5.0, 0.02, bf.Status.REACHED_X1),  # wetting, opening: bendotaxis wins over a weak taper
    (5.0, 0.25, bf.Status.REACHED_X0),  # ... a strong taper drives it to the narrow clamp
    (-5.0, 0.02, bf.Status.REACHED_X1),  # non-wetting, opening: both push to the free end
    (-5.0, 0.25, bf.Status.REACHED_X1),
    (-5.0, -0.02, bf.Status.REACHED_X1),  # non-wetting, narrowing: the roles swap
    (-5.0, -0.25, bf.Status.REACHED_X0),
    (5.0, -0.02, bf.Status.REACHED_X1),  # wetting, narrowing: both push to the free end
    # at alpha = -0.3 the walls touch first (min gap 0.064 already at -0.2): the narrowing
    # channel and the wetting drop's pull close the free end together
    (5.0, -0.2, bf.Status.REACHED_X1),
]


@pytest.mark.parametrize(
    ("nu", "alpha", "status"), CASES, ids=[f"nu{n:+g}-alpha{a:+g}" for n, a, _ in CASES]
)
def test_taper_competes_with_bendotaxis(nu, alpha, status):
    r = bf.run_scene(_scene({"name": "linear-taper", "alpha": alpha}, nu=nu, scheme=ROBUST))
    assert r.status is status
    assert r.volume_drift < 1e-10  # the conservative flux keeps the integral of h exactly
    # the small-drop model, from the same start, agrees on the outcome for these tapers
    p = bf.run_scene(
        _scene({"name": "linear-taper", "alpha": alpha}, nu=nu, discretiser="point-force")
    )
    assert p.status is status


def _rigid_speed(x_minus, x_plus, alpha, sign):
    """dx_+/dt of a drop of any length between rigid walls h = 1 + alpha x.

    Rigid walls: the flux Q = -h^3 p_x / (3 |nu|) is uniform (eq. S13 with h_t = 0), so the
    pressure jump of eq. S17 fixes Q = (sign / 3)(1/h_+ - 1/h_-) / (integral of h^-3) and
    dx_+/dt = Q / h_+ = -sign (2 alpha / 3) h_- / (h_- + h_+), -sign alpha / 3 for a short drop.
    """
    h_minus, h_plus = 1 + alpha * x_minus, 1 + alpha * x_plus
    return -sign * (2 * alpha / 3) * h_minus / (h_minus + h_plus)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_stiff_walls_give_the_rigid_taper_speed(sign):
    """As nu -> 0 the walls stop bending and the full model's speed tends to the rigid-channel
    law, with an error proportional to nu (measured 3.1 % and 1.5 % at |nu| = 0.4, 0.2)."""
    alpha, errors = 0.3, []
    for nu in (0.4, 0.2):
        r = bf.run_scene(
            _scene({"name": "linear-taper", "alpha": alpha}, nu=sign * nu, volume=0.3, t_end=0.2)
        )
        x_plus, x_minus = CubicSpline(r.t, r.x_plus), CubicSpline(r.t, r.x_minus)
        speed = (x_plus(0.2) - x_plus(0.1)) / 0.1  # after the bending transient (t ~ 1e-2)
        exact = _rigid_speed(x_minus(0.15), x_plus(0.15), alpha, sign)
        errors.append(speed / exact - 1.0)
    assert abs(errors[0]) < 0.05
    assert errors[1] / errors[0] == pytest.approx(0.5, abs=0.05)  # first order in nu
    assert abs(2 * errors[1] - errors[0]) < 2e-3  # the extrapolation to nu = 0 (measured 3e-4)


# -- tabulated profile ---------------------------------------------------------------------


def _profile(points):
    return Profile(ProfileParams(points=points))


def test_profile_reproduces_a_linear_taper():
    points = [[x, 1.0 + 0.3 * x] for x in np.linspace(0.0, 1.0, 5)]
    g, ref = _profile(points), LinearTaper(LinearTaperParams(alpha=0.3))
    x = np.linspace(-0.05, 1.05, 111)
    for d in range(6):
        # round-off in the spline coefficients grows by 1/spacing = 4 per derivative
        assert np.allclose(g.h0(x, d), ref.h0(x, d), atol=1e-15 * 4.0 ** (d + 1))


def test_profile_run_equals_linear_taper_run():
    points = [[x, 1.0 + 0.1 * x] for x in np.linspace(0.0, 1.0, 5)]
    a = bf.run_scene(_scene({"name": "profile", "points": points}, volume=0.2, x_plus=0.6))
    b = bf.run_scene(_scene({"name": "linear-taper", "alpha": 0.1}, volume=0.2, x_plus=0.6))
    assert a.status is b.status
    # the spline equals the line to ~1e-16, so the runs differ only by round-off; the Newton
    # iteration stops once its correction is below its tolerance (a fraction of the local
    # error, up to half of it where the corrections are noise), and round-off moves where it
    # stops: the runs agree to the integrator's own error, not to round-off. Measured 1.7e-6;
    # the temporal error of a finite-volume run at rtol 1e-6 is ~3e-5 (the reference's
    # t_0.7 against its time-converged value), and 1e-5 is a third of that
    assert a.t[-1] == pytest.approx(b.t[-1], rel=1e-5)


def test_profile_is_holomorphic_and_fourth_order():
    """Complex step gives h0' to round-off; the spline error falls as the fourth power of spacing."""
    exact = lambda x: 1.0 + 0.1 * np.sin(np.pi * x)
    errors = []
    x = np.linspace(0.0, 1.0, 4001)
    for n in (41, 81):  # coarser tables are pre-asymptotic (ratios ~30 from 11 to 21 points)
        table = np.linspace(0.0, 1.0, n)
        g = _profile([[t, exact(t)] for t in table])
        z = x + 1e-30j
        assert np.allclose(np.imag(g.h0(z)) / 1e-30, g.h0(x, 1), rtol=1e-14, atol=1e-14)
        errors.append(np.max(np.abs(g.h0(x) - exact(x))))
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.2)  # 2^4 (measured 16.0)


@pytest.mark.parametrize(
    ("points", "message"),
    [
        ([[0.0, 1.0], [0.5, 1.0], [0.9, 1.0]], "cover"),
        ([[0.0, 1.0], [0.6, 1.0], [0.5, 1.0], [1.0, 1.0]], "increasing"),
        ([[0.0, 1.0], [0.5, -0.1], [1.0, 1.0]], "h0 must be > 0"),
        ([[0.0, 1.0], [0.3, 0.05], [0.35, 1.0], [1.0, 1.0]], "falls to <= 0"),
        ([[0.0, 1.0]], "at least 2"),
    ],
)
def test_profile_table_is_validated(points, message):
    with pytest.raises(bf.SceneError, match="points") as info:
        _scene({"name": "profile", "points": points})
    assert message in str(info.value)


def test_scene_code_is_never_evaluated():
    with pytest.raises(bf.SceneError, match="points"):
        _scene({"name": "profile", "points": "__import__('os').system('true')"})


# -- the docs pages ------------------------------------------------------------------------

_DOCS = DOCS / "plugins"


def test_taper_page_shows_the_map_and_its_script():
    text = (_DOCS / "linear-taper.md").read_text()
    assert "(../figures/taper_map.png)" in text
    assert (_DOCS.parent / "figures" / "taper_map.py").is_file()
