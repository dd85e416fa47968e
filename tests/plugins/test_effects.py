"""Effects beyond the paper: each absent unless named, each checked against physics.

The independent checks are limits with closed forms: a nearly rigid channel (|nu| << 1,
where bending adds only |nu| V x^2 / 6 to any speed) drains at the Poiseuille speed under
gravity, is driven by the Laplace-pressure difference of unequal angles, and loses its
front at the evaporation rate; the small-drop asymptotics of the supplement (eq. S45)
with the line force added to the point load; and the exact volume budget of evaporation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from effect_runs import run, scene, speed, trajectory_with_grouped_jacobian

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.interfaces.effect import TERMS
from bendoframe.solver import switching
from bendoframe.toolkit.effect_terms import EffectTerms

Status = bf.Status


def _cos(deg: float) -> float:
    return math.cos(math.radians(deg))


# -- absent unless named ------------------------------------------------------------------


def test_a_scene_without_effects_never_consults_one(monkeypatch):
    calls = []

    def spy(*args, **kwargs):
        calls.append(args)
        raise AssertionError("an effect was consulted")

    registry = default_plugins()["effect"]
    for name in registry.names():
        cls = registry.get(name)
        for term in (*TERMS, "check", "provides"):
            monkeypatch.setattr(cls, term, spy)
    monkeypatch.setattr(EffectTerms, "__init__", spy)
    monkeypatch.setattr(switching.Switching, "__init__", spy)
    result = run()
    assert result.status is Status.REACHED_X1 and calls == []
    with pytest.raises(AssertionError, match="consulted"):  # the spies do fire when named
        run(physics={"effects": [{"name": "inclination", "bond": 0.1, "angle": 5.0}]})


@pytest.fixture(scope="module")
def plain():
    """The reference drop with the grouped Jacobian, which every effect run uses."""
    return trajectory_with_grouped_jacobian(scene())


@pytest.mark.parametrize(
    "effect",
    [
        {"name": "inclination", "bond": 0.0, "angle": 30.0},
        {"name": "inclination", "bond": 0.7, "angle": 0.0},
        {"name": "evaporation", "rate": 0.0},
        {"name": "line-force", "ratio": 0.0},
    ],
)
def test_an_effect_of_zero_strength_changes_no_bit(effect, plain):
    # Same Jacobian on both sides (see effect_runs): then the guarded effect terms must add
    # exact zeros, so the two trajectories agree bit for bit.
    with_effect = trajectory_with_grouped_jacobian(scene(physics={"effects": [effect]}))
    assert with_effect.status is plain.status is Status.REACHED_X1
    assert np.array_equal(with_effect.t, plain.t)
    assert np.array_equal(with_effect.x_plus, plain.x_plus)
    assert np.array_equal(with_effect.x_minus, plain.x_minus)


# -- inclination --------------------------------------------------------------------------


def test_favourable_inclination_speeds_the_drop_up():
    flat = run().t_X(0.7)
    downhill = run(physics={"effects": [{"name": "inclination", "bond": 0.5, "angle": 30.0}]}).t_X(
        0.7
    )
    uphill = run(physics={"effects": [{"name": "inclination", "bond": 0.5, "angle": -30.0}]}).t_X(
        0.7
    )
    assert downhill < flat < uphill


def test_strongly_opposing_inclination_reverses_the_drop():
    # Gravity's speed Bo sin(beta) / 3 = 1/3 exceeds the bendotaxis speed at x_+ = 0.7
    # (about |nu| V x^2 / 6 = 0.12, and less than twice that at V = 0.3): the drop turns.
    r = run(
        physics={"effects": [{"name": "inclination", "bond": 2.0, "angle": -30.0}]},
        run={"t_end": 0.6},
    )
    assert r.status is Status.T_END
    assert r.x_plus[-1] < 0.7 - 0.05 and r.dx_plus[-1] < 0.0


def test_a_nearly_rigid_channel_drains_at_the_poiseuille_speed():
    # dx/dt = h^2 G / (3|nu|) = Bo sin(beta) / 3 for h = 1; bending adds |nu| V x^2/6 ~ 3e-4,
    # i.e. 0.3 % of 0.1: a 1 % tolerance holds the physics and not the solver.
    bond = 0.3
    r = run(
        physics={
            "bendability": 0.01,
            "effects": [{"name": "inclination", "bond": bond, "angle": 90.0}],
        },
        run={"t_end": 1.0},
    )
    assert speed(r.t, r.x_plus) == pytest.approx(bond / 3.0, rel=1e-2)
    assert speed(r.t, r.x_minus) == pytest.approx(bond / 3.0, rel=1e-2)


def test_inclination_needs_a_pressure_scale():
    with pytest.raises(bf.SceneError, match="bendability"):
        run(
            physics={
                "bendability": 0.0,
                "effects": [{"name": "inclination", "bond": 1.0, "angle": 10.0}],
            }
        )


# -- evaporation --------------------------------------------------------------------------


def test_evaporation_loses_exactly_its_budget():
    # The meniscus faces carry exactly -e_- and e_+, so the discrete volume falls at
    # exactly E: V(t) = V0 - E t at every step to accumulated round-off.
    rate = 0.05
    r = run(
        physics={"effects": [{"name": "evaporation", "rate": rate, "front_fraction": 0.3}]},
        run={"t_end": 1.0},
    )
    assert r.status is Status.T_END
    np.testing.assert_allclose(r.volume, 0.3 - rate * r.t, rtol=0.0, atol=1e-12)


def test_a_drop_evaporates_at_the_end_volume():
    rate, end = 0.3, 0.7
    r = run(physics={"effects": [{"name": "evaporation", "rate": rate, "end_fraction": end}]})
    assert r.status is Status.EVAPORATED
    assert r.volume[-1] == pytest.approx(
        end * 0.3, abs=1e-9
    )  # located by the event, to brentq's xtol
    assert r.t[-1] == pytest.approx((1.0 - end) * 0.3 / rate, abs=1e-9)


def test_evaporating_front_recedes_at_the_rate_in_a_rigid_channel():
    # h dx_+/dt = q - e_+ with q ~ 0 and h = 1: dx_+/dt = -E; the rear holds still. The
    # bending drift |nu| V x^2 / 6 ~ 2e-4 is 0.5 % of E = 0.05: tolerance 2 %.
    rate = 0.05
    r = run(
        physics={
            "bendability": 0.01,
            "effects": [{"name": "evaporation", "rate": rate, "front_fraction": 1.0}],
        },
        run={"t_end": 1.0},
    )
    assert speed(r.t, r.x_plus) == pytest.approx(-rate, rel=2e-2)
    assert abs(speed(r.t, r.x_minus)) < 2e-2 * rate


# -- line force ---------------------------------------------------------------------------


def test_line_force_follows_the_small_drop_asymptotics():
    # Eq. S45 with the point load -nu (V + 2 lambda) instead of -nu V: t_X scales like
    # 1 / (V + 2 lambda). At V = 0.1, nu = 1 the O(V) corrections largely cancel in the
    # ratio (measured: 0.497 against 0.5); 2 % bounds them.
    V, lam = 0.1, 0.05
    sections = {"drop": {"volume": V}, "numerics": {"discretiser": {"name": "spectral-pressure", "degree": 10}, "rtol": 1e-6}}
    plain = run(physics={"bendability": 1.0}, **sections).t_X(0.7)
    pulled = run(
        physics={"bendability": 1.0, "effects": [{"name": "line-force", "ratio": lam}]}, **sections
    ).t_X(0.7)
    assert pulled / plain == pytest.approx(V / (V + 2 * lam), rel=2e-2)


def test_line_force_sign_must_match_the_wettability():
    with pytest.raises(bf.SceneError, match="ratio"):
        run(physics={"bendability": 5.0, "effects": [{"name": "line-force", "ratio": -0.01}]})


# -- unequal angles -----------------------------------------------------------------------


def test_unequal_angles_with_equal_angles_is_equal_angles():
    same = {"name": "unequal-angles", "theta_minus": 40.0, "theta_plus": 40.0, "theta_ref": 40.0}
    a, b = run(), run(physics={"wetting": same})
    assert np.array_equal(a.t, b.t) and np.array_equal(a.x_plus, b.x_plus)


def test_unequal_angles_drive_a_rigid_channel_drop_by_the_laplace_difference():
    # Poiseuille flow under the pressure drop (p_- - p_+) / V with p = -nu c / (c_ref h):
    # dx/dt = (c_+ - c_-) / (3 V c_ref). Bending adds ~3e-4 to 0.19: tolerance 1 %.
    t_minus, t_plus, t_ref = 50.0, 40.0, 45.0
    law = {
        "name": "unequal-angles",
        "theta_minus": t_minus,
        "theta_plus": t_plus,
        "theta_ref": t_ref,
    }
    r = run(physics={"bendability": 0.01, "wetting": law}, run={"t_end": 0.5})
    expected = (_cos(t_plus) - _cos(t_minus)) / (3.0 * 0.3 * _cos(t_ref))
    assert speed(r.t, r.x_plus) == pytest.approx(expected, rel=1e-2)


# -- scenes -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("physics", "field"),
    [
        (
            {
                "wetting": {
                    "name": "unequal-angles",
                    "theta_minus": 30,
                    "theta_plus": 30,
                    "theta_ref": 90,
                }
            },
            "theta_ref",
        ),
        (
            {
                "wetting": {
                    "name": "unequal-angles",
                    "theta_minus": 30,
                    "theta_plus": 200,
                    "theta_ref": 30,
                }
            },
            "theta_plus",
        ),
        ({"effects": [{"name": "inclination", "bond": 1.0, "angle": 120.0}]}, "angle"),
        ({"effects": [{"name": "evaporation", "rate": -1.0}]}, "rate"),
        ({"effects": [{"name": "line-force"}]}, "ratio"),
    ],
)
def test_bad_effect_parameters_name_the_field(physics, field):
    with pytest.raises(bf.SceneError, match=field):
        scene(physics=physics)
