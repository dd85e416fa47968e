"""A run reports how it ended only from a state a drop can have; else it ends ``failed``.

Each clause of :func:`~bendoframe.solver.final_state.implausible` has its test on a stand-in
system whose menisci and smallest gap are given; then two whole runs: one accepted at an
absolute tolerance that lets the menisci cross (it would have ended ``walls_touch``), and
one valid run whose status and numbers the check leaves alone.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.interfaces import Status
from bendoframe.scenes.runner import build_system, resolution_control, run_settings
from bendoframe.solver.final_state import implausible
from bendoframe.solver.integrate import integrate

TOUCH = 1e-3


class _Stand:
    """A system reduced to what the check reads: the drops' menisci and the smallest gap."""

    def __init__(self, menisci, gap: float = 0.5) -> None:
        self.menisci_rows = np.array(menisci, dtype=float)
        self.labels = tuple(range(len(self.menisci_rows)))
        self.gap = gap

    def drop_menisci(self, y):
        return self.menisci_rows

    def min_gap(self, y):
        return self.gap, 0.25


def test_a_drop_with_room_between_its_menisci_and_an_open_gap_passes():
    assert implausible(_Stand([[0.4, 0.7]]), np.zeros(3), Status.T_END, TOUCH) is None


def test_a_non_finite_state_is_refused():
    assert "not finite" in implausible(_Stand([[0.4, 0.7]]), np.array([0.0, math.inf]), Status.T_END, TOUCH)


def test_a_non_finite_meniscus_is_refused():
    assert "meniscus" in implausible(_Stand([[math.nan, 0.7]]), np.zeros(3), Status.REACHED_X1, TOUCH)


@pytest.mark.parametrize("menisci", [[[0.7, 0.4]], [[0.5, 0.5]]])
def test_crossed_or_coincident_menisci_are_refused(menisci):
    reason = implausible(_Stand(menisci), np.zeros(3), Status.EQUILIBRIUM, TOUCH)
    assert "the drop has x_-" in reason and "crossed" in reason


def test_a_train_names_the_drop_whose_menisci_crossed():
    reason = implausible(_Stand([[0.1, 0.2], [0.6, 0.55]]), np.zeros(3), Status.T_END, TOUCH)
    assert reason.startswith("drop 1 ")


def test_a_non_finite_gap_is_refused():
    assert "not finite" in implausible(_Stand([[0.4, 0.7]], math.nan), np.zeros(3), Status.T_END, TOUCH)


@pytest.mark.parametrize("status", [Status.T_END, Status.REACHED_X0, Status.REACHED_X1, Status.EQUILIBRIUM])
def test_a_negative_gap_without_a_touch_is_refused(status):
    assert "walls have crossed" in implausible(_Stand([[0.4, 0.7]], -1e-9), np.zeros(3), status, TOUCH)


@pytest.mark.parametrize(("gap", "passes"), [(TOUCH, True), (-0.5 * TOUCH, True), (-2 * TOUCH, False),
                                             (-0.66, False)])
def test_a_touch_stands_down_to_minus_touch_gap(gap, passes):
    """walls_touch is located at h = touch_gap; an overshoot below -touch_gap is a crossing."""
    reason = implausible(_Stand([[0.4, 0.7]], gap), np.zeros(3), Status.WALLS_TOUCH, TOUCH)
    assert (reason is None) is passes


SCENE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
         "run": {"profiles": 0}}


def _run_past_validation(**settings):
    """The scene run with solver settings its validation refuses (a drop shorter than the
    tolerances resolve): what the controller reports, not the refusal, is tested."""
    scene = bf.validate(SCENE)
    system = build_system(scene, bf.build_model(scene))
    return integrate(system, replace(run_settings(scene), **settings),
                     resolution=resolution_control(scene, system))


def test_a_run_whose_menisci_crossed_ends_failed_not_walls_touch():
    """BDF at atol = 0.9, nearly the whole channel: its steps let x_- pass x_+ (found by the
    hostile runs; the interpolant then crosses touch_gap). The run is failed, with the path."""
    traj = _run_past_validation(method="BDF", atol=0.9)
    assert traj.status is Status.FAILED
    assert "would end walls_touch" in traj.message and "crossed" in traj.message
    assert traj.t.size >= 2  # the path so far is kept


def test_a_run_at_a_huge_atol_fails_and_prints_no_warning(recwarn):
    """atol = 0.5 at the default scheme: its Newton iterates overflow (each such iterate a
    failed iteration, retried smaller: tests/solver), and the steps it accepts put the walls
    through each other; the run ends failed, and no RuntimeWarning reaches the user (numpy's
    default is to warn; a run raises inside)."""
    with np.errstate(all="warn"):
        traj = _run_past_validation(atol=0.5)
    assert traj.status is Status.FAILED and ("overflow" in traj.message.lower() or "crossed" in traj.message)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_a_valid_run_keeps_its_status_and_numbers():
    """The reference scene at degree 8: reached_x1, t_0.7 to the six digits its example records
    (0.972073, bendoframe/examples/reference.toml; degree 8 is within 1e-6 of it)."""
    result = bf.run(SCENE, {"numerics.discretiser.degree": 8})
    assert result.status is Status.REACHED_X1
    assert result.t_X(0.7) == pytest.approx(0.972073, rel=1e-5)


def test_a_train_is_checked_where_drops_merge_or_leave(monkeypatch):
    """The check runs at a transition too (status ``None``: the run goes on in another system):
    a stand-in that refuses every transition state ends the two-drop example there, failed,
    naming the transition, instead of going on from a state no drop can have."""
    from bendoframe.solver import controller

    def refusing_transitions(system, y, status, touch_gap):
        return "a stand-in refusal" if status is None else implausible(system, y, status, touch_gap)

    monkeypatch.setattr(controller, "implausible", refusing_transitions)
    result = bf.run("example:two_drops", {"run.profiles": 0})
    assert result.status is Status.FAILED
    assert result.message.split(" at t=")[0] in ("merged", "left") and "a stand-in refusal" in result.message
