"""``bendoframe fit --posterior``: the sampler against known posteriors, its report, plot and progress.

A linear model with Gaussian noise and a flat prior has a Gaussian posterior, known exactly:
the sampler, fed its log-probability, must give back its median and credible intervals.
The fit's own model is nearly linear in the time offset t0, so there the posterior must
agree with the fit's Laplace approximation (best fit +/- standard error). Chains are
short and the model cheap (t0 alone costs one run: moving it only re-reads that run).
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit.fit_track import fit_track, make_model
from bendoframe.studies.fit.model_setting import with_numerics
from bendoframe.studies.fit.model_track import fit_mapping
from bendoframe.studies.fit.parameters import FreeParameter
from bendoframe.studies.fit.posterior import ChainInterrupted, sample, sample_fit
from bendoframe.studies.fit.posterior_summary import LEVELS
from bendoframe.studies.fit.report import posterior_lines
from bendoframe.studies.fit.synthetic import synthetic_track, write_track
from bendoframe.studies.fit.workers import Workers

pytest.importorskip("emcee")

PLUGINS = default_plugins()
REFERENCE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
SCENE = '[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n'
TIMES = np.linspace(0.1, 0.95, 25)
#: The toy posterior: the benchmark's (nu, t0) shape, standard deviations 0.007 and 0.005
#: correlated by +0.978 (tests/benchmarks/test_fit_benchmarks.py).
MEAN = np.array([5.0, 0.001])
SD = np.array([0.007, 0.005])
COV = np.outer(SD, SD) * np.array([[1.0, 0.978], [0.978, 1.0]])
FREE = (FreeParameter("a", 1.0, 20.0, 5.0, 5.0), FreeParameter("b", -0.5, 0.5, 0.0, 0.1))


@dataclass(frozen=True)
class Gaussian:
    """The log posterior of a linear model with Gaussian noise and a flat prior: a Gaussian."""

    mean: np.ndarray
    precision: np.ndarray

    def __call__(self, rows: np.ndarray) -> np.ndarray:  # vectorised: one walker a row
        d = rows - self.mean
        return -0.5 * np.einsum("ij,jk,ik->i", d, self.precision, d)


def _toy(steps: int, burn: int, walkers: int = 8, seed: int = 0, center=MEAN):
    """A chain on the toy posterior, started from its own Laplace approximation (it is exact)."""
    return sample(Gaussian(MEAN, np.linalg.inv(COV)), FREE, center, COV, Workers(1), steps=steps, burn=burn,
                  walkers=walkers, seed=seed)


def test_a_gaussian_posterior_is_given_back_with_its_credible_intervals() -> None:
    """16 walkers x 1000 kept steps at tau ~ 8 steps are n ~ 2000 independent samples. The
    median's error is then 1.25 sd / sqrt(n) = 0.03 sd, each end of the 68 % interval's
    sqrt(0.16 * 0.84 / n) / phi(1) = 0.034 sd and of the 95 % interval's 0.06 sd: the
    tolerances (0.15 sd, 8 % of a width) are four or more of those errors."""
    post = _toy(steps=1050, burn=50, walkers=16)
    assert post.long_enough
    for i in range(2):
        assert post.median[i] == pytest.approx(MEAN[i], abs=0.15 * SD[i])
        for level, z in zip(LEVELS, (0.994458, 1.959964)):  # the normal quantiles of 84 % and 97.5 %
            lo, hi = post.intervals[level][i]
            assert hi - lo == pytest.approx(2 * z * SD[i], rel=0.08)
            assert 0.5 * (lo + hi) == pytest.approx(MEAN[i], abs=0.15 * SD[i])
    assert 0.2 < post.acceptance < 0.8
    # the Laplace proposal mixed with differential evolution: ~3 steps here (9 without the
    # proposal, docs/fitting.md); 6 is twice the mix's and two-thirds of the moves' alone
    assert np.all(post.autocorrelation_time < 6)


def test_the_intervals_nest_and_hold_the_median_in_the_report() -> None:
    post = _toy(steps=80, burn=20).as_dict()
    for p in post["parameters"].values():
        (lo68, hi68), (lo95, hi95) = p["interval_68"], p["interval_95"]
        assert lo95 < lo68 < p["median"] < hi68 < hi95
    assert post["samples"] == 8 * 60
    json.dumps(post, allow_nan=False)  # the --json report's entry as it is


def test_a_short_chain_is_reported_too_short_with_the_steps_it_needs() -> None:
    post = _toy(steps=30, burn=5)
    assert not post.long_enough
    assert post.steps_needed == math.ceil(50 * max(post.autocorrelation_time)) > 25
    text = "\n".join(posterior_lines(post.as_dict()))
    assert f"chain too short: 25 steps after the burn-in, need >= 50 tau = {post.steps_needed}" in text
    assert f"--steps {post.steps_needed + 5} or more" in text


def test_walkers_start_inside_the_bounds_even_at_a_bound(rng) -> None:
    """A best fit on a bound: half the Laplace draws fall outside and are drawn again (a
    walker outside would start at zero posterior)."""
    from bendoframe.studies.fit.posterior import _factor, _start

    factor, proper = _factor(COV, FREE)
    assert proper and np.allclose(factor @ factor.T, COV, rtol=1e-12)
    walkers = _start(np.array([5.0, 0.5]), factor, FREE, 64, rng)
    assert np.all(walkers[:, 1] <= 0.5) and np.unique(walkers[:, 1]).size == 64  # none clipped
    factor, proper = _factor(np.full((2, 2), np.nan), FREE)  # no covariance: a hundredth of each size
    assert not proper
    spread = _start(MEAN, factor, FREE, 64, rng)
    assert np.std(spread, axis=0) == pytest.approx([0.05, 0.001], rel=0.3)


def _fitted_offset(rng):
    raw = REFERENCE
    mapping = fit_mapping(raw, bf.validate(raw))
    track = synthetic_track(mapping, TIMES, t0=0.05, noise=0.002, rng=rng)
    model = make_model(track, mapping, [("t0", -0.5, 0.5)], PLUGINS)
    return fit_track(model, Workers(1), starts=1, profile=False)


def test_the_fits_posterior_in_t0_is_its_laplace_approximation(rng) -> None:
    """The model is linear in t0 over a few standard errors, and without stated sigmas the
    likelihood's noise is the fit's residual variance: the posterior is the Gaussian
    best fit +/- SE. 8 walkers x 300 kept steps at tau ~ 5 (one parameter) are n ~ 500
    samples: the median's error is 1.25 / sqrt(n) = 0.06 SE, the 68 % interval's width's
    sqrt(2) x 0.07 = 0.1 SE and the 95 % one's sqrt(2) x 0.12 = 0.17 SE; the tolerances
    are 3.5 to 4 of those."""
    fitted = _fitted_offset(rng)
    best, se = fitted.best.x[0], fitted.uncertainty.standard_errors[0]
    post = sample_fit(fitted, Workers(1), steps=350, burn=50, walkers=8)
    chain_model = with_numerics(fitted.model, post.numerics["setting"])
    assert chain_model.remembered() == 1  # every evaluation re-read the chain's one run
    assert post.median[0] == pytest.approx(best, abs=0.2 * se)
    lo, hi = post.intervals[0.68][0]
    assert hi - lo == pytest.approx(2 * se, abs=0.4 * se)
    lo, hi = post.intervals[0.95][0]
    assert hi - lo == pytest.approx(2 * 1.96 * se, abs=0.6 * se)


def test_the_cli_prints_the_posterior_and_the_corner_plots_path(rng, tmp_path, monkeypatch, capsys) -> None:
    pytest.importorskip("matplotlib")
    from bendoframe.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.toml").write_text(SCENE)
    mapping = fit_mapping(REFERENCE, bf.validate(REFERENCE))
    write_track(synthetic_track(mapping, TIMES, t0=0.05, noise=0.002, rng=rng), tmp_path / "track.csv")
    common = ["fit", "scene.toml", "track.csv", "--free", "t0=-0.5:0.5", "-j", "1", "--no-profile",
              "--posterior", "--steps", "40", "--burn", "10"]
    assert main([*common, "--corner", "corner.png"]) == 0
    out, err = capsys.readouterr()
    assert "posterior (emcee): 32 walkers x 40 steps, the first 10 discarded: 960 samples" in out
    assert "68% credible interval" in out and "95% credible interval" in out
    assert "acceptance fraction" in out and "chain too short: 30 steps" in out
    assert "corner plot corner.png" in out
    assert (tmp_path / "corner.png").stat().st_size > 0
    assert err == ""  # stderr is no terminal here: no progress unless asked

    assert main([*common, "--json", "--progress"]) == 0
    out, err = capsys.readouterr()
    post = json.loads(out)["tracks"][0]["posterior"]
    assert set(post["parameters"]["t0"]) == {"median", "interval_68", "interval_95", "autocorrelation_time"}
    assert post["chain"]["long_enough"] is False and post["chain"]["tol"] == 50
    assert "posterior: step 40/40" in err  # asked for: plain lines on a non-terminal


def test_an_interrupted_posterior_prints_the_fit_and_its_chain_so_far(rng, tmp_path, monkeypatch, capsys) -> None:
    """Ctrl-C during the chain must not lose the finished fit: its report is printed with the
    chain up to its last finished step, marked interrupted, and one line on stderr; exit 130.
    The corner plot asked for is not drawn (the line says so)."""
    from bendoframe.cli import main
    from bendoframe.studies.fit import posterior

    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.toml").write_text(SCENE)
    mapping = fit_mapping(REFERENCE, bf.validate(REFERENCE))
    write_track(synthetic_track(mapping, TIMES, t0=0.05, noise=0.002, rng=rng), tmp_path / "track.csv")
    evaluate = posterior._LogProbability.__call__
    calls = []

    def interrupted_at_the_30th(self, rows):
        calls.append(len(rows))
        if len(calls) == 30:
            raise KeyboardInterrupt
        return evaluate(self, rows)

    monkeypatch.setattr(posterior._LogProbability, "__call__", interrupted_at_the_30th)
    common = ["fit", "scene.toml", "track.csv", "--free", "t0=-0.5:0.5", "-j", "1", "--no-profile",
              "--posterior", "--steps", "40", "--burn", "5", "--corner", "corner.png"]
    assert main(common) == 130
    out, err = capsys.readouterr()
    assert "best fit" in out and "32 walkers interrupted after" in out and "chain interrupted:" in out
    assert err.count("\n") == 1 and err.startswith("bendoframe: interrupted; during the posterior, after ")
    assert "the report of the track fitted so far is printed, no plot was drawn" in err
    assert not (tmp_path / "corner.png").exists()

    calls.clear()
    assert main([*common, "--json"]) == 130
    report = json.loads(capsys.readouterr().out)
    post = report["tracks"][0]["posterior"]
    assert report["interrupted"] is True and post["chain"]["interrupted"] is True and report["free"] == ["t0"]
    assert 0 < post["steps"] < 40 and post["samples"] == 32 * (post["steps"] - 5)


@pytest.mark.parametrize(("args", "words"), [
    (["--corner", "c.png"], "--corner draws the posterior's samples: add --posterior"),
    (["--posterior", "--steps", "40"], "--steps must be > --burn"),
    (["--posterior", "--burn", "-1"], "--burn must be a whole number in 0 <= --burn"),
    (["--posterior", "--walkers", "3"], "--walkers must lie in 4 <= --walkers"),
])
def test_bad_chain_options_exit_2_with_one_line(args, words, tmp_path, monkeypatch, capsys) -> None:
    from bendoframe.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.toml").write_text(SCENE)
    (tmp_path / "track.csv").write_text("t,x_plus\n0,0.70\n0.1,0.72\n0.2,0.73\n")
    assert main(["fit", "scene.toml", "track.csv", "--free", "physics.bendability", *args]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and words in err, err


def test_the_commands_help_gives_the_samplers_defaults(capsys) -> None:
    """The command line does not import the sampler (it loads scipy), so it states its defaults itself."""
    from bendoframe.cli import main
    from bendoframe.studies.fit.posterior import (
        BURN,
        CHECK_EVERY,
        MAX_STEPS,
        MIN_WALKERS,
        WALKERS_PER_PARAMETER,
    )

    with pytest.raises(SystemExit):
        main(["fit", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert (f"checked every {CHECK_EVERY} steps, at most {MAX_STEPS})" in text
            and f"discarded first (default {BURN})" in text
            and f"walkers (default max({MIN_WALKERS}, {WALKERS_PER_PARAMETER} k))" in text)


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_is_plain_lines_without_tqdm_and_nothing_unasked_off_a_terminal(monkeypatch) -> None:
    from bendoframe.cli import chain_progress
    from bendoframe.cli.chain_progress import ChainProgress

    monkeypatch.setattr(chain_progress, "EVERY_S", 0.0)
    log = io.StringIO()
    for show in (None, False):
        quiet = ChainProgress(4, "posterior", show, log)
        quiet(4)
    assert log.getvalue() == ""
    monkeypatch.setitem(__import__("sys").modules, "tqdm", None)  # tqdm not installed
    terminal = _Terminal()
    progress = ChainProgress(4, "posterior", None, terminal)
    for done in range(1, 5):
        progress(done)
    progress.close()
    lines = terminal.getvalue().splitlines()
    assert len(lines) == 4 and lines[1].startswith("posterior: step 2/4, ") and lines[1].endswith(" s left")
    # a chain that runs until it is long enough has no time left to tell, only its most steps
    terminal = _Terminal()
    progress = ChainProgress(5000, "posterior", None, terminal, until=True)
    progress(25)
    progress.close()
    line = terminal.getvalue().strip()
    assert line.startswith("posterior: step 25 (until long enough, at most 5000), ") and "left" not in line


def test_the_laplace_proposal_is_the_t_it_says_and_its_ratio_is_q_x_over_q_x_new() -> None:
    """The Metropolis-Hastings ratio is right only if the log-ratio is log q(x) - log q(x') of
    the density the draws come from: both checked against scipy's multivariate t. 20 000
    draws estimate the t's covariance (df / (df - 2) times its scale) to ~2 % (its fourth
    moment is infinite at df = 4, so the estimate is heavy-tailed: 15 %)."""
    from scipy import stats

    from bendoframe.studies.fit.laplace_move import DF, WIDEN, LaplaceProposal

    factor = np.linalg.cholesky(COV)
    proposal = LaplaceProposal(MEAN, factor)
    random = np.random.RandomState(3)
    x = MEAN + random.standard_normal((50, 2)) @ factor.T
    proposed, log_ratio = proposal(x, random)
    t = stats.multivariate_t(MEAN, WIDEN**2 * COV, df=DF)
    np.testing.assert_allclose(log_ratio, t.logpdf(x) - t.logpdf(proposed), rtol=1e-10, atol=1e-10)
    draws, _ = proposal(np.tile(MEAN, (20_000, 1)), random)
    np.testing.assert_allclose(np.cov(draws.T), WIDEN**2 * COV * DF / (DF - 2), rtol=0.15)
    assert np.corrcoef(draws.T)[0, 1] == pytest.approx(0.978, abs=0.01)


def test_a_chain_runs_until_it_is_long_enough_by_a_margin() -> None:
    """Without ``steps`` the chain stops at a check that keeps LENGTH_MARGIN x 50 tau, so its
    report says long enough, long before MAX_STEPS (tau ~ 3 steps here)."""
    from bendoframe.studies.fit.posterior import CHECK_EVERY, LENGTH_MARGIN, MAX_STEPS

    post = sample(Gaussian(MEAN, np.linalg.inv(COV)), FREE, MEAN, COV, Workers(1), walkers=32)
    assert post.until_long_enough and post.long_enough
    assert post.steps % CHECK_EVERY == 0 and post.steps < MAX_STEPS
    assert post.steps_kept >= LENGTH_MARGIN * 50 * max(post.autocorrelation_time)
    assert post.evaluations == 32 * (post.steps + 1)


def test_a_chain_that_reaches_its_most_steps_is_reported_too_short(monkeypatch) -> None:
    from bendoframe.studies.fit import posterior

    monkeypatch.setattr(posterior, "MAX_STEPS", 40)
    post = posterior.sample(Gaussian(MEAN, np.linalg.inv(COV)), FREE, MEAN, COV, Workers(1), burn=10)
    assert post.steps == 40 and post.until_long_enough and not post.long_enough


def test_without_a_proper_covariance_there_is_no_laplace_proposal(monkeypatch) -> None:
    """A singular covariance (a degenerate pair) is no approximation to propose from: the
    chain moves by differential evolution alone; a proper one builds the proposal."""
    from bendoframe.studies.fit import posterior

    built = []
    monkeypatch.setattr(posterior, "LaplaceProposal", lambda *a: built.append(a) or LaplaceStub())
    singular = np.outer(SD, SD)  # correlation exactly 1
    post = posterior.sample(Gaussian(MEAN, np.linalg.inv(COV)), FREE, MEAN, singular, Workers(1), steps=12, burn=2)
    assert built == [] and post.samples.shape == (posterior.MIN_WALKERS * 10, 2)
    posterior.sample(Gaussian(MEAN, np.linalg.inv(COV)), FREE, MEAN, COV, Workers(1), steps=12, burn=2)
    assert len(built) == 1


class LaplaceStub:
    """Proposes where the walkers are (always accepted): enough to run a chain."""

    def __call__(self, coords, random):
        return coords.copy(), np.zeros(len(coords))


def test_the_chain_runs_the_cheapest_sampling_setting_within_the_fits_rule(rng) -> None:
    """The chain needs no smooth residuals, so its runs may be Radau's (batched): the cheapest
    step of SAMPLING_LADDER whose error at the best fit is below the rule, said in the report;
    a scene that names its own numerics keeps them."""
    from bendoframe.studies.fit.model_setting import NOISE_FRACTION
    from bendoframe.studies.fit.sampling_setting import SAMPLING_LADDER

    fitted = _fitted_offset(rng)
    post = sample_fit(fitted, Workers(1), steps=30, burn=10).as_dict()
    num = post["numerics"]
    assert num["sampling_ladder_level"] == 0 and num["setting"]["method"] == SAMPLING_LADDER[0]["method"] == "Radau"
    assert num["error_over_noise"] < NOISE_FRACTION
    text = "\n".join(posterior_lines(post))
    assert "chain's runs: spectral-pressure, degree 8, Radau rtol 1e-05 (sampling step 0; error at the best fit" in text

    own = {**REFERENCE, "numerics": {"discretiser": {"name": "spectral-pressure", "degree": 10}, "method": "BDF"}}
    mapping = fit_mapping(own, bf.validate(own))
    track = synthetic_track(mapping, TIMES, t0=0.05, noise=0.002, rng=rng)
    fitted = fit_track(make_model(track, mapping, [("t0", -0.5, 0.5)], PLUGINS), Workers(1), starts=1, profile=False)
    num = sample_fit(fitted, Workers(1), steps=30, burn=10).as_dict()["numerics"]
    assert num["sampling_ladder_level"] is None and num["setting"]["method"] == "BDF"
    assert num["setting"]["discretiser"]["degree"] == 10


@dataclass
class _InterruptedAt:
    """The toy posterior, interrupted (as Ctrl-C would) at its ``at``-th evaluation."""

    at: int
    calls: int = 0

    def __call__(self, rows: np.ndarray) -> np.ndarray:
        self.calls += 1
        if self.calls == self.at:
            raise KeyboardInterrupt
        return Gaussian(MEAN, np.linalg.inv(COV))(rows)


@pytest.mark.parametrize("at", [1, 4, 30])
def test_an_interrupted_chain_keeps_its_finished_steps(at) -> None:
    """The interrupt carries the chain up to its last finished step. After the start's
    evaluation a step takes one evaluation (the Laplace proposal moves every walker) or two
    (a differential-evolution move, one per half of the ensemble), and the step cut short is
    not kept. With the same seed the steps kept are exactly the first steps of the chain run
    to its end, so nothing in them depends on the interrupt."""
    with pytest.raises(ChainInterrupted) as caught:
        sample(_InterruptedAt(at), FREE, MEAN, COV, Workers(1), steps=20, burn=5, walkers=8)
    part = caught.value.posterior
    whole = _toy(20, 5)
    finished = part.steps
    assert part.interrupted and not part.long_enough
    assert (at - 2) // 2 <= finished <= max(at - 2, 0)
    kept = max(finished - 5, 0)
    assert part.samples.shape == (8 * kept, 2)
    np.testing.assert_array_equal(part.samples, whole.samples[: 8 * kept])
    report = part.as_dict()
    assert report["chain"]["interrupted"] is True
    assert (report["parameters"]["a"]["median"] is None) == (kept == 0)  # no samples: nothing to say, not NaN
    json.dumps(report, allow_nan=False)
    text = "\n".join(posterior_lines({**report, "numerics": {}}))
    assert f"8 walkers interrupted after {finished} steps" in text
    assert ("chain interrupted in its burn-in" if kept == 0 else "chain interrupted: ") in text


@pytest.mark.parametrize("at", [1, 4])
def test_an_interrupt_stops_the_chain_without_emcees_printout(at, capsys) -> None:
    """emcee prints the walkers and a traceback to standard output for any exception in the
    log probability; an interrupt must reach the caller as itself, with nothing printed, and
    no evaluation after it (at the start's evaluation too)."""
    log_probability = _InterruptedAt(at)
    with pytest.raises(KeyboardInterrupt):
        sample(log_probability, FREE, MEAN, COV, Workers(1), steps=20, burn=5)
    out, err = capsys.readouterr()
    assert out == "" and "emcee" not in err
    assert log_probability.calls == at
