"""pytest-benchmark timings of the reference run, by discretiser and resolution.

    python -m pytest tests/benchmarks -m benchmark --benchmark-only                 # all (minutes)
    python -m pytest tests/benchmarks -m benchmark --benchmark-only -k spectral     # the fast scheme only
    python -m pytest tests/benchmarks -m benchmark --benchmark-only --benchmark-json out.json

The reference scene is nu = 5, V_hat = 0.3, x_+(0) = 0.7 run until x_+ = 1 (the paper's
reference case). Each benchmark stores t_0.7, its significant digits against ``REFERENCE_T07``, the
steps and the end status in ``extra_info``; a setting that fails is timed to its failure
and says so there. ``tests/benchmarks/run.py`` prints the same measurements as a table.
"""

from __future__ import annotations

import pytest

import bendoframe as bf

#: Each scheme's resolution parameter.
RESOLUTION = {"finite-volume": "cells", "spectral-pressure": "degree"}
from bendoframe.host.manager import default_plugins
from bendoframe.studies.convergence.richardson import significant_digits

#: t_0.7 of the continuum model: spectral-pressure at N = 12 and 16, rtol 1e-10, agree to
#: 1e-9; finite-volume extrapolations from 20..50 cells give 0.972072 .. 0.972077.
REFERENCE_T07 = 0.9720733

PLUGINS = default_plugins()


def reference_scene(discretiser: str, cells: int, rtol: float, max_steps: int | None = None):
    numerics = {"discretiser": {"name": discretiser, RESOLUTION[discretiser]: cells}, "rtol": rtol, "atol": rtol * 1e-3}
    if max_steps is not None:
        numerics["max_steps"] = max_steps
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                        "numerics": numerics, "run": {"t_end": 100.0}})


def record(benchmark, result, reference: float) -> None:
    t07 = result.t_X(0.7)
    benchmark.extra_info.update({
        "status": result.status.value, "message": result.message, "steps": result.stats["steps"],
        "t07": t07, "digits": None if t07 is None else significant_digits(abs(t07 - reference), reference),
    })


def run(benchmark, scene, rounds: int = 3, reference: float = REFERENCE_T07):
    result = benchmark.pedantic(bf.run_scene, args=(scene,), rounds=rounds, iterations=1)
    record(benchmark, result, reference)
    return result


@pytest.mark.parametrize("rtol", [1e-5, 3e-6, 1e-6, 1e-8])
@pytest.mark.parametrize("cells", [6, 8, 12])
def test_spectral_pressure(benchmark, cells, rtol):
    result = run(benchmark, reference_scene("spectral-pressure", cells, rtol), rounds=5)
    assert result.status is bf.Status.REACHED_X1


@pytest.mark.parametrize("cells", [50, 100, 200])
def test_finite_volume(benchmark, cells):
    """rtol 1e-5; from ~200 cells round-off stalls the Newton iterations (docs/performance.md),
    so each run is capped at 3000 steps and a capped run reports ``failed``. 400 and 800
    cells are refused before a run (the predicted round-off floor, docs/stability.md)."""
    run(benchmark, reference_scene("finite-volume", cells, 1e-5, max_steps=3000), rounds=3)


def test_the_default_setting(benchmark):
    """A scene without [numerics]: spectral-pressure at its defaults (N = 16, rtol 5e-8)."""
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                         "run": {"t_end": 100.0}})
    result = run(benchmark, scene, rounds=5)
    assert result.status is bf.Status.REACHED_X1


def test_point_force(benchmark):
    """The V -> 0 model: two unknowns (t_0.7 is its own limit, 6 (1 - X) / (|nu| V X) = 1.714)."""
    limit = 6 * 0.3 / (5.0 * 0.3 * 0.7)  # its digits are against this, its own exact value
    result = run(benchmark, reference_scene("point-force", 1, 1e-8), rounds=5, reference=limit)
    assert result.t_X(0.7) == pytest.approx(limit, rel=1e-6)
