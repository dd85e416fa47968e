"""Shared test configuration: floating-point traps, a seeded generator, hypothesis profiles.

* Every test runs with numpy's floating-point errors raised (``divide``, ``over``,
  ``invalid``), so a silent NaN or infinity fails loudly where it is made. Underflow is
  left alone: scipy's BDF computes its smallest step as ``nextafter(t, inf) - t``, which
  underflows at ``t = 0`` (a denormal) on every run and means nothing.
* numpy and scipy.linalg are loaded here, first, so that both BLAS libraries (scipy's wheel
  bundles its own) start with the environment's thread settings: importing
  ``bendoframe.cli`` sets the BLAS thread variables for the processes a command starts, and
  a BLAS loaded after it would run every later test on one thread, which moves round-off in
  the recorded comparisons (tests/physics/test_numbers_unchanged.py) whatever the order.
* ``rng``: a ``numpy.random.Generator`` with a fixed seed, the same on every run.
* hypothesis profiles, chosen by the environment variable ``BENDOFRAME_HYPOTHESIS_PROFILE``:
  ``ci`` (the default: derandomised, no example database, few examples and no shrinking,
  so the suite is quick and reproducible) and ``thorough`` (many random examples, for nightly runs).
  See ``docs/testing.md``.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
import scipy.linalg  # noqa: F401 - its BLAS loads before any test sets the thread variables
from hypothesis import HealthCheck, Phase, settings

PROFILE_VARIABLE = "BENDOFRAME_HYPOTHESIS_PROFILE"

settings.register_profile(
    "ci",
    deadline=None,  # a simulation takes ~0.2-2 s; a per-example deadline would be noise
    derandomize=True,  # the same examples on every run: a CI failure reproduces locally
    database=None,  # no example database carried from one run to the next
    # few examples: 25 for cheap properties; the simulation properties take a quarter of
    # the profile's count (SIMULATIONS in tests/physics/test_properties.py), 6 here
    max_examples=25,
    # no shrinking: each example is a simulation, and shrinking one failure can take many
    # minutes; the first failing example is printed with its scene, which is enough to rerun
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile(
    "thorough",
    deadline=None,
    derandomize=False,
    database=None,
    max_examples=400,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile(os.environ.get(PROFILE_VARIABLE, "ci"))


@pytest.fixture(autouse=True)
def _raise_on_floating_point_errors():
    """numpy raises on division by zero, overflow and invalid operations in every test."""
    with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):
        yield


@pytest.fixture
def rng() -> np.random.Generator:
    """A random generator with a fixed seed: tests that draw numbers are reproducible."""
    return np.random.default_rng(74503)  # any fixed seed; this one is the paper's article number
