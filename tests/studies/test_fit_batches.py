"""A fit's independent runs go together (run_scenes): the same fit, its memo, the posterior's walkers.

The fit is test_fit.py's: the fast scheme (spectral-pressure, degree 8, rtol 1e-6) on the
reference drop (nu = 5, V_hat = 0.3 from x_+(0) = 0.7), a short noisy track, nu and t0 free.
"""

from __future__ import annotations

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit import model_track
from bendoframe.studies.fit.fit_track import fit_track, make_model
from bendoframe.studies.fit.least_squares import JOINED, _repeats, fit
from bendoframe.studies.fit.model_track import fit_mapping
from bendoframe.studies.fit.synthetic import synthetic_track
from bendoframe.studies.fit.workers import Workers

PLUGINS = default_plugins()
REFERENCE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
TIMES = np.linspace(0.1, 0.95, 25)
FREE = [("physics.bendability", 1.0, 20.0), ("t0", -0.3, 0.3)]


def mapping(**physics) -> dict:
    raw = {**REFERENCE, "physics": {**REFERENCE["physics"], **physics}}
    return fit_mapping(raw, bf.validate(raw))


@pytest.fixture
def batches(monkeypatch):
    """The sizes of the batches the fit runs (and an empty memo: no earlier test's runs answer)."""
    sizes: list[int] = []
    real = model_track.run_scenes

    def counted(scenes, **kwargs):
        sizes.append(len(scenes))
        return real(scenes, **kwargs)

    monkeypatch.setattr(model_track, "_RUNS", {})
    monkeypatch.setattr(model_track, "run_scenes", counted)
    return sizes


def test_a_fit_in_batches_is_the_fit_one_run_at_a_time(rng, batches, monkeypatch):
    track = synthetic_track(mapping(), TIMES, t0=0.05, noise=0.002, rng=rng)
    model = make_model(track, mapping(bendability=4.0), FREE, PLUGINS)
    together = fit_track(model, Workers(1), starts=1, profile=False)
    # the coarse grid's runs went as one batch: 3 x 3 points and the start, at four nu (t0
    # only re-reads a run); the covariance's central differences in nu as one of two
    assert batches[0] == 4 and 2 in batches
    real = model_track.run_scenes
    monkeypatch.setattr(model_track, "run_scenes", lambda scenes: real(scenes, batch=1))
    monkeypatch.setattr(model_track, "_RUNS", {})
    alone = fit_track(model, Workers(1), starts=1, profile=False)
    assert batches[0] == 4  # the counted wrapper was replaced: these are the first fit's
    se = alone.uncertainty.standard_errors
    # a run in a batch agrees with itself alone to the integrator's tolerance (rtol 1e-6:
    # positions to ~1e-6 of L, against the track's noise of 2e-3), which moves the best fit
    # by ~1e-3 of a standard error; 1e-2 of one leaves a margin
    assert np.all(np.abs(together.best.x - alone.best.x) < 1e-2 * se)
    np.testing.assert_allclose(together.uncertainty.standard_errors, se, rtol=1e-2)


def test_run_many_runs_the_unknown_vectors_together_and_fills_the_memo(rng, batches, monkeypatch):
    track = synthetic_track(mapping(), TIMES, t0=0.05, noise=0.002, rng=rng)
    model = make_model(track, mapping(), FREE, PLUGINS)
    a, b = np.array([5.0, 0.0]), np.array([6.0, 0.0])
    model.run_many([a, b, a + [0.0, 0.01]])  # the last is a's run read on another clock
    assert batches == [2] and model.remembered() == 2
    model.run_many([a, b])  # remembered: nothing runs
    assert batches == [2]

    def no_run(scene):
        raise AssertionError("predict ran a remembered run again")

    monkeypatch.setattr(model_track, "run_scene", no_run)
    assert [p.status for p in model.predict_many([a, b])] == ["reached_x1", "reached_x1"]


def test_the_posterior_evaluates_its_walkers_in_batches(rng, batches):
    pytest.importorskip("emcee")
    from bendoframe.studies.fit.posterior import sample_fit

    track = synthetic_track(mapping(), TIMES, t0=0.05, noise=0.002, rng=rng, with_sigma=True)
    model = make_model(track, mapping(), FREE, PLUGINS)
    fitted = fit_track(model, Workers(1), starts=1, profile=False)
    batches.clear()
    post = sample_fit(fitted, Workers(1), steps=12, burn=2, walkers=6)
    assert post.samples.shape == (6 * 10, 2) and np.all(np.isfinite(post.samples))
    # the six walkers' starts as one batch, then all six of a Laplace proposal or each half a
    # differential-evolution move moves (a walker at a remembered nu runs nothing: t0 only
    # re-reads a run)
    assert batches[0] == 6 and max(batches[1:]) == 6 and 3 in batches[1:]


def test_the_posterior_on_two_workers_is_the_chain_of_one(rng):
    pytest.importorskip("emcee")
    from bendoframe.studies.fit.posterior import sample_fit

    track = synthetic_track(mapping(), TIMES, t0=0.05, noise=0.002, rng=rng, with_sigma=True)
    model = make_model(track, mapping(), [("t0", -0.3, 0.3)], PLUGINS)  # t0 alone: one run
    fitted = fit_track(model, Workers(1), starts=1, profile=False)
    here = sample_fit(fitted, Workers(1), steps=12, burn=2, walkers=4)
    with Workers(2) as workers:  # each worker a share of the rows, each share one batch
        shared = sample_fit(fitted, workers, steps=12, burn=2, walkers=4)
    # the same seed and the same runs (each worker's is the same deterministic computation)
    np.testing.assert_array_equal(shared.samples, here.samples)


def test_the_best_fit_is_the_earliest_starts_whether_the_starts_ran_in_turn_or_side_by_side():
    """In turn, the second start stops where the first ended; side by side (one worker
    each) it runs to its own end, a hair from the first's (within the search's XTOL) and on
    this track a hair lower (by 3.5e-10 in the cost). Either way the earliest start's
    fit is the best, so one worker and two give the same fit."""
    track = synthetic_track(mapping(), TIMES, t0=0.0, noise=0.002, rng=np.random.default_rng(1))
    model = make_model(track, mapping(bendability=4.0), [("physics.bendability", 1.0, 20.0),
                                                          ("drop.volume", 0.1, 0.55)], PLUGINS)
    in_turn_best, in_turn = fit(model, Workers(1))
    with Workers(2) as workers:
        side_best, side = fit(model, workers)
    assert in_turn[1].message == JOINED and side[1].message != JOINED
    assert side[1].cost < side[0].cost  # the lower cost is not what makes a fit the best here
    assert _repeats(model, side[1], side[:1])  # found the same minimum, by the rule the search stops by
    np.testing.assert_array_equal(side[0].x, in_turn[0].x)  # the first start: the same runs either way
    np.testing.assert_array_equal(side_best.x, in_turn_best.x)
