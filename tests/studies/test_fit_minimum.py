"""A fit's best fit is its minimum, and the model's numerical error is below the track's noise.

The held-out track tests/data/fit_restart_track.csv (made at a converged setting, not the
fit's) is one whose first search stops in a local minimum: its chi^2 has a kink where t0
crosses the first time (a point before the release is held at x_+(0), one just after it
sees the release's fast start, ~12 L/tau_c). Its profiles find a point 7 thresholds lower;
the fit restarts from there and reports the lowest point. The slow study repeats the check
over 50 tracks fitted from two starts each (tests/fit_minimum.py).
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
from fit_minimum import noise_floor, study
from paths import DATA

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit import fit_mapping, fit_track, make_model, read_tracks, track_report
from bendoframe.studies.fit.model_setting import LADDER, NOISE_FRACTION, REFERENCE, with_numerics
from bendoframe.studies.fit.profile import lowest
from bendoframe.studies.fit.synthetic import synthetic_track
from bendoframe.studies.fit.track import Track
from bendoframe.studies.fit.workers import Workers

#: the module (the package's name ``fit_track`` is its function)
fit_track_module = importlib.import_module("bendoframe.studies.fit.fit_track")
PLUGINS = default_plugins()
START = {"drop": {"volume": 0.17821741654711493, "x_plus": 0.5782808141184816}, "physics": {"bendability": 5.4}}
FREE = [("physics.bendability", -math.inf, math.inf), ("t0", -math.inf, math.inf)]


def _model(track: Track, start: dict = START):
    return make_model(track, fit_mapping(start, bf.validate(start)), FREE, PLUGINS)


@pytest.fixture(scope="module")
def restart_track() -> Track:
    (track,) = read_tracks(DATA / "fit_restart_track.csv")
    return track


@pytest.fixture(scope="module")
def restarted(restart_track):
    """The whole analysis of the held-out track (profiles and restarts), once."""
    return fit_track(_model(restart_track), Workers(1))


def test_a_profile_point_below_the_best_fit_restarts_the_search(restart_track, restarted, monkeypatch) -> None:
    fitted = restarted
    report = track_report(fitted)
    assert fitted.restarts >= 1 and report["restarts"] == fitted.restarts
    # the best fit is now the lowest point seen, within RESTART_BELOW of the threshold
    assert lowest(fitted.profiles)[0] >= -fit_track_module.RESTART_BELOW
    assert all(min(p["rise"]) >= -fit_track_module.RESTART_BELOW for p in report["profile"].values())
    assert not any("not the lowest point" in w for w in fitted.warnings)
    # without restarts the same fit reports a best fit its own profile undercuts (the case)
    monkeypatch.setattr(fit_track_module, "MAX_RESTARTS", 0)
    stuck = fit_track(_model(restart_track), Workers(1))
    assert lowest(stuck.profiles)[0] < -1.0
    assert any("not the lowest point" in w for w in stuck.warnings)
    assert stuck.chi2 > fitted.chi2


def test_the_setting_is_refined_until_the_models_error_is_a_tenth_of_the_noise(restarted) -> None:
    fitted = restarted
    num = fitted.numerical
    # measured at this best fit: the fast scheme's error is 0.22 of the noise, the next step's
    # 0.04 (at the local minimum the first search found it was 0.06: the rule is applied
    # again after every restart)
    assert num.level == 1 and num.noise_from == "residuals"
    assert num.ratio < NOISE_FRACTION and num.error == pytest.approx(num.ratio * num.noise, rel=1e-9)
    assert fitted.model.mapping["numerics"]["rtol"] == LADDER[1]["rtol"]
    entry = track_report(fitted)["numerics"]
    assert entry["ladder_level"] == 1 and entry["error_over_noise"] < NOISE_FRACTION
    # the error, re-measured independently: this setting's x_+ against the reference's
    x = fitted.best.x
    own = fitted.model.predict(x).x_plus
    ref = with_numerics(fitted.model, REFERENCE).predict(x).x_plus
    assert np.max(np.abs(own - ref)) == pytest.approx(num.error, rel=1e-9)


def test_a_noisy_track_keeps_the_fast_scheme_and_a_stated_sigma_is_the_noise() -> None:
    raw = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
    truth = bf.validate({**raw, "numerics": REFERENCE}).model_dump(mode="json")
    track = synthetic_track(truth, np.linspace(0.1, 0.95, 25), t0=0.05, noise=0.005,
                            rng=np.random.default_rng(4), with_sigma=True)
    fitted = fit_track(_model(track, raw), Workers(1), starts=1, profile=False)
    assert fitted.numerical.level == 0 and fitted.numerical.noise_from == "sigma"
    assert fitted.numerical.ratio < NOISE_FRACTION
    # with sigmas chi^2 is dimensionless, and its reduced value is chi^2 / (n - k)
    assert fitted.reduced_chi2 == pytest.approx(fitted.chi2 / 23) and 0.3 < fitted.reduced_chi2 < 2.0


def test_a_track_without_noise_takes_the_finest_step_and_says_the_rule_is_not_met() -> None:
    """Without noise the residuals are the model's own error, so no setting can be a tenth
    of them: the fit climbs the whole ladder, once, and warns."""
    raw = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
    truth = bf.validate({**raw, "numerics": REFERENCE}).model_dump(mode="json")
    track = synthetic_track(truth, np.linspace(0.1, 0.95, 25), t0=0.05)
    fitted = fit_track(_model(track, raw), Workers(1), starts=1, profile=False)
    assert fitted.numerical.level == len(LADDER) - 1 and not fitted.numerical.below
    assert any("above the 0.1 the fit asks for" in w for w in fitted.warnings)


def test_reduced_chi2_is_reported_without_sigmas(restarted) -> None:
    fitted = restarted
    report = track_report(fitted)
    # no sigmas: chi^2 is a sum of squared lengths, its reduced value the residual variance s^2
    assert report["reduced_chi2"] == pytest.approx(fitted.chi2 / 38)
    assert report["chi2_units"] == "L^2"
    assert math.sqrt(report["reduced_chi2"]) == pytest.approx(0.0016, rel=0.3)  # the track's noise


def test_the_objectives_noise_floor_is_far_below_the_threshold(restart_track) -> None:
    """chi^2 at steps of 1e-2 standard errors, less the reference's and its quadratic:
    the runs' noise. Measured 1e-8 (nu) and 9e-5 (t0) of the one-sigma threshold at the fast
    scheme (docs/fitting.md); the restart test RESTART_BELOW = 0.02 needs it far below."""
    model = with_numerics(_model(restart_track), LADDER[0])
    x, se = np.array([4.5918, -5.4e-5]), np.array([0.00156, 0.00085])
    reference = with_numerics(model, REFERENCE)
    for k in range(2):
        assert noise_floor(model, x, k, 1e-2 * se[k], against=reference) < 1e-3


@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_over_50_held_out_tracks_the_best_fit_is_the_minimum_and_the_starts_agree() -> None:
    """50 tracks over nu in [-8, 8], V_hat in [0.1, 0.4], x_+(0) in [0.5, 0.7], offsets,
    noise 0.001-0.005, nu and t0 free, each fitted from two starts (tests/fit_minimum.py;
    the evidence of docs/fitting.md is the same study, tests/benchmarks/fit_minimum_study.py)."""
    result = study(seed=2027, count=50, jobs=2)
    fits = [f for t in result["tracks"] for f in t["fits"]]
    assert len(fits) == 100
    # no profile point below the reported best fit by more than RESTART_BELOW of the threshold
    assert min(f["lowest_rise"] for f in fits) >= -fit_track_module.RESTART_BELOW
    # the two starts give the same best fit to 0.1 standard error in every parameter
    assert max(max(t["starts_apart_se"]) for t in result["tracks"]) < 0.1
    # the model's error below a tenth of the noise in every fit
    assert max(f["error_over_noise"] for f in fits) < NOISE_FRACTION
    # recovery within 2 SE, 95.4 % expected. Tracks whose points all follow the release
    # (t0 <= 0, ~22 of them: binomial sd 4.5 %) and nu over all 50 (sd 3 %): below 80 %
    # (over 3 sd) the errors would be too small. t0 of a track with a point before the
    # release is excluded: its minimum sits at the kink where t0 crosses a track time, and
    # its linearised error there is not an error (docs/fitting.md).
    after = [t for t in result["tracks"] if t["t0"] <= 0]
    assert np.mean([abs(t["z"][0]) < 2 for t in result["tracks"]]) > 0.8
    assert np.mean([abs(t["z"][1]) < 2 for t in after]) > 0.8
