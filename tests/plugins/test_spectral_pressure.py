"""The spectral-pressure discretiser against limits that do not come from its own code.

The reference value of t_0.7 for the paper's scene is independent of this scheme: the
finite-volume scheme's t_0.7 at 20, 25, 30, 40 and 50 cells (rtol 1e-9 .. 1e-10) fitted
by a + b/n^2 + c/n^3 (+ d/n^4) extrapolates to 0.972072 .. 0.972077 (docs/accuracy.md).
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.spectral_pressure.support_rows import TAYLOR_AT_1, SupportRows
from hypothesis import assume, given, note
from hypothesis import strategies as st
from paths import EXAMPLES
from strategies import SIMULATIONS, geometries, signed_nu, supports

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings
from bendoframe.studies.convergence.richardson import significant_digits
from bendoframe.toolkit.matching import taylor_matrix

FV_CONTINUUM = 0.972075  # the finite-volume extrapolations above: 0.972072 .. 0.972077
SMALL_DROP_LIMIT = 18.0 / 7.0  # |nu| V t_0.7 -> 6 (1 - X) / X at X = 0.7 (eq. S45)


def scene(volume=0.3, nu=5.0, cells=8, rtol=1e-8, **extra):
    data = {
        "drop": {"volume": volume, "x_plus": 0.7},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": {"name": "spectral-pressure", "degree": cells}, "rtol": rtol, "atol": rtol * 1e-3},
        "run": {"t_end": 1e5},
    }
    for key, value in extra.items():
        data.setdefault(key, {}).update(value)
    return bf.validate(data)


def t07(**kwargs) -> float:
    result = bf.run_scene(scene(**kwargs))
    assert result.status is bf.Status.REACHED_X1, result.message
    return result.t_X(0.7)


@pytest.mark.parametrize("nu", [2.0, 5.0, -2.0])
def test_small_drops_extrapolate_to_the_point_force_limit(nu):
    """|nu| V t_0.7 at V = 0.005, 0.01, 0.02 extrapolates to 6 (1 - X) / X = 2.5714.

    A quadratic in V through the three points; its value at V = 0 amplifies each point's
    error by the sum of |Lagrange weights|, 5. Measured: 2.571432, 2.571401, 2.571435, so
    5e-4 (the half unit of the fourth digit) leaves a margin of more than ten.
    """
    volumes = np.array([0.005, 0.01, 0.02])
    scaled = [abs(nu) * v * t07(volume=v, nu=nu) for v in volumes]
    limit = np.polyfit(volumes, scaled, 2)[-1]
    assert limit == pytest.approx(SMALL_DROP_LIMIT, abs=5e-4)
    # The finite-V correction is real, first order, and of either sign: the points differ.
    assert abs(scaled[2] - scaled[0]) > 2e-3


def test_reference_scene_matches_the_finite_volume_continuum_limit():
    """Eight Chebyshev points give t_0.7 to within the finite-volume reference's own spread (5e-6)."""
    assert t07(cells=8, rtol=1e-9) == pytest.approx(FV_CONTINUUM, abs=5e-6)


def test_the_four_digit_example_scene_has_four_digits():
    """example:reference_4_digits, the setting docs/performance.md times: its t_0.7 is
    within half a unit of the fourth digit (5e-5) of every value of the finite-volume
    continuum interval 0.972072 .. 0.972077, measured 5.8e-6 .. 1.1e-5 off."""
    result = bf.run_file(EXAMPLES / "reference_4_digits.toml")
    assert result.status is bf.Status.REACHED_X1
    for continuum in (0.972072, 0.972077):
        assert significant_digits(result.t_X(0.7) - continuum, continuum) >= 4.0


def test_error_falls_spectrally_with_the_degree():
    """Each step in N cuts the error by far more than a power law would (rtol 1e-10, so
    the integrator's error, ~3e-8 here, does not hide it)."""
    values = {n: t07(cells=n, rtol=1e-10) for n in (4, 6, 8, 16)}
    e4, e6, e8 = (abs(values[n] - values[16]) for n in (4, 6, 8))
    assert e6 < e4 / 10.0 and e8 < e6 / 10.0  # second order would give 0.44 and 0.56
    assert e8 < 2e-6


def test_volume_is_kept_to_round_off():
    for volume in (0.3, 0.005):
        result = bf.run_scene(scene(volume=volume, rtol=1e-6))
        drift = np.max(np.abs(result.volume / result.volume[0] - 1.0))
        assert drift < 1e-12, f"V = {volume}: drift {drift:.2e}"  # round-off, not the tolerance


@pytest.mark.parametrize("geometry", ["parallel", {"name": "linear-taper", "alpha": 0.1}])
def test_holding_puts_the_volume_back_exactly_and_its_gaps_are_the_state_s(geometry):
    """The integrator's volume correction (a uniform pressure shift, affine in h at fixed
    menisci): one shift puts the volume where it is asked to round-off, and the gaps it
    keeps for the new state are those a fresh evaluation gives."""
    s = scene(channel={"geometry": geometry})
    system = s.numerics.discretiser.create().at(10).build(bf.scenes.runner.build_model(s))
    rng = np.random.default_rng(1)
    y = system.y0 + 1e-3 * rng.normal(size=system.y0.size)
    target = system.volume(y) * (1.0 + 1e-6)  # a Newton iteration leaves ~1e-8; far more here
    moved, phi = system.holding(0.0, y, target)
    assert np.array_equal(moved[system.N + 1 :], y[system.N + 1 :])  # the menisci stay put
    assert phi[system.volume_rows].sum() == pytest.approx(target, rel=1e-15)  # one exact shift: the sum's rounding
    kept = system.gaps(moved)
    system._last_gaps = None
    fresh = system.gaps(moved)
    for name in ("h", "ends", "c", "p_z"):  # round-off relative to the gap (h ~ 1) or the field if larger
        scale = max(1.0, np.max(np.abs(getattr(fresh, name))))
        assert np.max(np.abs(getattr(kept, name) - getattr(fresh, name))) < 1e-14 * scale, name


def test_both_signs_reach_the_free_end_and_rigid_walls_stay_put():
    for nu in (5.0, -5.0):
        assert bf.run_scene(scene(nu=nu, rtol=1e-6)).status is bf.Status.REACHED_X1
    # rigid walls (nu = 0) exert no pressure: the drop is at rest from the start, and the
    # run says so at its first step
    rigid = bf.run_scene(scene(nu=0.0, rtol=1e-6, run={"t_end": 10.0}))
    assert rigid.status is bf.Status.EQUILIBRIUM
    assert rigid.x_plus[-1] == 0.7 and rigid.x_minus[-1] == pytest.approx(0.4, abs=1e-15)


def test_other_supports_geometries_and_wetting_laws_agree_with_finite_volume():
    """A taper and unequal angles: both schemes agree to the finite-volume error at 30 cells
    (1.4/n^2 = 1.5e-3 relative, docs/accuracy.md)."""
    cases = [
        {"channel": {"geometry": {"name": "linear-taper", "alpha": 0.1}}},
        {"physics": {"wetting": {"name": "unequal-angles", "theta_minus": 30.0, "theta_plus": 40.0,
                                 "theta_ref": 35.0}}},
    ]
    for extra in cases:
        spectral = bf.run_scene(scene(rtol=1e-8, **extra))
        # the centred closure: the taper's drop reaches the clamp, which the supplement's
        # one-sided closure cannot (docs/stability.md, "The scheme's variants")
        fv = bf.run_scene(scene(rtol=1e-8, numerics={"discretiser": {"name": "finite-volume", "cells": 30,
                                                                       "meniscus_closure": "centred"}}, **extra))
        assert spectral.status is fv.status
        assert spectral.t[-1] == pytest.approx(fv.t[-1], rel=2.5e-3)


def test_both_integrators_reach_the_continuum_value():
    """Radau IIA (the default) and the NDF/BDF, at tight tolerances, both give the reference's
    t_0.7 to the spatial error of degree 12 (measured 2.1e-8 and 2.7e-8 relative against the
    continuum 0.9720733, whose own rounding is 5e-8)."""
    for method in ("Radau", "BDF"):
        run = bf.run_scene(scene(rtol=1e-9, numerics={"discretiser": {"name": "spectral-pressure", "degree": 12}, "method": method, "atol": 1e-12}))
        assert run.t_X(0.7) == pytest.approx(0.9720733, rel=1e-7), method


def hysteresis(advancing: float, receding: float) -> dict:
    return {"wetting": {"name": "hysteresis", "theta_advancing": advancing, "theta_receding": receding,
                        "theta_ref": 30.0}}


def test_a_wide_hysteresis_window_traps_the_drop_where_finite_volume_does():
    """40/20 degrees: the rear pins at once, the front where its pressure reaches p_a; the
    finite-volume scheme (24 cells) traps it at x_+ = 0.720749, here 0.720753 (N = 10; the
    schemes differ by their discretisation, 1e-5 is ten times that). A pinned meniscus holds
    still exactly (its position is a balanced row with zero rate), and the volume is kept."""
    result = bf.run_scene(scene(cells=10, rtol=1e-7, physics=hysteresis(40.0, 20.0), run={"t_end": 100.0}))
    assert result.status is bf.Status.PINNED
    assert result.x_plus[-1] == pytest.approx(0.720749, abs=1e-5)
    t_pin = max(c["t"] for c in result.state_changes if c["side"] == "minus")
    assert np.ptp(result.x_minus[result.t >= t_pin]) == 0.0
    assert abs(result.volume[-1] / result.volume[0] - 1.0) < 1e-12


def test_a_zero_window_is_equal_angles_and_a_narrow_one_arrives_late():
    """30/30 degrees is equal angles (to the integrator's tolerance, 1e-6 at rtol 1e-7); a
    2-degree window pins and unpins the rear and arrives later, as the finite-volume scheme
    says (1.09914 at 24 cells, whose error there is 2.4e-3 relative; 4e-3 allows it)."""
    equal = t07(cells=10, rtol=1e-7)
    zero = bf.run_scene(scene(cells=10, rtol=1e-7, physics=hysteresis(30.0, 30.0)))
    assert zero.t_X(0.7) == pytest.approx(equal, abs=1e-6)
    narrow = bf.run_scene(scene(cells=10, rtol=1e-7, physics=hysteresis(31.0, 29.0)))
    assert narrow.status is bf.Status.REACHED_X1
    assert any(c["before"] == "pinned" and c["side"] == "minus" for c in narrow.state_changes)
    assert narrow.t_X(0.7) == pytest.approx(1.09914, rel=4e-3)
    assert narrow.t_X(0.7) > equal


def test_inclination_in_a_near_rigid_channel_moves_the_drop_at_bond_sin_beta_over_3():
    """q = -h^3 (p_x - G) / (3 |nu|) with G = |nu| Bo sin(beta) and p_x -> 0 as nu -> 0: the
    speed is Bo sin(beta) / 3 = 1/12 here, up to the O(nu) elastic correction (measured 2.2e-4
    relative at nu = 1e-3)."""
    result = bf.run_scene(scene(nu=1e-3, physics={"effects": [{"name": "inclination", "bond": 0.5, "angle": 30.0}]},
                                run={"t_end": 1.0}))
    assert (result.x_plus[-1] - 0.7) / result.t[-1] == pytest.approx(0.5 * 0.5 / 3.0, rel=1e-3)


def test_evaporation_removes_exactly_its_budget():
    """Losses e_- + e_+ = rate leave through the menisci: V(t) = V0 - rate t. The BDF formulas
    integrate a constant rate exactly, and their volume row, linear in V, is solved exactly
    after each step (dae_bdf), so what is left is round-off: measured 9e-16 at every step."""
    result = bf.run_scene(scene(physics={"effects": [{"name": "evaporation", "rate": 0.05}]}, run={"t_end": 1.0}))
    assert result.volume == pytest.approx(0.3 - 0.05 * result.t, abs=1e-14)


def test_line_force_adds_twice_lambda_to_the_volume_of_a_small_drop():
    """[w_xxx] = -nu lambda at each meniscus: dx_+/dt = |nu| (V + 2 lambda) x_+^2 / 6, so t_0.7
    shrinks by V / (V + 2 lambda) = 1/2 here; measured 0.49972 at V = 0.01 (first order in V:
    0.49993 at V = 0.005), so 2e-3 is the half-unit of the third digit with a margin of seven."""
    plain = t07(volume=0.01, cells=10)
    pulled = bf.run_scene(scene(volume=0.01, cells=10, physics={"effects": [{"name": "line-force", "ratio": 0.005}]}))
    assert pulled.t_X(0.7) / plain == pytest.approx(0.5, abs=2e-3)


def test_effects_agree_with_finite_volume():
    """Inclination and evaporation at the reference drop: both schemes agree to the
    finite-volume error at 30 cells (1.5e-3 relative; measured 1.7e-3 and 1.0e-3)."""
    for effect in ({"name": "inclination", "bond": 0.5, "angle": 30.0}, {"name": "evaporation", "rate": 0.05}):
        physics = {"effects": [effect]}
        spectral = bf.run_scene(scene(cells=10, physics=physics))
        fv = bf.run_scene(scene(physics=physics, numerics={"discretiser": {"name": "finite-volume", "cells": 30}}))
        assert spectral.status is fv.status is bf.Status.REACHED_X1
        assert spectral.t_X(0.7) == pytest.approx(fv.t_X(0.7), rel=2.5e-3)


def test_profile_is_continuous_at_the_menisci_and_clamped_at_zero():
    """h and h_x from the drop's polynomial and from the dry cubics agree at each meniscus
    (eq. S16), and the clamp holds h = 1 (eq. S15), in a bent state mid-run."""
    model = bf.build_model(scene())
    system = default_plugins()["discretiser"].create("spectral-pressure", {"degree": 8}).build(model)
    y = integrate(system, RunSettings(t_end=0.3, rtol=1e-8, atol=1e-11)).y_final
    xm, xp = system.menisci(y)
    eps = 1e-6
    for x in (xm, xp):
        inside, outside = (x + eps, x - eps) if x == xm else (x - eps, x + eps)
        h_in, h_out = system.profile(y, np.array([inside, outside]))
        assert h_in == pytest.approx(h_out, abs=2.0 * eps)  # h continuous: |h_in - h_out| <= 2 eps |h_x|, |h_x| < 1
        slope = system.profile(y, np.array([x - 2 * eps, x - eps, x + eps, x + 2 * eps]))
        left, right = (slope[1] - slope[0]) / eps, (slope[3] - slope[2]) / eps
        assert left == pytest.approx(right, abs=1e-4)  # h_x continuous (difference error O(eps))
    assert system.profile(y, np.array([0.0]))[0] == pytest.approx(1.0, abs=1e-14)
    assert system.min_gap(y)[0] == pytest.approx(np.min(system.profile(y, np.linspace(0, 1, 4001))), abs=1e-6)


@pytest.mark.parametrize("geometry", ["parallel", {"name": "linear-taper", "alpha": 0.1}])
def test_profiles_of_several_states_are_the_strip_of_each(geometry):
    """The kept wall profiles are evaluated together: on the drop they are the strip the
    balances use (h at the quadrature points, by the nodal maps rather than the series),
    at the menisci its end values, and each row is that state's own profile."""
    s = scene(channel={"geometry": geometry})
    system = s.numerics.discretiser.create().at(10).build(bf.scenes.runner.build_model(s))
    states = np.array([system.y0] + [integrate(system, RunSettings(t_end=t, rtol=1e-6, atol=1e-9)).y_final for t in (0.01, 0.1, 0.5)])
    x = np.linspace(0.0, 1.0, 201)
    together = system.profiles(states, x)
    for y, h in zip(states, together):
        assert np.max(np.abs(h - system.profile(y, x))) < 1e-15  # the same arithmetic, one state at a time
        g = system.gaps(y)
        xm, xp = system.menisci(y)
        on_drop = system.profiles(y[None, :], xm + g.length * system.zq)[0]
        assert np.max(np.abs(on_drop - g.h)) < 1e-13  # series vs nodal maps: round-off on h ~ 1
        ends = system.profiles(y[None, :], np.array([xm, xp]))[0]
        assert np.max(np.abs(ends - g.ends[[0, 2]])) < 1e-13


@given(support=supports, x_minus=st.floats(0.0, 0.9), length=st.floats(0.01, 1.0))
def test_support_rows_are_the_taylor_transported_conditions_on_the_cubic(support, x_minus, length):
    """SupportRows tabulates the conditions as monomials d^k l^-j; built independently, they
    are A T(e - m) acting on the x-derivatives of the cubic c0 + c1 z + c2 z^2 + c3 z^3 at each
    meniscus, and of l^4 I4 at x_+ (z-derivatives times l^-j). Round-off relative to the
    largest entry, which grows like l^-3."""
    x_plus = min(1.0, x_minus + length)
    length = x_plus - x_minus
    conditions = default_plugins()["support"].create(support, {}).conditions()
    l, system, drop = SupportRows(conditions)(x_minus, x_plus)
    inv = 1.0 / length
    at_minus = np.diag([1.0, inv, 2.0 * inv**2, 6.0 * inv**3])  # x-derivatives of z^k at z = 0
    z_to_x = np.diag([1.0, inv, inv**2, inv**3])
    at_plus = z_to_x @ TAYLOR_AT_1  # x-derivatives of z^k at z = 1
    rows_minus = conditions.at_0.matrix @ taylor_matrix(-x_minus)
    rows_plus = conditions.at_1.matrix @ taylor_matrix(1.0 - x_plus)
    expected = np.vstack([rows_minus @ at_minus, rows_plus @ at_plus])
    scale = np.max(np.abs(expected))
    assert l == length
    assert np.allclose(system, expected, rtol=0.0, atol=1e-13 * scale)
    assert np.allclose(drop[2:], rows_plus @ z_to_x, rtol=0.0, atol=1e-13 * scale)
    assert np.all(drop[:2] == 0.0)  # l^4 I4 and its derivatives vanish at x_-


# -- properties over many runs (hypothesis), where finite volume cannot go --------------------


@SIMULATIONS
@given(
    support=supports,
    geometry=geometries,
    nu=signed_nu,
    volume=st.floats(0.002, 0.5),
    x_plus=st.floats(0.3, 0.95),
    cells=st.integers(6, 12),
)
def test_volume_is_kept_to_round_off_for_any_drop(support, geometry, nu, volume, x_plus, cells):
    """Short drops included (V down to 0.002, far below the finite-volume floor of ~0.03):
    the run ends with a physical status, finite, and the volume is kept to round-off
    (measured <= 5e-14; 1e-12 leaves the accumulation of a few hundred steps' rounding)."""
    assume(x_plus > volume + 0.01)
    data = {"channel": {"support": support, "geometry": geometry}, "physics": {"bendability": nu}}
    result = bf.run_scene(scene(volume=volume, nu=nu, cells=cells, rtol=1e-6, run={"t_end": 20.0},
                                drop={"x_plus": x_plus}, **data))
    note(f"{result.status.value} {result.message} at t = {result.t[-1]:.6g}")
    assert result.status is not bf.Status.FAILED, result.message
    assert np.all(np.isfinite(result.x_plus)) and np.all(np.isfinite(result.min_gap))
    assert np.max(np.abs(result.volume / result.volume[0] - 1.0)) < 1e-12


@SIMULATIONS
@given(nu=signed_nu, load=st.floats(0.005, 0.1), x_plus=st.floats(0.3, 0.9))
def test_short_drops_move_at_the_point_force_speed(nu, load, x_plus):
    """For |nu| V << 1 the front follows x_+(t) = 6 X / (6 - |nu| V X t) (eqs. S43-S44),
    with a first-order correction in |nu| V. Over the time the law needs to move x_+ by 5 %,
    the relative deviation of the distance moved was measured on a grid (nu = +-1, +-5, +-20;
    |nu| V = 0.02, 0.05, 0.1; x_+ = 0.3, 0.6, 0.9) at most 3.61 |nu| V (nu = -1, x_+ = 0.3),
    linear in |nu| V at every point; the bound 4 |nu| V + 2e-3 is that, with room for the
    integrator's error at the smallest loads."""
    volume = load / abs(nu)
    assume(x_plus > volume + 0.01)
    horizon = 0.05 * 6.0 / (abs(nu) * volume * x_plus**2)
    result = bf.run_scene(scene(volume=volume, nu=nu, rtol=1e-8, run={"t_end": horizon}, drop={"x_plus": x_plus}))
    assert result.status is bf.Status.T_END, result.message
    predicted = 6.0 * x_plus / (6.0 - abs(nu) * volume * x_plus * result.t[-1])
    moved, expected = result.x_plus[-1] - x_plus, predicted - x_plus
    assert moved > 0.0
    assert moved == pytest.approx(expected, rel=4.0 * load + 2e-3)


@pytest.mark.parametrize("n", [12, 48, 192])
def test_the_chebyshev_maps_give_a_series_its_values_slope_and_fourfold_integral(n):
    """A polynomial of degree n given by its nodal values: the maps at the Gauss-Legendre points
    must give its values, z-derivative and four-fold integral from z = 0 as Clenshaw's recurrence
    evaluates them from the series itself (numpy's chebval, chebder, chebint, on the series, not
    on the maps' matrices). Tolerances: values and integrals to 10 n ulps of the series' size
    (the interpolation at Chebyshev-Lobatto nodes is well conditioned; measured 2e-14 at n = 192),
    the slope to 2 n^2 times that (Markov's inequality bounds the slope of the error polynomial
    by n^2 its size, twice for z in [0, 1]; measured 1.2e-10)."""
    from bendoframe_plugins.spectral_pressure.chebyshev import ChebyshevMaps
    from numpy.polynomial import chebyshev as C

    maps = ChebyshevMaps(n)
    coeffs = np.random.default_rng(n).standard_normal(n + 1) / (1.0 + np.arange(n + 1))
    nodes = (1.0 - np.cos(np.pi * np.arange(n + 1) / n)) / 2.0
    z = (np.polynomial.legendre.leggauss((5 * n + 12) // 2)[0] + 1.0) / 2.0
    values = C.chebval(2.0 * nodes - 1.0, coeffs)
    p, p_z, i4 = (m @ values for m in maps.at(z))
    s = 2.0 * z - 1.0
    scale = np.abs(coeffs).sum()
    tol = 10 * n * np.finfo(float).eps * scale
    np.testing.assert_allclose(p, C.chebval(s, coeffs), rtol=0, atol=tol)
    np.testing.assert_allclose(p_z, C.chebval(s, C.chebder(coeffs, scl=2.0)), rtol=0, atol=2 * n * n * tol)
    np.testing.assert_allclose(i4, C.chebval(s, C.chebint(coeffs, m=4, lbnd=-1.0, scl=0.5)), rtol=0, atol=tol)
