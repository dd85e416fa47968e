"""``bendoframe fit``: synthetic tracks made by the model are fitted back.

The tracks are the model's own paths with known parameters, a known time offset t0 and
Gaussian noise, so the truth is known: a fit must return it within two standard errors,
its two uncertainty estimates (covariance and profile likelihood) must agree where the
model is nearly linear, a pair of parameters that enters only as a combination must be
reported as undetermined, and bad tracks must be refused with one line and exit 2.

Runs use the fit's default fast scheme (spectral-pressure, degree 8, rtol 1e-6) on the
reference case nu = 5, V_hat = 0.3 from x_+(0) = 0.7, and short tracks, to keep the suite
quick; the coverage study over many repetitions is ``slow``.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit.errors import FitInputError
from bendoframe.studies.fit.fit_track import DEGENERATE_CORRELATION, TrackFit, fit_track, make_model
from bendoframe.studies.fit.model_track import fit_mapping
from bendoframe.studies.fit.synthetic import synthetic_track, write_track
from bendoframe.studies.fit.track import read_tracks
from bendoframe.studies.fit.workers import Workers

PLUGINS = default_plugins()
REFERENCE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
NOISE = 0.002  # of L: a meniscus tracked to ~0.05 mm on a 27 mm strip
T0 = 0.05  # the experiment's clock started 0.05 tau_c before the walls were released
TIMES = np.linspace(0.1, 0.95, 25)  # t_0.7 = 0.972: the track ends just before the free end


def mapping(**physics) -> dict:
    raw = {**REFERENCE, "physics": {**REFERENCE["physics"], **physics}}
    return fit_mapping(raw, bf.validate(raw))


def noisy_track(rng, name="synthetic", times=TIMES, **kw):
    return synthetic_track(mapping(), times, t0=T0, noise=NOISE, rng=rng, name=name, **kw)


def test_the_fast_scheme_is_used_unless_the_scene_names_one() -> None:
    assert bf.validate(mapping()).numerics.discretiser.name == "spectral-pressure"
    raw = {**REFERENCE, "numerics": {"discretiser": {"name": "finite-volume", "cells": 40}}}
    assert fit_mapping(raw, bf.validate(raw))["numerics"]["discretiser"] == {"name": "finite-volume", "cells": 40}
    # and the fast scheme is the spectral-pressure at degree 8, given as its own parameter
    assert mapping()["numerics"]["discretiser"] == {"name": "spectral-pressure", "degree": 8}


def test_a_time_offset_is_a_pure_shift_of_the_models_path() -> None:
    """The model at track time t with offset t0 is the run's x_+ at t - t0: compare the
    interpolated prediction with the run's own recorded steps (to the interpolant's accuracy,
    third order in the step: 1e-6 of L is far below it at rtol 1e-6)."""
    run_times = np.linspace(0.0, 0.9, 7)
    clean = synthetic_track(mapping(), run_times + 0.3, t0=0.3)
    direct = bf.run_scene(bf.validate(mapping(), PLUGINS))
    np.testing.assert_allclose(clean.x_plus, np.interp(run_times, direct.t, direct.x_plus), atol=2e-4)
    # before the release the drop waits at x_+(0); x_- is predicted too
    early = synthetic_track(mapping(), np.array([0.0, 0.1]), t0=0.2, with_x_minus=True)
    np.testing.assert_allclose(early.x_plus, 0.7)
    np.testing.assert_allclose(early.x_minus, 0.4)


def test_nu_and_t0_are_fitted_back_within_two_standard_errors(rng) -> None:
    track = noisy_track(rng)
    start = mapping(bendability=4.0)
    model = make_model(track, start, [("physics.bendability", 1.0, 20.0), ("t0", -0.3, 0.3)], PLUGINS)
    fitted = fit_track(model, Workers(1), starts=1, profile=False)
    values, se = fitted.best.x, fitted.uncertainty.standard_errors
    # the statistical claim itself: |estimate - truth| < 2 SE holds in ~95 % of noise draws
    # (the slow coverage test measures it); this seeded draw is one of them
    assert abs(values[0] - 5.0) < 2 * se[0]
    assert abs(values[1] - T0) < 2 * se[1]
    assert se[0] < 0.1 and se[1] < 0.02  # and the answer is informative, not vacuous
    # no sigma in the track: the residual scatter estimates the noise (25 points: +/- 15 %)
    assert math.sqrt(fitted.uncertainty.residual_variance) == pytest.approx(NOISE, rel=0.35)
    assert fitted.reach.in_reach and fitted.determined == {"physics.bendability": True, "t0": True}


def test_the_profile_interval_matches_the_standard_error(rng) -> None:
    """Two independent uncertainty estimates: the covariance's SE (local, linearised) and the
    profile likelihood (re-fitted). With 25 points of noise 0.002 the model is linear over
    +/- 1 SE, so the 68 % profile interval is best +/- SE to within its grid interpolation."""
    track = synthetic_track(mapping(), TIMES, noise=NOISE, rng=rng, with_sigma=True)
    model = make_model(track, mapping(bendability=4.5), [("physics.bendability", 1.0, 20.0)], PLUGINS)
    fitted = fit_track(model, Workers(1), starts=1)
    (profile,), best, se = fitted.profiles, fitted.best.x[0], fitted.uncertainty.standard_errors[0]
    assert profile.stopped == ("crossed", "crossed")
    assert profile.lower == pytest.approx(best - se, abs=0.15 * se)
    assert profile.upper == pytest.approx(best + se, abs=0.15 * se)
    # sigma given and true: reduced chi^2 ~ 1 +/- sqrt(2/24) = 0.29; 3 of those either side
    assert 0.2 < fitted.reduced_chi2 < 1.9


def test_an_offset_alone_costs_one_run_and_its_posterior_agrees(rng) -> None:
    """t0 moves only the clock, so a t0-only fit and a posterior over it reuse one run; the
    posterior's 16-84 % width is 2 SE / s for a Gaussian likelihood linear in t0 with the
    track's sigmas (the SE carries the residual variance s^2, the likelihood does not;
    emcee, 16 walkers x 100 kept steps: the width is estimated to ~10 %, hence 30 %)."""
    from bendoframe.studies.fit.posterior import sample_fit

    track = noisy_track(rng, with_sigma=True)
    model = make_model(track, mapping(), [("t0", -0.5, 0.5)], PLUGINS)
    fitted = fit_track(model, Workers(1), starts=1, profile=False)
    assert model.remembered() == 1
    t0, se = fitted.best.x[0], fitted.uncertainty.standard_errors[0]
    assert abs(t0 - T0) < 2 * se
    post = sample_fit(fitted, Workers(1), steps=150, burn=50, walkers=16)
    assert model.remembered() == 1
    low, high = post.intervals[0.68][0]
    width = 2 * se / math.sqrt(fitted.uncertainty.residual_variance)
    assert post.median[0] == pytest.approx(t0, abs=0.15 * width)
    assert high - low == pytest.approx(width, rel=0.3)


# Young's modulus E and the strip thickness b enter the model only through the bending
# stiffness B = E b^3 / 12 (in nu = L^4 gamma cos(theta) / (H0^2 B)); nothing else in the
# scene depends on either. Every (E, b) with the same E b^3 gives the same track exactly,
# so a fit of both can determine E b^3 but neither E nor b: a genuinely degenerate pair.
LAB = {
    "laboratory": {
        "youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6,
        "length": 27e-3, "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022,
        "contact_angle": 0.0, "drop_volume": 25.0,
    },
    "drop": {"x_plus": 0.7},
}


def test_modulus_and_thickness_together_are_reported_undetermined(rng) -> None:
    lab = fit_mapping(LAB, bf.validate(LAB))
    times = np.linspace(0.1, 1.3, 20)  # seconds, ending before the free end (t ~ 1.55 s)
    track = synthetic_track(lab, times, noise=2e-5, rng=rng)  # metres: 0.02 mm
    free = [("laboratory.youngs_modulus", 20e9, 200e9), ("laboratory.strip_thickness", 100e-6, 300e-6)]
    fitted = fit_track(make_model(track, lab, free, PLUGINS), Workers(1), starts=1, profile=False)
    assert not any(fitted.determined.values())
    assert any("correlated" in w or "degenerate" in w for w in fitted.warnings)
    # ... while their combination E b^3 is what the track fixed: it is the truth's
    E, b = fitted.best.x
    assert E * b**3 == pytest.approx(63e9 * 180e-6**3, rel=0.02)


def test_the_track_in_seconds_and_in_tau_c_give_the_same_fit(rng, tmp_path) -> None:
    """Units are a conversion, not physics: the lab track written in seconds and metres and
    the same track converted to tau_c and L by hand fit to the same viscosity offset."""
    lab = fit_mapping(LAB, bf.validate(LAB))
    scene = bf.validate(lab)
    tau, L = scene.laboratory.capillary_time, scene.laboratory.length
    track = synthetic_track(lab, np.linspace(0.1, 1.3, 15), t0=0.2, noise=2e-5, rng=rng)
    write_track(track, tmp_path / "si.csv")
    dimensionless = type(track)("tau", track.t / tau, track.x_plus / L)
    write_track(dimensionless, tmp_path / "tau.csv", units="tau_c L")
    fits = []
    for name in ("si.csv", "tau.csv"):
        (tr,) = read_tracks(tmp_path / name)
        fits.append(fit_track(make_model(tr, lab, [("t0", -1.0, 1.0)], PLUGINS), Workers(1),
                              starts=1, profile=False))
    # the searches stop on their cost tolerance (FTOL), not at the same digit: 1 % of an SE
    se = fits[0].uncertainty.standard_errors[0]
    assert fits[0].best.x[0] == pytest.approx(fits[1].best.x[0] * tau, abs=0.01 * se)
    assert se == pytest.approx(fits[1].uncertainty.standard_errors[0] * tau, rel=0.01)


def test_an_invalid_scene_inside_the_search_is_a_penalty_not_a_crash(rng) -> None:
    track = noisy_track(rng)
    model = make_model(track, mapping(), [("drop.volume", 0.01, 0.7)], PLUGINS)
    prediction = model.predict(np.array([0.9]))  # x_-(0) = 0.7 - 0.9 < 0: no such scene
    assert not prediction.ok and "x_-(0)" in prediction.message
    r = model.residuals_of(prediction)
    assert np.all(np.isfinite(r)) and np.min(np.abs(r)) > 1.0  # beyond any real residual (< 1 L)


def _cli(*args: str, cwd=None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "bendoframe.cli", *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_a_fit_through_the_cli_writes_json_plot_posterior_and_repetitions(rng, tmp_path) -> None:
    scene = tmp_path / "scene.toml"
    scene.write_text('[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n')
    for i in range(3):
        write_track(noisy_track(rng, with_sigma=True), tmp_path / "reps" / f"rep{i}.csv")
    proc = _cli("fit", str(scene), str(tmp_path / "reps"), "--free", "t0=-0.5:0.5", "--json", "-j", "1",
                "--plot", str(tmp_path / "fit.png"), "--posterior", "--steps", "40", "--burn", "10",
                "--corner", str(tmp_path / "corner.png"), cwd=tmp_path)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    report = json.loads(out)
    assert [t["track"] for t in report["tracks"]] == ["rep0.csv", "rep1.csv", "rep2.csv"]
    for t in report["tracks"]:
        assert abs(t["values"]["t0"] - T0) < 3 * t["standard_errors"]["t0"]  # 3 fits: 99.7 % each
        assert (tmp_path / f"corner-rep{t['track'][3]}.png").stat().st_size > 0
    assert report["spread"]["t0"]["n"] == 3
    assert (tmp_path / "fit.png").stat().st_size > 0


#: name: (track file, the words its one line must contain). The first block is run through
#: the real command line in subprocesses; the rest call the same entry point in-process
#: (each subprocess pays the ~1-2 s of importing scipy and scanning the plugins).
BAD_TRACKS = {
    "unsorted": ("t,x_plus\n0,0.70\n0.2,0.72\n0.1,0.73\n", "must increase strictly"),
    "repeated": ("t,x_plus\n0,0.70\n0.1,0.72\n0.1,0.73\n", "repeated times"),
    "nan": ("t,x_plus\n0,0.70\n0.1,nan\n0.2,0.73\n", "must be finite"),
    "few": ("t,x_plus\n0,0.70\n", "cannot determine"),
    "outside": ("t,x_plus\n0,0.70\n0.1,1.3\n0.2,0.73\n", "outside the channel"),
}
MORE_BAD_TRACKS = {
    "negative": ("t,x_plus\n0,0.70\n0.1,-0.1\n0.2,0.73\n", "outside the channel"),
    "text": ("t,x_plus\n0,0.70\n0.1,far\n0.2,0.73\n", "is not a number"),
    "column": ("time,x_plus\n0,0.70\n", "unknown column"),
    "units": ("# units: s m\nt,x_plus\n0,0.70\n0.1,0.72\n", "need a [laboratory] scene"),
    "minus-ahead": ("t,x_plus,x_minus\n0,0.70,0.8\n0.1,0.72,0.4\n", "must be < x_plus"),
}
MORE_BAD_KEYS = {
    "not-a-number": ("physics.wetting", "is not a number"),
    "bounds-reversed": ("physics.bendability=5:1", "LO < HI"),
    "no-such-key": ("physics.viscosity", "has no 'viscosity'"),
    "integer-setting": ("numerics.discretiser.degree", "not allowed"),
    "bound-invalid": ("drop.volume=-1:0.5", "the bound -1 is not allowed"),
    "bounds-syntax": ("drop.volume=0.1", "bounds are LO:HI"),
    "twice": ("t0,t0", "listed twice"),
}
SCENE = '[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n'
GOOD = "t,x_plus\n0,0.70\n0.1,0.72\n0.2,0.73\n"


def test_bad_tracks_exit_2_with_one_line(tmp_path) -> None:
    """Through the real command line (side by side), exit status 2, one line on stderr
    naming the problem, no traceback."""
    (tmp_path / "scene.toml").write_text(SCENE)
    procs = {}
    for name, (text, _) in BAD_TRACKS.items():
        (tmp_path / f"{name}.csv").write_text(text)
        procs[name] = _cli("fit", "scene.toml", f"{name}.csv", "--free", "physics.bendability", cwd=tmp_path)
    expected = {k: v[1] for k, v in BAD_TRACKS.items()}
    for name, proc in procs.items():
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 2, (name, err)
        assert "Traceback" not in err and len(err.strip().splitlines()) == 1, (name, err)
        assert expected[name] in err, (name, err)


@pytest.mark.parametrize("name", [*MORE_BAD_TRACKS, *MORE_BAD_KEYS])
def test_more_bad_inputs_exit_2_with_one_line(name, tmp_path, monkeypatch, capsys) -> None:
    from bendoframe.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.toml").write_text(SCENE)
    if name in MORE_BAD_TRACKS:
        text, words = MORE_BAD_TRACKS[name]
        (tmp_path / "track.csv").write_text(text)
        key = "physics.bendability"
    else:
        (tmp_path / "track.csv").write_text(GOOD)
        key, words = MORE_BAD_KEYS[name]
    assert main(["fit", "scene.toml", "track.csv", "--free", key]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and words in err, err


def test_free_keys_reach_plugin_parameters() -> None:
    raw = {**REFERENCE, "channel": {"geometry": {"name": "linear-taper", "alpha": 0.1}}}
    track = synthetic_track(fit_mapping(raw, bf.validate(raw)), TIMES[:5])
    model = make_model(track, fit_mapping(raw, bf.validate(raw)), [("channel.geometry.alpha", 0.0, 0.3)], PLUGINS)
    assert model.free[0].initial == 0.1
    with pytest.raises(FitInputError, match="not a number"):
        make_model(track, fit_mapping(raw, bf.validate(raw)), [("channel.geometry.name", -1, 1)], PLUGINS)


@pytest.mark.slow
def test_two_standard_error_intervals_cover_the_truth_in_95_percent(rng) -> None:
    """Over many noisy repetitions |estimate - truth| < 2 SE should hold in 95.4 % of them
    (t-distribution with 23 dof: 94.3 %). 60 repetitions estimate a coverage of 0.94 to
    +/- 0.03 (binomial), so anything in 0.85 .. 1.0 is consistent; below 0.85 the standard
    errors are too small (measured: see docs/fitting.md)."""
    truth = np.array([5.0, T0])
    hits = np.zeros(2)
    reps = 60
    with Workers(2) as workers:
        for i in range(reps):
            track = noisy_track(rng, name=f"rep{i}")
            model = make_model(track, mapping(bendability=4.0), [("physics.bendability", 1.0, 20.0),
                                                                 ("t0", -0.3, 0.3)], PLUGINS)
            fitted = fit_track(model, workers, starts=1, profile=False)
            hits += np.abs(fitted.best.x - truth) < 2 * fitted.uncertainty.standard_errors
    coverage = hits / reps
    print(f"2-SE coverage over {reps} repetitions: nu {coverage[0]:.3f}, t0 {coverage[1]:.3f}")
    assert np.all(coverage > 0.85)


@pytest.mark.slow
def test_the_profile_of_a_degenerate_pair_is_flat(rng) -> None:
    lab = fit_mapping(LAB, bf.validate(LAB))
    track = synthetic_track(lab, np.linspace(0.1, 1.3, 20), noise=2e-5, rng=rng)
    free = [("laboratory.youngs_modulus", 20e9, 200e9), ("laboratory.strip_thickness", 100e-6, 300e-6)]
    fitted = fit_track(make_model(track, lab, free, PLUGINS), Workers(2), starts=1)
    for profile in fitted.profiles:
        assert not profile.bounded, profile
        assert max(profile.rise) < 1.0  # never rises by one sigma: flat
    assert not any(fitted.determined.values())
    assert any("determines a combination of them, not each" in w for w in fitted.warnings)


@pytest.mark.slow
def test_a_strongly_correlated_pair_with_bounded_profiles_is_determined(rng) -> None:
    # nu and V_hat of one track are correlated by ~ -0.9996 (a faster drop can be a stiffer
    # one or a longer one), beyond DEGENERATE_CORRELATION, yet each is pinned: the profiles
    # rise by one sigma on both sides within a few per cent of the truth.
    # (The fit benchmark's track: 50 points from x_+ = 0.6 to ~0.95, sigma = 0.002.)
    raw = {"drop": {"volume": 0.3, "x_plus": 0.6}, "physics": {"bendability": 5.0}}
    track = synthetic_track(fit_mapping(raw, bf.validate(raw)), np.linspace(0.05, 2.4, 50), noise=0.002,
                            rng=rng, with_sigma=True)
    start = {"drop": {"volume": 0.25, "x_plus": 0.6}, "physics": {"bendability": 4.0}}
    free = [("physics.bendability", 1.0, 20.0), ("drop.volume", 0.1, 0.55)]
    fitted = fit_track(make_model(track, fit_mapping(start, bf.validate(start)), free, PLUGINS), Workers(2))
    assert abs(fitted.uncertainty.correlation[0, 1]) > DEGENERATE_CORRELATION
    assert all(p.bounded for p in fitted.profiles)
    assert fitted.determined == {"physics.bendability": True, "drop.volume": True}
    assert any("each is determined" in w for w in fitted.warnings)


def _judged(correlation: float, se: tuple[float, float], bounded: tuple[bool, bool] | None) -> dict:
    """``TrackFit.determined`` for two parameters of size 1 with these errors, correlation and
    profiles (``None``: none computed)."""
    corr = np.array([[1.0, correlation], [correlation, 1.0]])
    fit = TrackFit(
        track=None, model=SimpleNamespace(free=[SimpleNamespace(key="a", scale=1.0), SimpleNamespace(key="b", scale=1.0)]),
        best=None, starts=[], prediction=None, residuals=np.zeros(3),
        uncertainty=SimpleNamespace(correlation=corr, standard_errors=np.array(se)),
        profiles=[] if bounded is None else [SimpleNamespace(bounded=b) for b in bounded], reach=None)
    return fit.determined


def test_profiles_not_the_correlation_decide_whether_a_correlated_pair_is_determined() -> None:
    strong = -0.9996
    assert _judged(strong, (0.02, 0.02), None) == {"a": False, "b": False}  # no profiles: correlation
    assert _judged(strong, (0.02, 0.02), (True, True)) == {"a": True, "b": True}
    assert _judged(strong, (0.02, 0.02), (True, False)) == {"a": True, "b": False}
    assert _judged(0.5, (0.02, 0.02), None) == {"a": True, "b": True}
    assert _judged(0.5, (2.0, 0.02), (True, True)) == {"a": False, "b": True}  # error above its size


def test_an_interrupted_run_stops_the_fit(rng, monkeypatch) -> None:
    """Ctrl-C inside a model run ends that run with status interrupted and its path; the
    fit must stop there (KeyboardInterrupt), not take the cut path as the model's and go
    on searching, and the cut run is not remembered for the next fit."""
    from bendoframe.interfaces.status import Status
    from bendoframe.studies.fit import model_track

    track = noisy_track(rng)
    model = make_model(track, mapping(), [("physics.bendability", 1.0, 20.0)], PLUGINS)
    real = model_track.run_scene

    def cut(scene):
        result = real(scene)
        result.status = Status.INTERRUPTED
        return result

    monkeypatch.setattr(model_track, "run_scene", cut)
    monkeypatch.setattr(model_track, "_RUNS", {})  # no run of an earlier test answers for this one
    with pytest.raises(KeyboardInterrupt):
        model.predict(np.array([7.25]))
    assert model_track._RUNS == {}
