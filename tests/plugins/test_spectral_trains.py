"""The spectral-pressure train against what it must reduce to or keep: the single-drop scheme for
one drop, every drop's volume, and a continuous wall across a merge."""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.clamped_clamped import ClampedClamped
from bendoframe_plugins.clamped_free import ClampedFree
from bendoframe_plugins.equal_angles import EqualAngles
from bendoframe_plugins.linear_taper import LinearTaper, LinearTaperParams
from bendoframe_plugins.parallel import Parallel
from bendoframe_plugins.spectral_pressure import SpectralPressure
from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem
from bendoframe_plugins.spectral_pressure.train.initial_state import flattest_train_state
from bendoframe_plugins.spectral_pressure.train.system import SpectralTrainSystem
from trains import events, run_train, train_model

from bendoframe.interfaces import Status
from bendoframe.interfaces.model import Model
from bendoframe.interfaces.observer import Observer

#: Both schemes solve the same equations for one drop through other assemblies (the support's
#: 4 x 4 system on the drop's cubic, against the strip carried from x = 0): the same numbers
#: to round-off, ~1e-15 relative, and 1e-10 leaves the margin the brief's contract asks for.
SAME = 1e-10


def _train(support, drops, nu, degree=12, geometry=None):
    model = train_model(support, drops, nu, geometry=geometry)
    return SpectralPressure(SpectralPressure.Params(degree=degree)).build(model)


def _one(support, geometry, nu=5.0, volume=0.3, x_plus=0.7, degree=12):
    """The single-drop scheme and a train of that one drop."""
    single = SpectralPressureSystem(Model(bendability=nu, volume=volume, x_plus0=x_plus, support=support,
                                          geometry=geometry, wetting=EqualAngles()), degree)
    model = train_model(support, [(volume, x_plus)], nu, geometry=geometry)
    train = SpectralTrainSystem(model, degree, (0,), np.zeros(degree + 3), np.array([single.volume(single.y0)]))
    train._y0 = flattest_train_state(train)
    return single, train


CASES = [(ClampedFree(), Parallel()), (ClampedClamped(), LinearTaper(LinearTaperParams(alpha=0.2)))]


@pytest.mark.parametrize(("support", "geometry"), CASES, ids=["clamped-free", "clamped-clamped-taper"])
def test_a_train_of_one_is_the_single_drop_scheme(support, geometry, rng):
    """Balances, Jacobian and a whole run of a train of one drop are the single-drop scheme's."""
    single, train = _one(support, geometry)
    # the flattest start is a least-squares fit whose nearly-null pressure modes move no liquid:
    # the states agree to the fit's round-off, the masses they hold to 1e-10
    assert np.allclose(train.masses(0.0, train.y0), single.masses(0.0, single.y0), rtol=0.0, atol=SAME)
    y = single.y0 + 1e-3 * rng.standard_normal(single.y0.size)
    for a, b in zip(train.balance(0.3, y), single.balance(0.3, y)):
        assert np.allclose(a, b, rtol=SAME, atol=SAME * np.max(np.abs(b)))
    for a, b in zip(train.balance_jacobian(0.3, y), single.balance_jacobian(0.3, y)):
        assert np.allclose(a, b, rtol=SAME, atol=SAME * np.max(np.abs(b)))
    # a whole run from the same state (one drop's state has the same layout in both): the same
    # steps to the same end. Not step by step: in the flat start's layer the local error is set
    # by round-off, so the step sizes there differ at 1e-7 (measured) and the path follows
    # them; the layer decays, and the ends agree to round-off (measured 7e-15 and 8e-13)
    train._y0 = single.y0
    runs = [run_train(system, rtol=1e-8) for system in (train, single)]
    assert runs[0].status is runs[1].status
    assert runs[0].stats["steps"] == runs[1].stats["steps"]
    assert runs[0].t[-1] == pytest.approx(runs[1].t[-1], rel=SAME)
    assert np.allclose(runs[0].y_final, runs[1].y_final, rtol=SAME, atol=SAME * np.max(np.abs(runs[1].y_final)))


@pytest.mark.parametrize(("support", "geometry"), CASES, ids=["clamped-free", "clamped-clamped-taper"])
def test_a_train_of_one_draws_the_single_drops_wall(support, geometry, rng):
    """The train's wall profiles, all states in one pass, are the single-drop scheme's for a
    train of one; for three drops they are the strip's own gaps at every drop's quadrature
    points (computed by another route, the integrals' end values and the cubic's powers), the
    clamp's h = h0 at x = 0, and continuous at every meniscus (eq. S16)."""
    single, train = _one(support, geometry)
    x = np.concatenate([np.linspace(0.0, 1.0, 101), single.menisci(single.y0)])
    states = single.y0 + 1e-3 * rng.standard_normal((3, single.y0.size))
    assert np.allclose(train.profiles(states, x), single.profiles(states, x), rtol=SAME, atol=SAME)
    three = _train(support, [(0.1, 0.3), (0.15, 0.6), (0.1, 0.9)], 5.0, geometry=geometry)
    states = three.y0 + 1e-3 * rng.standard_normal((4, three.y0.size)) * (np.arange(three.y0.size) < three.P)
    g = three.gaps_of(states)
    _, a, _ = three.split(states)
    for s, state in enumerate(states):
        at_nodes = (a[s][:, None] + g.lengths[s][:, None] * three.zq).ravel()
        assert np.allclose(three.profile(state, at_nodes), g.h[s].ravel(), rtol=0.0, atol=SAME)
    menisci = three.drop_menisci(three.y0).ravel()
    x = np.concatenate([[0.0], menisci - 1e-9, menisci + 1e-9])
    h = three.profiles(states, x)
    assert np.allclose(h[:, 0], geometry.h0(np.zeros(1)), rtol=0.0, atol=SAME)  # clamped at x = 0
    # either side of a meniscus, 2e-9 apart: equal to the slope's share, |h_x| 2e-9 < 1e-8
    assert np.allclose(h[:, 1:7], h[:, 7:], rtol=0.0, atol=1e-8)


@pytest.mark.parametrize(("support", "drops", "nu"), [
    (ClampedFree(), [(0.2, 0.45), (0.2, 0.75)], 5.0),  # they merge, then the merged drop leaves
    (ClampedFree(), [(0.1, 0.3), (0.05, 0.5), (0.1, 0.8)], -5.0),  # the front two leave in turn
    (ClampedClamped(), [(0.15, 0.3), (0.15, 0.85)], 5.0),  # they meet at the centre
])
def test_every_drop_keeps_its_volume(support, drops, nu):
    """Each drop's volume is an invariant of its own tested balances (its masses sum to it), put
    back after every step by its own pressure shift: kept to round-off between events, the two
    summed through a merge, the others' unchanged when a drop leaves."""
    traj = run_train(_train(support, drops, nu), rtol=1e-7)
    volumes, moves = traj.drop_volume, events(traj)
    assert moves, "expected a merge or a departure"
    times = [0.0] + [t for *_, t in moves] + [np.inf]
    # round-off of volumes ~0.1-0.4 summed over ~100 quadrature points: a few ulps, ~1e-16
    round_off = 1e-14
    held = np.array([v for v, _ in drops])
    for (kind, labels, _), start, end in zip(moves + [("end", (), 0.0)], times[:-1], times[1:]):
        between = (traj.t > start) & (traj.t < end) if start > 0.0 else traj.t < end
        alive = ~np.isnan(held)
        assert np.allclose(volumes[between][:, alive], held[alive], rtol=0.0, atol=round_off), kind
        if kind == "merged":
            held[labels[0]], held[labels[1]] = held[labels[0]] + held[labels[1]], np.nan
        elif kind == "left":
            held[labels[0]] = np.nan
        assert np.all(np.isnan(volumes[traj.t > end][:, np.isnan(held)]))


class _Before(Observer):
    """Keeps the system and state each time the run goes on in another system."""

    name = "before-a-change"

    def __init__(self) -> None:
        super().__init__()
        self.last, self.kept = None, []

    def accepted(self, step):
        self.last = step

    def changing(self) -> None:
        self.kept.append((self.last.system, self.last.t, self.last.y))

    def value(self):
        return None


def _merge_jump(support, drops, degree) -> tuple[float, float]:
    """The largest change of the wall h on 0 <= x <= 1 between the train just before the merge
    and the merged train at the same time, and the largest deflection there."""
    from bendoframe.solver.integrate import integrate
    from bendoframe.solver.settings import RunSettings

    before = _Before()
    integrate(_train(support, drops, 5.0, degree), RunSettings(t_end=1e5, method="Radau", rtol=1e-9, atol=1e-12),
              observers=[before])
    old, t, y = before.kept[0]
    (merge,) = [move for move in old.transitions() if move.kind == "merged"]
    new, carried, _ = merge.make(t, y)
    x = np.linspace(0.0, 1.0, 2001)
    wall = old.profile(y, x)
    return float(np.max(np.abs(new.profile(carried, x) - wall))), float(np.max(np.abs(1.0 - wall)))


@pytest.mark.parametrize(("support", "drops"), [(ClampedFree(), [(0.2, 0.45), (0.2, 0.75)]),
                                                (ClampedClamped(), [(0.15, 0.3), (0.15, 0.85)])])
def test_the_wall_is_continuous_across_a_merge(support, drops):
    """At the merge the merged drop's pressure is the two drops' pressures interpolated at its own
    nodes; where they meet the two slopes differ (each meniscus moved at its own speed), so the
    interpolant of that kinked pressure converges algebraically, like N^-2: the wall's jump is the
    scheme's interpolation error there and nothing else. Measured (clamped/free): 1.9e-5 at
    degree 12, 5.1e-6 at 24, 1.8e-6 at 32, against a tip deflection of 0.74; clamped/clamped
    (drops meeting symmetrically, their slopes nearly equal): 9e-10 at 12, 2e-10 at 24."""
    jump_12, deflection = _merge_jump(support, drops, 12)
    jump_24, _ = _merge_jump(support, drops, 24)
    assert jump_12 < 1e-4 * deflection  # five times the measured 2.6e-5 of it
    assert jump_24 < jump_12 / 2  # the interpolation error falls with the degree (measured 3.7x, 4x)


def test_the_last_drop_leaving_a_train_of_one_ends_the_run():
    _, train = _one(ClampedFree(), Parallel())
    traj = run_train(train, rtol=1e-7)
    assert traj.status is Status.REACHED_X1
    assert traj.x_plus[-1] == pytest.approx(1.0, abs=1e-12)


def test_after_a_drop_leaves_the_run_goes_on_from_a_step_of_its_own():
    """The strip springs back when a drop leaves, and the drop left relaxes to it in a layer a
    thousand times shorter than the last step: a stepper started with that step halves it a
    dozen times, failing Newton each time (14 failures, measured, before the run went on with a
    first step of its own choosing); now none, or a stray one."""
    traj = run_train(_train(ClampedFree(), [(0.1, 0.45), (0.1, 0.75)], 5.0, degree=8), rtol=1e-5)
    assert [kind for kind, *_ in events(traj)] == ["left"]
    assert traj.stats["newton_failures"] <= 2
