"""Contact-angle hysteresis: pinning by events, trapping, and the zero-window limit."""

from __future__ import annotations

import numpy as np
import pytest
from effect_runs import run, scene, trajectory_with_grouped_jacobian

import bendoframe as bf
from bendoframe.interfaces import MeniscusMode, Side

Status = bf.Status


def hysteresis(advancing: float, receding: float, ref: float = 30.0) -> dict:
    return {
        "name": "hysteresis",
        "theta_advancing": advancing,
        "theta_receding": receding,
        "theta_ref": ref,
    }


def _well_formed(changes: list[dict]) -> None:
    """Both menisci get a mode at t = 0; then each change leaves the mode the last one set."""
    assert [(c["t"], c["before"]) for c in changes[:2]] == [(0.0, None), (0.0, None)]
    assert {c["side"] for c in changes[:2]} == {"minus", "plus"}
    times = [c["t"] for c in changes]
    assert times == sorted(times)
    last = {}
    for c in changes:
        assert c["before"] == last.get(c["side"]) and c["after"] != c["before"]
        last[c["side"]] = c["after"]


def test_zero_window_is_equal_angles():
    # With theta_a = theta_r = theta_ref the advancing and receding pressures are both
    # -nu / h, a turning meniscus needs no restart, and every step is the equal-angles one.
    zero = hysteresis(30.0, 30.0)
    plain = trajectory_with_grouped_jacobian(scene())
    same = trajectory_with_grouped_jacobian(scene(physics={"wetting": zero}))
    assert same.status is plain.status is Status.REACHED_X1
    assert np.array_equal(same.t, plain.t) and np.array_equal(same.x_plus, plain.x_plus)
    assert np.array_equal(same.x_minus, plain.x_minus)
    changes = same.state_changes
    _well_formed(changes)
    assert all(c["after"] != "pinned" for c in changes)
    # The rear turns round: it advances at first (the drop spreads) and then recedes.
    assert any(c["side"] == "minus" and c["after"] == "receding" for c in changes)


def test_zero_window_matches_the_default_run_to_newton_tolerance():
    # The default equal-angles run may use another (exact) Jacobian; the Newton iterates
    # then differ within the Newton tolerance, far below rtol = 1e-5 (measured: 5e-9).
    a = run().t_X(0.7)
    b = run(physics={"wetting": hysteresis(30.0, 30.0)}).t_X(0.7)
    assert b == pytest.approx(a, rel=1e-7)


@pytest.fixture(scope="module")
def trapped():
    """A 20-degree window: the drop that reaches the end at equal angles is trapped."""
    return trajectory_with_grouped_jacobian(
        scene(physics={"wetting": hysteresis(40.0, 20.0)}), with_system=True
    )


def test_a_wide_window_traps_a_drop_that_would_reach_the_end(trapped):
    _, traj = trapped
    assert run().status is Status.REACHED_X1
    assert traj.status is Status.PINNED
    assert traj.x_plus[-1] < 0.8
    changes = traj.state_changes
    _well_formed(changes)
    final = {c["side"]: c["after"] for c in changes}
    assert final == {"minus": "pinned", "plus": "pinned"}
    # Pinned menisci hold still from the moment each pins.
    for side, path in (("minus", np.array(traj.x_minus)), ("plus", np.array(traj.x_plus))):
        t_pin = max(c["t"] for c in changes if c["side"] == side)
        after = path[np.array(traj.t) >= t_pin]
        assert np.ptp(after) < 1e-12


def test_a_trapped_drop_rests_inside_both_windows(trapped):
    # At rest the pressure is uniform (eq. S13 with zero flux), and the pressure holding
    # each pinned meniscus lies between its receding and advancing values.
    system, traj = trapped
    y, t = traj.y_final, traj.t[-1]
    law = system.model.wetting
    pressures = {}
    for side in Side:
        assert system.modes[side] is MeniscusMode.PINNED
        p = system.pinned_pressure(side, t, y)
        p_r, p_a = law.window(system.meniscus_state(side, t, y))
        # A trapped drop typically stops on the edge of a window (the front stops where its
        # pressure is p_a, the rear where it is p_r), so the inclusion holds to the rest
        # criterion's resolution, rest_tolerance |nu|, and no better.
        slack = law.rest_tolerance * 5.0
        assert p_r - slack <= p <= p_a + slack
        pressures[side] = p
    # The rest event fires where |p_+ - p_-| reaches rest_tolerance |nu| (located by brentq
    # on the dense output, so to within a part in 1e3 of it).
    assert abs(pressures[Side.PLUS] - pressures[Side.MINUS]) <= law.rest_tolerance * 5.0 * (
        1 + 1e-3
    )


def test_a_narrow_window_pins_unpins_and_still_arrives_late():
    # A 2-degree window: the rear pins when it turns round, unpins to recede, and the drop
    # still reaches the end, later than with equal angles (hysteresis resists motion).
    r = run(physics={"wetting": hysteresis(31.0, 29.0)})
    assert r.status is Status.REACHED_X1
    _well_formed(r.state_changes)
    rear = [c for c in r.state_changes if c["side"] == "minus"]
    first_pin = min(c["t"] for c in rear if c["after"] == "pinned")
    assert any(c["before"] == "pinned" and c["after"] == "receding" and c["t"] > first_pin for c in rear)
    assert r.t_X(0.7) > run().t_X(0.7)


def test_state_changes_are_saved_and_reloaded(tmp_path):
    r = run(physics={"wetting": hysteresis(40.0, 20.0)})
    assert r.status is Status.PINNED and r.summary()["state_changes"] == r.state_changes
    again = bf.Result.load(r.save(tmp_path / "trapped.npz"))
    assert again.state_changes == r.state_changes and again.status is Status.PINNED


@pytest.mark.parametrize(
    ("law", "field"),
    [
        (hysteresis(20.0, 40.0), "theta_receding"),
        (hysteresis(40.0, 20.0, ref=90.0), "theta_ref"),
        ({"name": "hysteresis", "theta_advancing": 40.0, "theta_receding": 20.0}, "theta_ref"),
    ],
)
def test_bad_hysteresis_parameters_name_the_field(law, field):
    with pytest.raises(bf.SceneError, match=field):
        scene(physics={"wetting": law})


def test_a_window_of_the_wrong_sign_is_refused():
    # nu > 0 says cos(theta_ref) > 0; theta_ref = 120 degrees contradicts it.
    with pytest.raises(ValueError, match="theta_ref"):
        run(physics={"wetting": hysteresis(130.0, 110.0, ref=120.0)})
