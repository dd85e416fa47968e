"""Runs advanced together equal the same runs advanced one at a time.

The batched integrator takes the single run's decisions case by case; only the arithmetic is
shared (stacked inverses where the single run factorises, one evaluation of many cases'
balances). So every case takes the same number of steps, with the same work counts (compared
exactly: a decision that flipped would show there), and its path differs from the single
run's by the round-off of the step-size control: an error estimate of a few tolerance units
carries the inverse's rounding, and the next step is its -1/4 power. Measured over the map's
cases: the step times differ by up to 6.3e-6 relative, the positions and speeds by 1.8e-6, the
volume by 1.3e-15, the reported times t_X by 2e-15 (an event is located on the physics, not
on the steps); the spatial estimates (errors of errors) by up to 10 %.
"""

from __future__ import annotations

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import load_plugins
from bendoframe.interfaces import Observer
from bendoframe.scenes.runner import build_model, build_system, resolution_control, run_settings
from bendoframe.solver.batch_bdf import BatchBDF
from bendoframe.solver.batch_integrate import integrate_batch, shares
from bendoframe.solver.batch_radau import BatchRadau
from bendoframe.solver.integrate import integrate

#: the path as a function of time, held to ten times the scene's rtol (the integrators' global
#: error per unit rtol is below 1: bendoframe.solver.settings); measured 1.8e-6 at rtol 1e-5
CURVES = ("x_minus", "x_plus", "min_gap", "drop_x_minus", "drop_x_plus")
#: what round-off alone moves (measured 1.3e-15; 1e-12 leaves room for longer runs)
EXACT = ("volume", "drop_volume", "resolution", "profile_x", "profile_h0")


def _prepared(scenes, watchers=None):
    runs = []
    for k, scene in enumerate(scenes):
        system = build_system(scene, build_model(scene))
        named = [spec.create() for spec in scene.run.observers]
        runs.append((system, run_settings(scene), named + list(watchers[k] if watchers else ()),
                     resolution_control(scene, system)))
    return runs


def _scene(nu=5.0, volume=0.3, x_plus=0.7, numerics=None, run=None, plugins=None, **physics):
    data = {"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu, **physics},
            "numerics": numerics or {}, "run": {"profiles": 0, **(run or {})}}
    return bf.validate(data, plugins) if plugins is not None else bf.validate(data)


def _same(alone, together, rtol: float, estimated_above: float = 1e-12) -> None:
    assert together.status == alone.status
    assert together.message.split(" t=")[0] == alone.message.split(" t=")[0]
    assert together.stats == alone.stats
    assert [{k: v for k, v in tr.items() if k != "t"} for tr in together.transitions] == \
        [{k: v for k, v in tr.items() if k != "t"} for tr in alone.transitions]
    if alone.status in (bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH, bf.Status.T_END):
        assert together.t[-1] == pytest.approx(alone.t[-1], rel=1e-10)  # the event, located on the physics
    # the steps at the same places (measured 8e-6 relative at rtol 1e-7: the controller's round-off)
    np.testing.assert_allclose(together.t, alone.t, rtol=1e-4, atol=1e-12)
    # a drop that loses liquid (a meniscus loss) has a volume that is a path like x_+, not an invariant
    kept = np.allclose(alone.volume, alone.volume[0], rtol=1e-10)
    curves, exact = (CURVES, EXACT) if kept else (CURVES + ("volume", "drop_volume"), EXACT[2:])
    for name in curves:
        a, b = np.asarray(getattr(alone, name)), np.asarray(getattr(together, name))
        assert a.shape == b.shape, name
        on_alone = np.interp(alone.t, together.t, b.ravel()) if a.ndim == 1 or a.shape[1] == 1 else b
        np.testing.assert_allclose(on_alone, a.ravel() if on_alone.ndim == 1 else a, rtol=0, atol=10 * rtol,
                                   equal_nan=True, err_msg=name)
    for name in exact:
        a, b = np.asarray(getattr(alone, name)), np.asarray(getattr(together, name))
        np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12, equal_nan=True, err_msg=name)
    if alone.profile_t.size:
        np.testing.assert_allclose(together.profile_t, alone.profile_t, rtol=1e-4)
        np.testing.assert_allclose(together.profile_h, alone.profile_h, rtol=0, atol=10 * rtol)
    made = np.isfinite(alone.rate_error) & (alone.rate_error > estimated_above)
    assert np.array_equal(np.isfinite(together.rate_error), np.isfinite(alone.rate_error))
    np.testing.assert_allclose(together.rate_error[made], alone.rate_error[made], rtol=0.5)  # an estimate's estimate


def _compare(scenes, watchers=None, estimated_above: float = 1e-12):
    alone = [integrate(*run) for run in _prepared(scenes, watchers)]
    together = integrate_batch(_prepared(scenes, watchers))
    for scene, a, b in zip(scenes, alone, together):
        _same(a, b, scene.numerics.rtol, estimated_above)
    return together


def test_the_papers_map_runs_together_as_alone():
    """Wetting and non-wetting drops, small and large, some touching: every ending the map has."""
    scenes = [_scene(nu, volume) for nu in (5.0, 1.0, -1.0, 20.0) for volume in (0.3, 0.1)]
    results = _compare(scenes)
    assert {r.status for r in results} == {bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH}
    assert sum(len(r.transitions) for r in results) > 0  # cases changed degree: they moved between groups


def test_fixed_degree_tolerances_profiles_and_t_end_run_together_as_alone():
    scenes = [
        _scene(numerics={"discretiser": {"name": "spectral-pressure", "degree": 24}}),
        _scene(nu=2.0, numerics={"rtol": 1e-7, "atol": 1e-10}),
        _scene(nu=3.0, run={"profiles": 8}),
        _scene(nu=4.0, run={"t_end": 0.2}),
        _scene(nu=-3.0, volume=0.4, x_plus=0.8, run={"observers": ["max-deflection"]}),
    ]
    results = _compare(scenes)
    assert results[3].status == bf.Status.T_END and results[3].t[-1] == pytest.approx(0.2)
    assert results[2].profile_h.shape[0] > 2


def test_cases_that_cannot_share_run_alone_beside_the_batch():
    finite_volume = _scene(numerics={"discretiser": {"name": "finite-volume", "cells": 40}, "method": "BDF"})
    system = build_system(finite_volume, build_model(finite_volume))
    assert not shares(system, run_settings(finite_volume))
    _compare([finite_volume, _scene(nu=7.0), _scene(nu=8.0)])


def test_a_case_that_fails_ends_failed_with_its_path_while_the_others_go_on():
    plugins = load_plugins((str(SUPPORT_PLUGINS / "broken_wetting.py"),))
    broken = _scene(wetting="breaks-down", plugins=plugins, run={"t_end": 1.0})
    limited = _scene(nu=2.0, numerics={"max_steps": 12})
    results = _compare([broken, _scene(nu=6.0), limited])
    assert results[0].status == bf.Status.FAILED and "breaks-down" in results[0].message
    assert results[0].t[-1] <= 0.0101 and np.isfinite(results[0].x_plus).all()
    assert results[1].status == bf.Status.REACHED_X1
    assert results[2].status == bf.Status.FAILED and "max_steps" in results[2].message


class _Interrupts(Observer):
    """Ctrl-C after a few steps of one case."""

    name = "interrupts"

    def __init__(self, after: int) -> None:
        super().__init__()
        self.after, self.seen = after, 0

    def accepted(self, step):
        self.seen += 1
        if self.seen >= self.after:
            raise KeyboardInterrupt

    def value(self):
        return None


def test_ctrl_c_ends_every_running_case_interrupted_with_its_path():
    scenes = [_scene(nu) for nu in (5.0, 6.0, 7.0)]
    results = integrate_batch(_prepared(scenes, watchers=[[], [_Interrupts(5)], []]))
    assert all(r.status == bf.Status.INTERRUPTED for r in results)
    assert all(len(r.t) > 1 and np.isfinite(r.x_plus).all() for r in results)


def test_trains_whose_drops_merge_or_leave_run_together_as_alone():
    """A drop leaving while another stays, and mirrored drops merging: the case goes on in the
    group of the system its transition makes, as a run alone goes on in it."""
    plugins = load_plugins((str(SUPPORT_PLUGINS / "end_supports.py"),))

    def train(drops, support):
        return bf.validate({"drops": [{"volume": v, "x_plus": x} for v, x in drops], "physics": {"bendability": 5.0},
                            "channel": {"support": support}, "run": {"profiles": 0}}, plugins)

    scenes = [train([(0.1, 0.5), (0.1, 0.9)], "clamped-free"), train([(0.15, 0.3), (0.15, 0.85)], "clamped-clamped"),
              _scene(nu=5.0)]
    results = _compare(scenes)
    kinds = [[e["kind"] for e in r.transitions if e["kind"] != "resolution"] for r in results]
    assert kinds[0] == ["left"] and kinds[1] == ["merged"]


LAW_NAN_AT_13 = '''
import numpy as np
from bendoframe.interfaces import WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl


class NanAt13(WettingLaw):
    """-nu / h, NaN for nu = 13 (one case of a batch that cannot start)."""

    name = "nan-at-13"
    batched = True

    def pressure(self, state):
        return float("nan") if state.bendability == 13.0 else -state.bendability / state.h

    def pressures(self, side, t, x, h, h_x, bendability, mode=None):
        nu = np.asarray(bendability) * np.ones(np.shape(h))
        return np.where(nu == 13.0, np.nan, -nu / np.asarray(h))


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(NanAt13)
'''


def test_a_case_that_cannot_start_fails_alone_and_its_group_starts(tmp_path):
    module = tmp_path / "nan_at_13.py"
    module.write_text(LAW_NAN_AT_13)
    plugins = load_plugins((str(module),))
    scenes = [_scene(nu=nu, wetting="nan-at-13", plugins=plugins) for nu in (5.0, 13.0, 7.0)]
    assert len({build_system(s, build_model(s)).batch_layout() for s in scenes}) == 1  # one group
    results = _compare(scenes)
    assert [r.status for r in results] == [bf.Status.REACHED_X1, bf.Status.FAILED, bf.Status.REACHED_X1]
    assert "nan-at-13" in results[1].message and "t=0" in results[1].message


def test_after_ctrl_c_no_other_run_of_the_batch_starts():
    """Runs alone run one after another (two BDF runs are fewer than a BDF group needs, one
    Radau run fewer than a Radau group): a Ctrl-C in one keeps the others from starting."""
    bdf = {"method": "BDF", "rtol": 1e-6, "atol": 1e-9}
    scenes = [_scene(nu, numerics=bdf) for nu in (5.0, 6.0)] + [_scene(7.0)]
    results = integrate_batch(_prepared(scenes, watchers=[[_Interrupts(5)], [], []]))
    assert [r.status for r in results] == [bf.Status.INTERRUPTED] * 3
    assert len(results[0].t) > 1  # the interrupted run keeps its path
    assert [len(r.t) for r in results[1:]] == [1, 1] and all("before it started" in r.message for r in results[1:])


#: the fit's runs: the BDF at a fixed degree, no spatial estimate (FAST_NUMERICS of a fit)
FIT_BDF = {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6, "method": "BDF",
           "error_estimate": False}


def test_bdf_runs_together_as_alone(monkeypatch):
    """Every case keeps its own order and step: the same work counts, steps at each order included."""
    scenes = [_scene(nu, volume, numerics=FIT_BDF) for nu in (5.0, 1.0, -1.0, 20.0) for volume in (0.3, 0.2, 0.1)]
    ticks = []
    step = BatchBDF.step
    monkeypatch.setattr(BatchBDF, "step", lambda self, rows, systems: ticks.append(len(rows)) or step(self, rows, systems))
    results = _compare(scenes)
    # advanced together: measured 64 ticks of at least eight cases (of 65 before the hand-over);
    # 40 leaves room for a step more or less per case, while a batch that ran alone gives none
    assert ticks[0] == len(scenes) and sum(size >= BatchBDF.FEWEST for size in ticks) > 40
    assert {r.status for r in results} == {bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH}
    orders = {k for r in results for k in range(1, 6) if r.stats[f"steps_at_order_{k}"]}
    assert len(orders) >= 3  # the cases climb through the orders, each at its own pace


def test_bdf_cases_that_change_degree_move_between_groups_as_alone():
    """The BDF with error control on the degree: a case whose review changes its degree leaves
    its group for the group of its new layout, and starts there at order 1, as alone."""
    numerics = {"method": "BDF", "rtol": 1e-5, "atol": 1e-8}
    # The BDF's Newton iterations stop at 3 % of the local error scale (rtol^0.25 capped at
    # 0.03), so its states carry Newton noise of ~3e-7 at rtol 1e-5, which the batched and
    # single arithmetic leave differently; spatial estimates below that (measured down to
    # 1e-11, 30 times apart) measure the noise, not the discretisation.
    scenes = [_scene(nu, 0.3, numerics=numerics) for nu in np.linspace(4.0, 6.0, BatchBDF.FEWEST + 1)]
    results = _compare(scenes, estimated_above=3e-7)
    assert sum(len(r.transitions) for r in results) > 0


def test_bdf_layouts_of_few_cases_run_alone():
    """Fewer BDF cases of a layout than ``FEWEST`` lose in a tick's fixed cost: they run alone,
    so their results are those of the runs alone to the bit."""
    scenes = [_scene(nu, numerics=FIT_BDF) for nu in (5.0, 6.0)]
    alone = [integrate(*run) for run in _prepared(scenes)]
    together = integrate_batch(_prepared(scenes))
    for a, b in zip(alone, together):
        np.testing.assert_array_equal(b.t, a.t)
        np.testing.assert_array_equal(b.x_plus, a.x_plus)
        assert b.stats == a.stats


def test_a_bdf_group_that_shrinks_hands_its_cases_over_as_alone():
    """Six of nine cases end early; the three left are fewer than a group needs and go on
    alone from their rows (the single run's stepper made from each case's state)."""
    scenes = [_scene(nu, numerics=FIT_BDF, run={"t_end": 0.05} if nu < 5.0 else None)
              for nu in (4.0, 4.1, 4.2, 4.3, 4.4, 4.5, 5.0, 5.5, 6.0)]
    assert len(scenes) - 6 < BatchBDF.FEWEST <= len(scenes)
    results = _compare(scenes)
    assert [r.status for r in results] == [bf.Status.T_END] * 6 + [bf.Status.REACHED_X1] * 3


def test_ctrl_c_in_a_case_handed_over_ends_the_waiting_ones_interrupted():
    scenes = [_scene(nu, numerics=FIT_BDF, run={"t_end": 0.05} if nu < 5.0 else None)
              for nu in (4.0, 4.1, 4.2, 4.3, 4.4, 4.5, 5.0, 5.5, 6.0)]
    watchers = [[]] * 7 + [[_Interrupts(100)], []]  # past the hand-over, after ~75 steps
    results = integrate_batch(_prepared(scenes, watchers=watchers))
    assert [r.status for r in results] == [bf.Status.T_END] * 6 + [bf.Status.REACHED_X1] + \
        [bf.Status.INTERRUPTED] * 2
    assert all(len(r.t) > 20 and np.isfinite(r.x_plus).all() for r in results[6:])  # each keeps its path


def test_bdf_cases_that_fail_end_failed_with_their_paths_while_the_others_go_on():
    plugins = load_plugins((str(SUPPORT_PLUGINS / "broken_wetting.py"),))
    nus = np.linspace(4.0, 7.5, BatchBDF.FEWEST)
    broken = [_scene(nu, wetting="breaks-down", plugins=plugins, numerics=FIT_BDF, run={"t_end": 1.0}) for nu in nus]
    others = [_scene(nu, numerics=FIT_BDF) for nu in nus[1:]] + [_scene(2.0, numerics={**FIT_BDF, "max_steps": 12})]
    results = _compare(broken + others)
    for r in results[: nus.size]:
        assert r.status == bf.Status.FAILED and "breaks-down" in r.message
        assert r.t[-1] <= 0.0101 and np.isfinite(r.x_plus).all()
    assert [r.status for r in results[nus.size :]] == [bf.Status.REACHED_X1] * (nus.size - 1) + [bf.Status.FAILED]
    assert "max_steps" in results[-1].message


def test_a_bdf_case_that_cannot_start_fails_alone_and_its_group_starts(tmp_path):
    module = tmp_path / "nan_at_13.py"
    module.write_text(LAW_NAN_AT_13)
    plugins = load_plugins((str(module),))
    nus = (5.0, 13.0, 5.5, 6.0, 6.5, 7.0, 7.5, 4.5, 4.0)
    results = _compare([_scene(nu=nu, wetting="nan-at-13", plugins=plugins, numerics=FIT_BDF) for nu in nus])
    assert [r.status for r in results] == [bf.Status.REACHED_X1, bf.Status.FAILED] + [bf.Status.REACHED_X1] * 7
    assert "nan-at-13" in results[1].message and "t=0" in results[1].message


LAW_BLOWS_UP_AT_6 = '''
import numpy as np
from bendoframe.interfaces import WettingLaw
from bendoframe.interfaces.hookspecs import hookimpl


class BlowsUpAt6(WettingLaw):
    """-nu / h, times exp(1e4 (t - 0.02)) for nu = 6: that case's pressure overflows near t = 0.09."""

    name = "blows-up-at-6"
    batched = True

    def pressure(self, state):
        return self.pressures(None, state.t, state.x, state.h, state.h_x, state.bendability)

    def pressures(self, side, t, x, h, h_x, bendability, mode=None):
        nu = np.asarray(bendability) * np.ones(np.shape(h))
        return -nu / np.asarray(h) * np.exp(np.where(nu == 6.0, 1e4 * (np.real(t) - 0.02), 0.0))


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(BlowsUpAt6)
'''


def test_a_bdf_case_whose_balances_overflow_fails_as_alone_while_the_others_go_on(tmp_path):
    module = tmp_path / "blows_up_at_6.py"
    module.write_text(LAW_BLOWS_UP_AT_6)
    plugins = load_plugins((str(module),))
    nus = (4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5)
    results = _compare([_scene(nu, wetting="blows-up-at-6", plugins=plugins, numerics=FIT_BDF, run={"t_end": 0.2})
                        for nu in nus])
    assert [r.status for r in results] == [bf.Status.T_END] * 4 + [bf.Status.FAILED] + [bf.Status.T_END] * 3
    assert "overflow" in results[4].message


def _tilted(nu, numerics=None):
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7},
                        "physics": {"bendability": nu, "effects": [{"name": "inclination", "bond": 0.5, "angle": 10.0}]},
                        "numerics": numerics or {}, "run": {"profiles": 0}})


def test_runs_with_a_batched_body_force_run_together_as_alone():
    """``inclination`` declares ``batched``: its G = |nu| Bo sin(beta) per row joins each case's
    flux and speeds, and the tilted runs share a layout (Radau with changes of degree, and the BDF)."""
    radau = [_tilted(nu) for nu in (5.0, 1.0, -2.0, 8.0)]
    first = build_system(radau[0], build_model(radau[0]))
    assert first.batch_layout() is not None and first.batch_layout() != build_system(
        _scene(5.0), build_model(_scene(5.0))).batch_layout()  # the effect is part of the layout
    results = _compare(radau)
    assert all(r.status == bf.Status.REACHED_X1 for r in results) and sum(len(r.transitions) for r in results) > 0
    _compare([_tilted(nu, FIT_BDF) for nu in np.linspace(3.0, 7.0, BatchBDF.FEWEST + 1)])


def _evaporating(nu, rate, numerics=None):
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.6},
                        "physics": {"bendability": nu, "effects": [{"name": "evaporation", "rate": rate}]},
                        "numerics": numerics or {}, "run": {"profiles": 0}})


def test_runs_with_a_batched_loss_and_its_event_run_together_as_alone():
    """``evaporation`` declares ``batched``: each row loses its own volume through its menisci,
    and a case ends ``evaporated`` where its own volume falls to 5 % of its start, located
    on its own step as alone; the others go on (one drop reaches touching first)."""
    results = _compare([_evaporating(nu, rate) for nu, rate in ((5.0, 0.05), (1.0, 0.6), (-2.0, 0.6), (8.0, 0.02))])
    assert [r.status for r in results] == [bf.Status.EVAPORATED] * 3 + [bf.Status.WALLS_TOUCH]
    results = _compare([_evaporating(nu, 0.5, FIT_BDF) for nu in np.linspace(1.0, 7.0, BatchBDF.FEWEST + 1)])
    assert all(r.status == bf.Status.EVAPORATED for r in results)


def _pulled(nu, numerics=None):
    ratio = float(np.copysign(0.03, nu))  # lambda = H0 tan(theta) / L shares the sign of nu
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7},
                        "physics": {"bendability": nu, "effects": [{"name": "line-force", "ratio": ratio}]},
                        "numerics": numerics or {}, "run": {"profiles": 0}})


def test_runs_with_a_batched_shear_jump_run_together_as_alone():
    """``line-force`` declares ``batched``: each row's dry cubics start past its own jump
    -nu lambda (the support's conditions solved again per row), and since the jump enters the
    strip, the volume is put back by moving x_- with one complex step for all the cases at
    once, as alone (no closed-form pressure shift). Radau with changes of degree, and the BDF."""
    radau = [_pulled(nu) for nu in (5.0, 6.0, 1.0, -2.0, -3.0, 8.0)]  # lambda with the sign of nu: two groups of rows
    results = _compare(radau)
    assert all(r.status in (bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH) for r in results)
    assert sum(len(r.transitions) for r in results) > 0
    _compare([_pulled(nu, FIT_BDF) for nu in np.linspace(3.0, 7.0, BatchBDF.FEWEST + 1)])


def test_cases_with_their_own_plugin_parameters_run_together_as_alone(monkeypatch):
    """A sweep over a taper, a tilt and a contact angle is one layout: each case's rows
    evaluate its own geometry, law and effect, and the cases advance together (ticks with
    more cases than any one parameter set has), each with the work counts and path of its
    run alone."""
    ticks: list[int] = []
    step = BatchRadau.step
    monkeypatch.setattr(BatchRadau, "step", lambda self, rows, systems: ticks.append(len(rows)) or step(self, rows, systems))
    scenes = [bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7},
                           "physics": {"bendability": nu, "effects": [{"name": "inclination", "bond": bond, "angle": 10.0}],
                                       "wetting": {"name": "unequal-angles", "theta_minus": theta, "theta_plus": 35.0,
                                                   "theta_ref": 35.0}},
                           "channel": {"geometry": {"name": "linear-taper", "alpha": alpha}},
                           "run": {"profiles": 0}})
              for nu in (5.0, 6.0) for bond, theta, alpha in ((0.2, 30.0, 0.05), (0.5, 35.0, 0.1), (0.8, 40.0, 0.15))]
    results = _compare(scenes)
    assert all(r.status == bf.Status.REACHED_X1 for r in results)
    assert max(ticks) > 2  # each parameter set has two cases
