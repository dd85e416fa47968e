"""The spectral-pressure scheme at another degree: the state carried over exactly, and an error
estimate that knows a resolved state from an unresolved one.

Independent checks: a polynomial of degree N is a polynomial of every higher degree, so carrying
a state up changes nothing; the volume is the drop's liquid, which no change of resolution may
create or destroy; the near-touching case converges to values found at degree 160 and 192 at
rtol 1e-10 (agreeing to 2e-8 in t and 9e-6 of the gap; docs/accuracy.md).
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.spectral_pressure.resolution import carry_map

import bendoframe as bf
from bendoframe.scenes.runner import build_model, build_system
from bendoframe.solver.gap_tolerance import GapTolerance

#: nu = 7.9, V_hat = 0.5, x_+(0) = 0.6 converged (degree 192, rtol 1e-10): the front reaches
#: x = 1 at t = 0.7712394 (t_0.7 = 0.3924096) with the smallest gap 0.0049629 there.
NEAR_TOUCH = {"drop": {"volume": 0.5, "x_plus": 0.6}, "physics": {"bendability": 7.9}}
NEAR_TOUCH_T, NEAR_TOUCH_T07, NEAR_TOUCH_GAP = 0.7712394, 0.3924096, 0.0049629


def system(data, degree=None):
    data = {**data, "numerics": {"discretiser": {"degree": degree}}} if degree else data
    scene = bf.validate(data)
    return build_system(scene, build_model(scene))


def test_carrying_a_polynomial_up_keeps_it_and_down_keeps_its_ends():
    rng = np.random.default_rng(3)
    values = rng.normal(size=13)  # degree 12 at its nodes
    up = carry_map(12, 20) @ values
    back = carry_map(20, 12) @ up
    assert np.allclose(back, values, rtol=0.0, atol=1e-13)  # the same polynomial
    down = carry_map(12, 8) @ values
    assert down[0] == pytest.approx(values[0], abs=1e-13) and down[-1] == pytest.approx(values[-1], abs=1e-13)


@pytest.mark.parametrize("degree", [8, 16, 40])
def test_a_state_carried_to_another_degree_keeps_menisci_volume_and_modes(degree):
    s = system({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}, 12)
    y = s.y0.copy()
    y[: s.N + 1] += 0.01 * np.sin(np.arange(s.N + 1))  # a state away from the initial one
    new, carried = s.at_resolution(0.0, y, degree)
    assert new.N == degree == new.resolution
    assert new.menisci(carried) == s.menisci(y)
    assert new.volume(carried) == pytest.approx(s.volume(y), rel=1e-14)


def test_the_modes_of_a_pinning_law_carry_over():
    s = system({"drop": {"volume": 0.2, "x_plus": 0.7}, "physics": {"bendability": 2.0, "wetting": {
        "name": "hysteresis", "theta_advancing": 11.0, "theta_receding": 5.0, "theta_ref": 8.0}}}, 12)
    new, _ = s.at_resolution(0.0, s.y0, 20)
    assert new.modes == s.modes and new.modes is not s.modes and dict(new.initial_modes) == dict(s.initial_modes)


def test_the_estimate_knows_a_resolved_state_from_one_that_is_not():
    resolved = system({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}, 24)
    y = bf.scenes.runner.integrate(resolved, bf.scenes.runner.RunSettings(t_end=0.3)).y_final
    quiet = resolved.spatial_error(0.3, y)
    assert quiet.rates < 1e-9 and quiet.gap < 1e-9
    # near touching, late in the run: the pressure layer at the closing front is not resolved
    # at degree 16 and the estimate says so, and says less at degree 32
    late = {}
    for degree in (16, 32):
        s = system(NEAR_TOUCH, degree)
        y = bf.scenes.runner.integrate(s, bf.scenes.runner.RunSettings(t_end=0.76)).y_final
        late[degree] = s.spatial_error(0.76, y)
    assert late[16].largest > 1e-3 and late[32].largest < late[16].largest
    assert 0.0 < late[16].decay < 1.0


def test_the_default_resolves_the_near_touching_case():
    """Degree 16 puts this front's end 0.8 % early with a gap 45 % too small; the default raises
    its degree as the gap closes and reaches the converged values to its accuracy."""
    result = bf.run(NEAR_TOUCH)
    assert result.status is bf.Status.REACHED_X1
    assert result.t[-1] == pytest.approx(NEAR_TOUCH_T, rel=1e-5)
    assert float(np.min(result.min_gap)) == pytest.approx(NEAR_TOUCH_GAP, rel=1e-2)
    used = result.summary()["resolution"]
    assert used["largest"] >= 64 and used["changes"] >= 3
    # its own estimates bound its errors (the converged values are known to 1e-7 and 1e-7)
    assert abs(result.t_X(0.7) - NEAR_TOUCH_T07) <= result.t_X_error(0.7) + 1e-7
    assert abs(float(np.min(result.min_gap)) - NEAR_TOUCH_GAP) <= result.min_gap_error + 1e-7


def test_near_touching_the_tolerances_follow_the_gap(monkeypatch):
    """The issue's accuracy, t_0.7 within 1e-5, holds near touching because the integrator's
    tolerances tighten as the gap closes: at the scene's rtol 1e-5 throughout the front's gap
    is held to rtol/gap and t_0.7 ends 1.9e-5 off (measured), beyond its own estimate."""
    followed = bf.run(NEAR_TOUCH)
    assert abs(followed.t_X(0.7) - NEAR_TOUCH_T07) <= 1e-5 * NEAR_TOUCH_T07  # measured 7.3e-6
    monkeypatch.setattr(GapTolerance, "follow", lambda self, stepper, system: None)
    fixed = bf.run(NEAR_TOUCH)
    assert abs(fixed.t_X(0.7) - NEAR_TOUCH_T07) > max(1e-5 * NEAR_TOUCH_T07, fixed.t_X_error(0.7))


def test_the_gap_estimate_covers_a_transient_the_steps_step_over():
    """A non-wetting drop's walls first dip below the flat start (by 2.04e-5 at t ~ 1e-6,
    degree 96 at rtol 1e-10), faster than the default's first steps grow: it records a dip of
    1.49e-5. Its estimate of the smallest gap bounds that (the rise to the neighbouring steps).
    The converged value here is degree 24 at rtol 1e-9, 8e-8 from degree 96 at rtol 1e-10."""
    scene = {"drop": {"volume": 0.4, "x_plus": 0.6}, "physics": {"bendability": -6.7033}}
    converged = bf.run(scene, {"numerics.discretiser.degree": 24, "numerics.rtol": 1e-9, "numerics.atol": 1e-12})
    default = bf.run(scene)
    error = abs(float(np.min(default.min_gap)) - float(np.min(converged.min_gap)))
    assert 1e-6 < error <= default.min_gap_error


def test_a_fixed_degree_stays_and_still_reports_its_error():
    result = bf.run(NEAR_TOUCH, {"numerics.discretiser.degree": 16})
    assert not result.transitions and set(result.resolution) == {16.0}
    assert result.summary()["resolution"]["accuracy"] is None
    # degree 16 is 45 % off in the gap here: its estimate says it is not small
    assert result.min_gap_error > 0.1 * float(np.min(result.min_gap))


def test_an_accuracy_with_a_fixed_degree_is_refused_naming_both():
    with pytest.raises(bf.SceneError, match="numerics.accuracy.*numerics.discretiser.degree"):
        bf.validate({**NEAR_TOUCH, "numerics": {"accuracy": 1e-6, "discretiser": {"degree": 16}}})
    with pytest.raises(bf.SceneError, match="numerics.accuracy"):
        bf.validate({**NEAR_TOUCH, "numerics": {"accuracy": 1e-6, "discretiser": {"name": "finite-volume"}}})
