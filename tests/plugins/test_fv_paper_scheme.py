"""The finite-volume scheme is the supplement's, term by term: its meniscus closure and the
numbers it gives on the reference drop.

Their right-hand side (the authors' ``fout``) equals ours to ~1e-11 of its size, the
rounding of the fifth differences, and their t_0.7 is compared with ours by
``tests/benchmarks/paper_cases.py``, which runs their code under GNU Octave (not needed here).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from bendoframe_plugins.finite_volume.closure import inner_ghosts, one_sided

import bendoframe as bf

#: The continuum t_0.7 of the reference (spectral-pressure N = 12, 16 at rtol 1e-10).
CONTINUUM_T07 = 0.9720733
#: t_0.7 at 50 and 100 cells, rtol = atol = 1e-8 (the authors' settings), as measured when
#: the scheme became theirs; their code under Octave gave 0.9725598 and 0.9721454, and
#: the difference is their ode15s's temporal error (docs/stability.md).
RECORDED = {50: 0.9725882055584829, 100: 0.9722008417882372}


def _cubic(z):
    return 0.3 + 0.02 * z - 0.5 * z**2 + 1.7 * z**3


@pytest.mark.parametrize("at_end", [False, True])
def test_one_sided_values_are_exact_for_cubics(at_end):
    dz = 0.01
    centres = (np.arange(4) + 0.5) * dz  # the four cells next to a meniscus at z = 0 ...
    z = 1.0 - centres[::-1] if at_end else centres  # ... or at z = 1, nearest last
    value, slope = one_sided(_cubic(z), dz, at_end)
    face = 1.0 if at_end else 0.0
    # Exact for cubics: rounding only, of values O(1) with weights O(1) (the slope's / dz).
    assert value == pytest.approx(_cubic(face), abs=1e-14)
    assert slope == pytest.approx(0.02 - face + 5.1 * face**2, abs=1e-11)


@pytest.mark.parametrize("at_end", [False, True])
def test_inner_ghosts_carry_the_second_and_third_derivatives(at_end):
    dz, d2, d3 = 0.01, -2.3, 7.1
    near = np.array([0.31, 0.305])  # the two cells next to the face, nearest first
    first, second = inner_ghosts(near, d2, d3, dz, at_end)
    # offsets -3/2 .. 3/2 about the face, in increasing z
    values = [second, first, near[0], near[1]] if not at_end else [near[1], near[0], first, second]
    dzz = (values[0] - values[1] - values[2] + values[3]) / (2 * dz**2)
    dzzz = (-values[0] + 3 * values[1] - 3 * values[2] + values[3]) / dz**3
    # Rounding of O(0.3) values divided by dz^2 and dz^3: ~1e-12 and ~1e-10.
    assert dzz == pytest.approx(d2, abs=1e-10)
    assert dzzz == pytest.approx(d3, abs=1e-8)


def _t07(cells: int) -> float:
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                         "numerics": {"discretiser": {"name": "finite-volume", "cells": cells},
                                      "rtol": 1e-8, "atol": 1e-8}})
    return bf.run_scene(scene).t_X(0.7)


def test_reference_numbers_and_second_order():
    t = {n: _t07(n) for n in RECORDED}
    for n, value in RECORDED.items():
        # The same system and tolerance: the integrator's error (~2e-7 here: rtol 1e-9 and
        # 1e-10 move t_0.7 by less) and its dependence on round-off stay below 1e-6.
        assert t[n] == pytest.approx(value, abs=1e-6)
    # Second order: errors 5.15e-4 and 1.28e-4 against the continuum, ratio 4.04.
    ratio = (t[50] - CONTINUUM_T07) / (t[100] - CONTINUUM_T07)
    assert 3.6 < ratio < 4.4


def test_the_comparison_with_the_authors_code_skips_without_octave(monkeypatch, capsys, tmp_path):
    """The benchmark needs GNU Octave; without it it says how to get it, runs nothing and
    succeeds (the default suite and CI have no Octave)."""
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "paper_cases.py"
    spec = importlib.util.spec_from_file_location("paper_cases", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module.shutil, "which", lambda name: None)
    assert module.main(["--mirror", str(tmp_path), "--scratch", str(tmp_path / "scratch")]) == 0
    out = capsys.readouterr().out
    assert "octave-cli not found" in out and "apt-get install octave" in out
    assert not (tmp_path / "scratch").exists()  # nothing exported, nothing run
