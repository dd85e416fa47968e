"""A terminal event is reported only where the state bears it out; otherwise the run is failed.

The finite-volume scheme is limited by round-off for short drops (its meniscus speeds are
fifth differences, amplified like (cells / V_hat)^5): the cases below are ones it cannot
represent. They are built directly, past the scene-level refusals, so that what is tested
is the controller's report, not the refusal.
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.interfaces import Event, Status
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings


def _system(volume: float, cells: int):
    # tight tolerances only so that a drop this short validates (the model does not hold them)
    scene = bf.validate({"drop": {"volume": volume, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                         "numerics": {"discretiser": {"name": "finite-volume", "cells": 100},
                                      "rtol": 1e-10, "atol": 1e-13}})
    model = bf.build_model(scene)
    # the centred closure, whose dry cubics at this volume cross the walls from the start
    return default_plugins()["discretiser"].create(
        "finite-volume", {"cells": cells, "meniscus_closure": "centred"}).build(model)


def test_a_crossed_initial_state_is_failed_not_a_touch():
    """V_hat = 1e-8 on 50 cells: the initial dry cubics cross the walls (min gap ~ -3e4)."""
    traj = integrate(_system(1e-8, 50), RunSettings(t_end=1.0, max_wall_s=60.0))
    assert traj.status is Status.FAILED
    assert "initial state" in traj.message and traj.min_gap[0] < 0.0


@pytest.mark.parametrize(("volume", "cells", "rtol"), [(1e-3, 400, 1e-6), (1e-3, 100, 1e-6)])
def test_a_drop_past_the_round_off_floor_never_reports_a_touch_its_state_lacks(volume, cells, rtol):
    """Far past the finite-volume round-off floor (the scheme refuses these scenes; the system
    is run directly). While the evaluation added rounding of its own, the interpolant dipped
    through touch_gap at t = 1e-15 with the state open; now the steps grind. Either way the
    run must not end ``walls_touch`` with an open gap: within the wall-clock limit it is
    ``failed``, saying why."""
    traj = integrate(_system(volume, cells), RunSettings(t_end=1.0, rtol=rtol, atol=rtol * 1e-3, max_wall_s=5.0))
    assert traj.status is not Status.WALLS_TOUCH or traj.min_gap[-1] <= 1e-3
    if traj.status is Status.FAILED:
        assert traj.message


@pytest.mark.parametrize(("gap", "status"), [(0.5, Status.FAILED), (1e-3, Status.WALLS_TOUCH),
                                             (1.005e-3, Status.WALLS_TOUCH), (math.nan, Status.FAILED)])
def test_a_located_touch_stands_only_if_the_state_there_has_the_gap(gap, status):
    """The controller's check of a located walls_touch against the state where it was
    located: within 1 % of touch_gap (the interpolant's error) it stands, else failed."""
    from bendoframe.solver.controller import Controller

    fake = SimpleNamespace(system=SimpleNamespace(min_gap=lambda y: (gap, 1.0)),
                           settings=SimpleNamespace(touch_gap=1e-3))
    stop = Controller._terminal(fake, Event(Status.WALLS_TOUCH, lambda t, y: 0.0), 0.5, np.zeros(3))
    assert stop.status is status
    if status is Status.FAILED:
        assert "walls_touch located at t=0.5" in stop.message and "run.touch_gap" in stop.message


def test_an_event_without_a_sign_change_in_its_bracket_is_not_located_by_root_finding():
    """An event whose interpolant stays positive while the accepted state crosses fires at
    the step's end, without asking a root finder for a bracket that has no sign change."""
    from bendoframe.solver.events import first_crossing

    def dense(t):
        return np.array([1.0])  # the interpolant never crosses

    event = Event(Status.REACHED_X1, lambda t, y: y[0] - 0.5)
    found = first_crossing([event], dense, 0.0, 1.0, np.array([0.0]))  # ... the state does
    assert found == (event, 1.0)


def test_the_wall_clock_ends_a_run_failed_with_the_path_so_far():
    traj = integrate(_system(0.3, 40), RunSettings(t_end=1e3, max_wall_s=1e-9))
    assert traj.status is Status.FAILED and "run.max_wall_s" in traj.message
    assert traj.t.size >= 2  # the first step is kept
