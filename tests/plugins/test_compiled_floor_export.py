"""The compiled-floor benchmark's export (tests/benchmarks/compiled_floor.py), without a compiler:
the constants it writes for the C kernel are all the spectral-pressure balances use, and the
benchmark without a compiler says so and succeeds."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest


@pytest.fixture(scope="module")
def floor():
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "compiled_floor.py"
    spec = importlib.util.spec_from_file_location("compiled_floor", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses resolve their annotations there
    spec.loader.exec_module(module)
    yield module
    del sys.modules[spec.name]


def test_the_exported_constants_reproduce_the_balances(floor, tmp_path):
    """The stages' (Phi, G, F) rebuilt from the exported arrays alone, as the C kernel builds
    them, agree with ``system.balances`` at a real mid-run state; and the written file holds
    every array at full precision (``%.17g`` reads back exactly).

    Tolerance 1e-13 of each array's largest entry: the same numpy products grouped otherwise
    agree to 2e-16 here; an exported constant missing or stale moves them by far more (nu
    off by 1e-6 moves F by 5e-5 of its largest entry)."""
    degree = 12
    arrays = floor.exported(floor.case_at(degree))
    phi, frame, force = floor.exported_balances(arrays, degree)
    for mine, python in ((phi, arrays["py_phi"]), (frame, arrays["py_frame"]), (force, arrays["py_force"])):
        assert np.max(np.abs(mine - python)) <= 1e-13 * np.max(np.abs(python))
    assert np.max(np.abs(force[:, degree + 1 :])) > 0.0  # the end rows: the law's pressures enter
    path = tmp_path / "case.txt"
    floor.write(arrays, degree, path)
    lines = path.read_text().splitlines()
    assert lines[0] == f"N {degree} Q {arrays['powers'].shape[0]}"
    for line, (name, value) in zip(lines[1:], arrays.items(), strict=True):
        got, size, *values = line.split()
        assert (got, int(size)) == (name, value.size)
        assert np.array_equal(np.array(values, dtype=float), value.ravel())


def test_without_a_compiler_the_benchmark_says_so_and_succeeds(floor, monkeypatch, capsys):
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(floor.shutil, "which", lambda name: None)
    assert floor.main([]) == 0
    assert "no C compiler" in capsys.readouterr().out
