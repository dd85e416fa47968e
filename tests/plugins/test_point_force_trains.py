"""Point-force trains against what is known independently of them: the superposed point-load
beam, the K-drop asymptote integrated on its own (:mod:`trains`), the supplement's single-drop
closed forms, and the conservation of every drop's undeformed volume."""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.clamped_clamped import ClampedClamped
from bendoframe_plugins.clamped_free import ClampedFree
from bendoframe_plugins.equal_angles import EqualAngles
from bendoframe_plugins.linear_taper import LinearTaper, LinearTaperParams
from bendoframe_plugins.parallel import Parallel
from bendoframe_plugins.point_force import PointForce
from bendoframe_plugins.point_force.beam import deflections
from bendoframe_plugins.point_force.system import PointForceSystem
from bendoframe_plugins.point_force.train import PointForceTrainSystem
from hypothesis import given
from hypothesis import strategies as st
from trains import asymptote, events, run_train, train_model

from bendoframe.interfaces import Status
from bendoframe.interfaces.model import Model
from bendoframe.testing import point_load_deflection
from bendoframe.toolkit.jacobian import GroupedJacobian

ROUND_OFF = 1e-13  # a few ulps of O(1) numbers after a 4 x 4 solve
SUPPORTS = {"clamped-free": ClampedFree(), "clamped-clamped": ClampedClamped()}


@given(support=st.sampled_from(sorted(SUPPORTS)),
       at=st.lists(st.floats(0.02, 0.98), min_size=1, max_size=5, unique=True).map(sorted),
       scale=st.floats(-10.0, 10.0))
def test_loads_superpose_the_point_load_solutions(support, at, scale):
    """The beam under K loads is the sum of K point-load deflections (the beam is linear and
    its conditions homogeneous): against the kit's own 8 x 8 solve for one load at a time."""
    conditions = SUPPORTS[support].conditions()
    forces = scale * np.linspace(1.0, 0.2, len(at))
    x = np.linspace(0.0, 1.0, 41)
    expected = sum(f * point_load_deflection(conditions, a, x) for f, a in zip(forces, at))
    got = deflections(conditions, np.array(at), forces, x)
    assert np.allclose(got, expected, rtol=0.0, atol=ROUND_OFF * max(1.0, abs(scale)))


def test_a_train_is_built_and_declared():
    model = train_model(ClampedFree(), [(0.05, 0.3), (0.05, 0.7)], 5.0)
    assert PointForce.capabilities.refusal(model, "point-force") is None
    assert isinstance(PointForce().build(model), PointForceTrainSystem)


@pytest.mark.parametrize("geometry", [None, LinearTaper(LinearTaperParams(alpha=0.3))])
def test_a_train_of_one_is_the_single_drop_system(geometry):
    """With one drop the train's beam, speeds and Jacobian are the single-drop system's (the
    same equations through another assembly: to round-off), and so is a whole run."""
    single = PointForceSystem(Model(bendability=-4.0, volume=0.08, x_plus0=0.6, support=ClampedFree(),
                                    geometry=geometry or Parallel(), wetting=EqualAngles()))
    train = PointForceTrainSystem(train_model(ClampedFree(), [(0.08, 0.6)], -4.0, geometry=geometry))
    y = np.array([0.5, 0.61])
    assert np.allclose(train.rhs(0.0, y), single.rhs(0.0, y), rtol=ROUND_OFF, atol=0.0)
    jac = [GroupedJacobian(s.rhs, s.jac_sparsity, True)(0.0, y).toarray() for s in (train, single)]
    assert np.allclose(jac[0], jac[1], rtol=ROUND_OFF, atol=ROUND_OFF)
    runs = [run_train(s, rtol=1e-10) for s in (train, single)]
    assert runs[0].status is runs[1].status is Status.REACHED_X1
    # the same arithmetic up to round-off: the integrators' steps agree, and with them the path
    assert runs[0].t[-1] == pytest.approx(runs[1].t[-1], rel=1e-10)


@pytest.mark.parametrize("nu", [5.0, -5.0])
def test_a_train_of_one_takes_the_supplements_time_S45(nu):
    """t_X = 6 (1 - X) / (|nu| V_hat X), the time for x_+ to go from X to 1 (eq. S45)."""
    traj = run_train(PointForceTrainSystem(train_model(ClampedFree(), [(0.05, 0.7)], nu)), rtol=1e-11)
    assert traj.status is Status.REACHED_X1
    # Radau at rtol 1e-11: a global error of a few rtol (GLOBAL_ERROR_PER_RTOL), so 1e-9 is safe
    assert traj.t[-1] == pytest.approx(6 * (1 - 0.7) / (abs(nu) * 0.05 * 0.7), rel=1e-9)


def _check_against_asymptote(traj, expected, labels, rtol):
    """The run's merges and departures, its end and every drop's front along the way, as the
    asymptote has them."""
    got = events(traj)
    assert [(k, d) for k, d, _ in got] == [(k, d) for k, d, _ in expected.events[: len(got)]]
    assert len(expected.events) == len(got) + 1  # the last drop's departure ends the run
    times = [t for *_, t in got] + [traj.t[-1]]
    assert np.allclose(times, [t for *_, t in expected.events], rtol=rtol, atol=0.0)
    for label in labels:
        fronts = traj.drop_x_plus[:, label]
        here = np.isfinite(fronts) & (traj.t < times[-1] * (1.0 - 1e-6))
        there = np.array([expected.front(label, t) for t in traj.t[here]])
        assert np.allclose(fronts[here], there, rtol=0.0, atol=rtol), label


@pytest.mark.parametrize("nu", [5.0, -5.0])
def test_three_drops_on_a_free_strip_follow_the_asymptote(nu):
    """Clamped/free: the front drops leave one by one, each at the asymptote's time. The law
    depends on |nu| only, so both signs give the same run."""
    drops = [(0.05, 0.3), (0.02, 0.5), (0.04, 0.8)]
    traj = run_train(PointForce().build(train_model(ClampedFree(), drops, nu)), rtol=1e-10)
    expected = asymptote(ClampedFree().conditions(), drops, nu, t_end=1e4)
    assert traj.status is Status.REACHED_X1
    assert [k for k, *_ in expected.events] == ["left", "left", "left"]
    # both integrate the same ODE at rtol 1e-10 and 1e-12: their global errors (a few rtol)
    # and G_x's differencing error (~1e-11) leave the times within 1e-8
    _check_against_asymptote(traj, expected, range(3), rtol=1e-8)


def test_two_drops_between_clamps_merge_as_the_asymptote_says():
    """Clamped/clamped: both drops are drawn to the centre and meet; the merged drop (its load
    at its front) comes to rest with its front at the centre, where G(s, s) is largest."""
    drops = [(0.1, 0.3), (0.1, 0.85)]
    traj = run_train(PointForce().build(train_model(ClampedClamped(), drops, 5.0)), rtol=1e-10,
                     rest_speed=1e-9)
    expected = asymptote(ClampedClamped().conditions(), drops, 5.0, t_end=traj.t[-1])
    assert traj.status is Status.EQUILIBRIUM
    (kind, merged, t), = events(traj)
    assert (kind, merged) == ("merged", (0, 1)) == expected.events[0][:2]
    assert t == pytest.approx(expected.events[0][2], rel=1e-8)  # as above
    # at rest: the mean speed is below 1e-9 over the latest half of the run, and the approach
    # is exponential with the decay time 48 / (|nu| V) = 48: within 1e-9 * 48 * a margin of 2
    assert abs(traj.drop_x_plus[-1, 0] - 0.5) < 1e-9 * 48 * 2


def test_every_drop_keeps_its_volume_and_a_merge_sums_them():
    """In a parallel channel each rear moves exactly as its front (the same row of the ODE), so
    every length is a linear invariant of the integrator: kept to round-off between events;
    the merged drop holds the two volumes, and a departure leaves the others' alone."""
    drops = [(0.1, 0.3), (0.05, 0.6), (0.1, 0.85)]
    traj = run_train(PointForce().build(train_model(ClampedClamped(), drops, 5.0)), rtol=1e-9)
    volumes = traj.drop_volume
    for j, (v, _) in enumerate(drops):
        alive = np.isfinite(volumes[:, j])
        before = alive & (traj.t <= events(traj)[0][2])
        assert np.allclose(volumes[before, j], v, rtol=0.0, atol=ROUND_OFF)
    kinds = [k for k, *_ in events(traj)]
    assert kinds == ["merged", "merged"]
    assert volumes[-1, 0] == pytest.approx(0.25, abs=ROUND_OFF)  # all three in one drop


def test_departures_leave_the_other_volumes_alone():
    drops = [(0.05, 0.4), (0.05, 0.8)]
    traj = run_train(PointForce().build(train_model(ClampedFree(), drops, 5.0)), rtol=1e-9)
    (kind, gone, t), = events(traj)
    assert (kind, gone) == ("left", (1,))
    assert np.allclose(traj.drop_volume[:, 0], 0.05, rtol=0.0, atol=ROUND_OFF)
    assert np.all(np.isnan(traj.drop_volume[traj.t > t, 1]))


def test_in_a_taper_each_drop_keeps_its_undeformed_volume():
    """The integral of h0 over each drop has a vanishing rate (the rear follows the front at
    h0(x_+) / h0(x_-) times its speed): kept to the integrator's tolerance."""
    drops = [(0.1, 0.35), (0.1, 0.7)]
    taper = LinearTaper(LinearTaperParams(alpha=0.3))
    traj = run_train(PointForce().build(train_model(ClampedFree(), drops, -5.0, geometry=taper)), rtol=1e-10)
    first = events(traj)[0][2]
    for j in range(2):
        v = traj.drop_volume[traj.t <= first, j]
        # the rates cancel exactly only in exact arithmetic of the ODE: 100 rtol of drift
        assert np.max(np.abs(v / v[0] - 1.0)) < 1e-8
