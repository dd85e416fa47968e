"""pytest-benchmark timings of ``bendoframe fit`` on 50-point synthetic tracks.

    python -m pytest tests/benchmarks/test_fit_benchmarks.py -m benchmark --benchmark-only
    python -m pytest tests/benchmarks/test_fit_benchmarks.py -m benchmark --benchmark-only --benchmark-json out.json

Targets (docs/fitting.md): a one-parameter fit under 10 s, a two-parameter fit under 30 s
(median wall time, with the profile-likelihood intervals), and a two-parameter fit with its
posterior (``bendoframe fit --posterior -j 2`` with the default chain) under 2 minutes. Each fit is the whole analysis:
coarse grid, two trust-region starts, covariance and profiles, on the reference case
nu = 5, V_hat = 0.3 from x_+(0) = 0.6 with the fit's fast scheme (spectral-pressure,
degree 8, rtol 1e-6). Every fit is timed with ``jobs`` = 1 (in this process) and 2 (a
pool of two workers, started inside each round as ``bendoframe fit -j 2`` would: the
pool's start-up, ~0.3 s, is part of the time; the fork server the pools fork from starts
once per process, ~2-5 s, before the timings, see ``_fork_server``); the test id names
which. ``extra_info`` keeps the
fitted values and their standard errors, the starts' evaluations, the median CPU time
of the rounds (this process plus the pool's workers), and the machine's load average (on
a shared machine the wall time varies with it; the CPU time much less).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit import fit_mapping, fit_track, make_model, synthetic_track
from bendoframe.studies.fit.workers import Workers

PLUGINS = default_plugins()
RAW = {"drop": {"volume": 0.3, "x_plus": 0.6}, "physics": {"bendability": 5.0}}
TIMES = np.linspace(0.05, 2.4, 50)  # x_+ from 0.6 to ~0.95 of L (the end is reached at 2.53)


def _track():
    truth = fit_mapping(RAW, bf.validate(RAW))
    return synthetic_track(truth, TIMES, t0=0.0, noise=0.002, rng=np.random.default_rng(1), with_sigma=True)


def _start(**physics):
    raw = {**RAW, "physics": {**RAW["physics"], **physics.pop("physics", {})}, **physics}
    return fit_mapping(raw, bf.validate(raw))


CPU_S: list[float] = []
JOBS = [pytest.param(1, id="jobs1"), pytest.param(2, id="jobs2")]


@pytest.fixture(scope="module", autouse=True)
def _fork_server():
    """Start the pools' fork server (bendoframe preloaded) once, outside the timed rounds."""
    with Workers(2) as workers:
        workers.map(abs, [1, 2])


def _fit(model, jobs):
    model.forget()  # every round starts cold: no remembered runs (a new pool has none)
    c0 = time.process_time()
    with Workers(jobs) as workers:
        fitted = fit_track(model, workers)
    CPU_S.append(time.process_time() - c0 + workers.worker_cpu_s)
    return fitted


def _record(benchmark, fitted) -> None:
    benchmark.extra_info.update({
        "cpu_s_median": statistics.median(CPU_S[-3:]),  # CPU of the fit: less load-dependent
        "values": fitted.values,
        "standard_errors": [float(s) for s in fitted.uncertainty.standard_errors],
        "starts_evaluations": [f.nfev for f in fitted.starts],
        "load_average": [float(v) for v in Path("/proc/loadavg").read_text().split()[:3]],
    })


@pytest.mark.parametrize("jobs", JOBS)
def test_fit_one_parameter(benchmark, jobs):
    model = make_model(_track(), _start(physics={"bendability": 4.0}), [("physics.bendability", 1.0, 20.0)], PLUGINS)
    fitted = benchmark.pedantic(_fit, args=(model, jobs), rounds=3, iterations=1)
    _record(benchmark, fitted)
    assert abs(fitted.best.x[0] - 5.0) < 3 * fitted.uncertainty.standard_errors[0]


@pytest.mark.parametrize("jobs", JOBS)
def test_fit_two_parameters(benchmark, jobs):
    """nu and V_hat: both change the run, so every step of both costs runs (t0 would not)."""
    model = make_model(_track(), _start(physics={"bendability": 4.0}, drop={"volume": 0.25, "x_plus": 0.6}),
                       [("physics.bendability", 1.0, 20.0), ("drop.volume", 0.1, 0.55)], PLUGINS)
    fitted = benchmark.pedantic(_fit, args=(model, jobs), rounds=3, iterations=1)
    _record(benchmark, fitted)
    assert np.all(np.abs(fitted.best.x - [5.0, 0.3]) < 3 * fitted.uncertainty.standard_errors)


@pytest.mark.parametrize("jobs", JOBS)
@pytest.mark.parametrize("free", [[("physics.bendability", 1.0, 20.0), ("t0", -0.5, 0.5)]], ids=["nu+t0"])
def test_fit_with_time_offset(benchmark, free, jobs):
    """nu and t0: t0 only shifts the clock, so it costs hardly more than nu alone."""
    model = make_model(_track(), _start(physics={"bendability": 4.0}), free, PLUGINS)
    fitted = benchmark.pedantic(_fit, args=(model, jobs), rounds=3, iterations=1)
    _record(benchmark, fitted)


def _fit_and_sample(model):
    """``bendoframe fit --posterior -j 2``: the fit, then its posterior with the default chain."""
    from bendoframe.studies.fit.posterior import sample_fit

    model.forget()
    c0 = time.process_time()
    with Workers(2) as workers:
        fitted = fit_track(model, workers)
        post = sample_fit(fitted, workers)
    CPU_S.append(time.process_time() - c0 + workers.worker_cpu_s)
    return fitted, post


# three rounds of a ~2 minute analysis, longer on a loaded machine: past the suite's 300 s a test
@pytest.mark.timeout(3600)
def test_posterior_two_parameters(benchmark):
    """nu and t0 with the default chain (32 walkers until long enough, 50 steps discarded) on
    two workers: ~7 000 runs, one per evaluation (t0 alone would re-read a run, but every move
    changes nu)."""
    pytest.importorskip("emcee")
    model = make_model(_track(), _start(physics={"bendability": 4.0}),
                       [("physics.bendability", 1.0, 20.0), ("t0", -0.5, 0.5)], PLUGINS)
    fitted, post = benchmark.pedantic(_fit_and_sample, args=(model,), rounds=3, iterations=1)
    _record(benchmark, fitted)
    benchmark.extra_info["posterior"] = {k: v for k, v in post.as_dict().items() if k != "parameters"}
    benchmark.extra_info["autocorrelation_time"] = [float(t) for t in post.autocorrelation_time]
    assert post.long_enough
