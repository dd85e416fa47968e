"""The redesign moved code, it did not change numbers: runs against values recorded before it.

The values in data/pre_redesign.json were computed by main at 24bbc7c (before the core moved
into layers) from the scenes stored beside them: the reference run in both schemes, a taper,
clamped/clamped, hysteresis, evaporation and point-force.

Since then the integrators changed where it was their job to: the ODE systems (finite-volume,
point-force) are advanced by the NDF integrator of bendoframe.solver.ode_form instead of
scipy's BDF, and the balance-form integrator puts a spectral-pressure drop's volume back by
its closed form (a uniform pressure shift, ``SpectralPressureSystem.holding``) instead of
moving x_-, a change at the Newton tolerance that changes the step sequence. So each run is
checked at the accuracy of its setting instead: against independent values (the continuum
t_0.7 plus the scheme's error) or against the recorded run, each integrator's global error
being 20-40 rtol.
"""

import json

import pytest
from paths import DATA

import bendoframe as bf
from bendoframe.solver import blas_threads

RECORDED = json.loads((DATA / "pre_redesign.json").read_text())["cases"]
#: The continuum t_0.7 of the reference case (spectral-pressure N = 12, 16 at rtol 1e-10,
#: confirmed by extrapolated finite-volume values; docs/accuracy.md).
CONTINUUM_T07 = 0.9720733
#: The finite-volume scheme's second-order error constant on the reference: t_0.7(n) ~
#: continuum + 1.3 / n^2 (docs/performance.md, docs/accuracy.md).
FV_ERROR_CONSTANT = 1.3
#: Statuses whose time is when an observer decides a slow approach has ended (a drop at
#: rest, or held by both pinned menisci): it depends on the step sequence and the tolerance
#: (hysteresis: 0.0093, 0.0154, 0.0258 at rtol 1e-6, 1e-8, 1e-10), so only the positions,
#: converged states, are compared.
SETTLING = ("equilibrium", "pinned")


def _summary(name):
    before = RECORDED[name]
    summary = bf.run_scene(bf.validate(before["scene"])).summary()
    assert summary["status"] == bf.Status.read(before["status"]).value
    return before, summary


def test_finite_volume_reference_has_its_discretisation_error():
    """40 cells at rtol 1e-6: t_0.7 is the continuum value plus the scheme's second-order
    error 1.3 / 40^2 = 8.1e-4; what remains (an n^-3 term, ~2e-5, and the temporal error,
    20-40 rtol) is below 1e-4. The supplement's meniscus-face fluxes leak volume at O(dz^2):
    7.9e-5 at 40 cells, 2.0e-5 at 80 (measured); 1.5e-4 allows twice that."""
    _, summary = _summary("reference_fv")
    expected = CONTINUUM_T07 + FV_ERROR_CONSTANT / 40**2
    assert summary["t_07"] == pytest.approx(expected, abs=1e-4)
    assert 0.0 < abs(summary["volume_drift"]) < 1.5e-4


def _finite_volume(case: dict) -> bool:
    discretiser = case["scene"].get("numerics", {}).get("discretiser")
    return isinstance(discretiser, dict) and discretiser.get("name") == "finite-volume"


#: finite-volume runs are not compared with their recordings: the scheme has since become
#: the supplement's term by term (one-sided meniscus values, the face fluxes there), which
#: moves them by its O(dz^2) change (docs/stability.md, "The scheme's variants"); its
#: numbers are held by tests/plugins/test_fv_paper_scheme.py and the benchmark against the
#: authors' code (tests/benchmarks/paper_cases.py).
@pytest.mark.parametrize("name", sorted(n for n in RECORDED if not _finite_volume(RECORDED[n])))
def test_runs_agree_with_the_recorded_ones_to_their_tolerance(name):
    """The same semi-discrete system now and then, each run with a global error of 20-40
    rtol (rtol 1e-6, 1e-8 for point-force): agreement to 100 rtol. A volume kept exactly is
    kept to round-off (now also while both menisci of a pinned drop are held, where the
    recorded hysteresis run drifted by 2e-10); an evaporating drop's volume follows the
    losses' budget, compared with the times."""
    before, summary = _summary(name)
    rtol = before["scene"]["numerics"]["rtol"]
    keys = ("x_minus", "x_plus") if before["status"] in SETTLING else ("t", "t_07", "x_minus", "x_plus")
    for key in keys:
        if before[key] is None:
            assert summary[key] is None, key
        else:
            assert summary[key] == pytest.approx(before[key], rel=100 * rtol), key
    if before["volume_drift"] > 1e-6:  # a budget of losses
        assert summary["volume_drift"] == pytest.approx(before["volume_drift"], rel=100 * rtol)
    else:
        assert abs(summary["volume_drift"]) < 1e-10


def test_spectral_reference_has_its_digits():
    """Spectral-pressure at degree 8, rtol 1e-6 gets 4.3-4.4 digits of the continuum t_0.7
    (errors 2.1e-5 and 2.7e-5 with the two volume corrections; docs/performance.md): within
    5e-5 of it."""
    _, summary = _summary("reference_spectral")
    assert summary["t_07"] == pytest.approx(CONTINUUM_T07, abs=5e-5)


#: Runs recorded before the house was reshaped (the layers, the results layer, the scheme's
#: resolution as its own parameter): summaries, whole paths and two wall profiles per run.
MOVED = json.loads((DATA / "before_house.json").read_text())["cases"]
#: Moving code changes no arithmetic: the same operations in the same order give the same
#: doubles, so 1e-10 (relative, absolute below 1) is far above any difference that a
#: reordered sum could make (~1e-15 per operation over a few hundred steps).
MOVED_TOL = 1e-10


#: Runs that the move changed on purpose, because every run now watches for rest (a drop on
#: any support may settle): the hysteresis drop is at rest from t ~ 0.03 (x_+ creeps by 1e-7
#: per 0.01), so ``equilibrium`` fires inside the step where it did not look before, and the
#: state changes are sought up to that event; the front meniscus pins at t = 0.0292 instead
#: of 0.0740 and the drop is trapped (``pinned``) at once. The path is the recorded one up to
#: that step, and the drop comes to rest where it did, to the creep left (2e-7).
#: The clamped/clamped drop is at rest by t ~ 0.008, but rest is claimed only once a drop at
#: the threshold speed (1e-7) would have moved more than atol (1e-9) over the latest half-run,
#: t = 0.02: one step more, the same path to then, and the menisci where they were to atol.
CHANGED_BY_REST = {"hysteresis": (42, 2e-7), "clamped_clamped_fv": (36, 1e-9)}


@pytest.fixture
def blas_as_recorded(monkeypatch):
    """The BLAS threads as they were when the runs were recorded (the library's default).
    One thread changes the round-off of the products (by ~1e-16), and the step sequence
    answers to round-off: the steps' times move by up to 1.6e-5, the summaries by < 1e-11
    (test_one_blas_thread_changes_only_round_off)."""
    monkeypatch.setattr(blas_threads, "_controller", lambda: None)


def _close(a, b) -> bool:
    return abs(a - b) <= MOVED_TOL * max(1.0, abs(b))


def _rests_where_it_did(name, result, before):
    same, creep = CHANGED_BY_REST[name]
    for key in ("t", "x_minus", "x_plus", "min_gap", "volume"):
        assert all(_close(a, b) for a, b in zip(getattr(result, key)[:same], before["path_" + key][:same])), key
    for key in ("x_minus", "x_plus"):
        assert abs(getattr(result, key)[-1] - before[key]) <= creep, key


@pytest.mark.usefixtures("blas_as_recorded")
@pytest.mark.parametrize("name", sorted(n for n in MOVED if not _finite_volume(MOVED[n])))  # see above
def test_moved_code_gives_the_recorded_numbers(name):
    """Every summary number, every recorded state of the path and two wall profiles, as
    recorded before the move, to 1e-10."""
    before = MOVED[name]
    result = bf.run_scene(bf.validate(before["scene"]))
    summary = result.summary()
    assert summary["status"] == bf.Status.read(before["status"]).value
    if name in CHANGED_BY_REST:
        _rests_where_it_did(name, result, before)
        return
    assert summary["steps"] == before["steps"]
    for key in ("t", "t_07", "x_minus", "x_plus", "min_gap", "min_gap_x", "min_gap_t"):
        if before[key] is None:
            assert summary[key] is None, key
        else:
            assert _close(summary[key], before[key]), (key, summary[key], before[key])
    assert abs(summary["volume_drift"] - before["volume_drift"]) <= MOVED_TOL, "volume_drift"
    for key in ("t", "x_minus", "x_plus", "dx_plus", "min_gap", "volume"):
        now, then = getattr(result, key), before["path_" + key]
        assert len(now) == len(then), key
        assert all(_close(a, b) for a, b in zip(now, then)), key
    assert all(_close(a, b) for a, b in zip(result.profile_t, before["profile_t"]))
    if before["profile_h_last"]:
        assert all(_close(a, b) for a, b in zip(result.profile_h[-1], before["profile_h_last"]))
        middle = result.profile_h[len(result.profile_h) // 2]
        assert all(_close(a, b) for a, b in zip(middle, before["profile_h_mid"]))


@pytest.mark.parametrize("name", sorted(set(MOVED) - set(CHANGED_BY_REST)))
def test_one_blas_thread_changes_only_round_off(name, monkeypatch):
    """A run limits BLAS to one thread (bendoframe.solver.blas_threads): the products' sums
    are taken in another order, which changes each by ~1e-16 and, through the step sizes the
    error control picks, the times of the steps, but not what a run reports: every summary
    number within 1e-10 of the default threads' (measured: at most 7.7e-12). Not where the
    smallest gap is: on a strip whose gap is flat to round-off near its minimum (clamped at
    both ends) its place is ill-conditioned and moves with the last digit."""
    assert blas_threads._controller() is not None, "the test install has threadpoolctl"
    scene = bf.validate(MOVED[name]["scene"])
    one = bf.run_scene(scene).summary()
    monkeypatch.setattr(blas_threads, "_controller", lambda: None)
    default = bf.run_scene(scene).summary()
    for key in ("t", "t_07", "x_minus", "x_plus", "min_gap"):
        if default[key] is None:
            assert one[key] is None, key
        else:
            assert abs(one[key] - default[key]) <= MOVED_TOL * max(1.0, abs(default[key])), key
