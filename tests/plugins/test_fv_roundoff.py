"""The finite-volume right-hand side evaluated to the round-off of its cells.

The meniscus speeds are fifth differences of the cells, multiplied by ~1e14 at the paper's
100 cells and V_hat = 0.2, so every unit in the last place lost in evaluating them is seen:
a weighted six-point sum whose weights do not annihilate a constant exactly, and a ghost
closure solved from two nearly parallel conditions, once set the finite-volume answers
(t_0.7 off by 3.5e-3 at nu = -1, V_hat = 0.2) and step counts (18 times more steps).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from bendoframe_plugins.finite_volume.differences import (
    fifth_difference,
    ghost_for_fifth_difference,
)
from bendoframe_plugins.finite_volume.transport import separated
from hypothesis import given, settings
from hypothesis import strategies as st

from bendoframe.host.manager import default_plugins
from bendoframe.solver.ode_form import OdeBDF
from bendoframe.testing.runs import reference_model
from bendoframe.toolkit.fd_weights import fd_weights

CELLS = 100  # the paper's
#: The variants that keep the evaluation to the cells' round-off (docs/stability.md).
VARIANT = {"fifth_differences": "successive", "meniscus_closure": "centred"}


def _smooth_deflection(rng, size: int) -> np.ndarray:
    """A mapped deflection like a run's near the x_- meniscus at nu = -1, V_hat = 0.2 (t = 2):
    a level of 2.4e-3 rising by 1.4e-5 a cell, whose fifth difference is ~1e-13 of it."""
    j = np.arange(size, dtype=float)
    return 2.4e-3 + 1.4e-5 * j + 1e-9 * j**2 + rng.uniform(1.0, 3.0) * 2.5e-18 * j**5


def test_fifth_difference_is_the_stencil_and_exact_for_the_values_it_is_given(rng):
    D = _smooth_deflection(rng, 40)
    dz = 1.0 / CELLS
    w = [-1, 5, -10, 10, -5, 1]
    assert np.allclose(fd_weights(np.arange(-2.5, 3.0), 5), w, rtol=0, atol=1e-14)  # the same stencil
    exact = np.array([float(sum(Fraction(w[k]) * Fraction(float(D[f + k])) for k in range(6)) / Fraction(dz) ** 5)
                      for f in range(D.size - 5)])
    scale = np.max(np.abs(exact))
    # Successive differences of neighbours are exact (Sterbenz), then one division: a few
    # ulps of the result. The weighted sum of the same values is off by ~1e-2 of it.
    assert np.max(np.abs(fifth_difference(D, dz) - exact)) < 1e-14 * scale
    weighted = np.convolve(D, (fd_weights(np.arange(-2.5, 3.0), 5) / dz**5)[::-1], mode="valid")
    assert np.max(np.abs(weighted - exact)) > 1e-4 * scale  # what the difference form avoids


def test_separated_conditions_are_the_same_equations_with_one_third_derivative(rng):
    R = rng.normal(size=(2, 4)) + 1j * np.array([[0, 0, 0, 1e-30], [0, 0, 0, 0]])
    r = rng.normal(size=2) + 0j
    Rs, rs = separated(R, r)
    assert (Rs[:, 3] != 0).sum() == 1  # one row holds w'''
    # Equivalent: every c with R c = r satisfies the separated rows (a 2-dim family).
    c0 = np.linalg.lstsq(R.real, r.real, rcond=None)[0]
    null = np.linalg.svd(R.real)[2][2:]
    for c in (c0, c0 + null[0], c0 - 3.0 * null[1]):
        # Rows of unit length and O(1) entries: a few ulps.
        np.testing.assert_allclose(Rs.real @ c, rs.real, rtol=0, atol=1e-12)
    assert np.any(Rs.imag != 0)  # a complex step passes through


def test_meniscus_speeds_carry_only_the_noise_of_the_cells(rng):
    """One ulp of the cells moves dx_-/dt and dx_+/dt by J_row * ulp, a linear response that no
    evaluation can avoid; the evaluation's own rounding adds little to it."""
    model = reference_model(bendability=-1.0, volume=0.2)
    system = default_plugins()["discretiser"].create("finite-volume", {"cells": CELLS, **VARIANT}).build(model)
    n = CELLS
    # A state of a run (the paper's tolerance, t = 1: the walls bent, the drop moving).
    solver = OdeBDF(system.rhs, system.jacobian, 0.0, system.y0, 1.0, rtol=1e-8, atol=1e-8,
                    invariant=system.volume_weights, conserves=True)
    while solver.status == "running":
        assert solver.step() is None
    y = solver.y
    J = system.jacobian(1.0, y).toarray()
    ulp = np.spacing(y[:n])
    base = system.rhs(1.0, y)[n:]
    spread = np.std([system.rhs(1.0, y + np.concatenate([rng.choice([-1.0, 1.0], n) * ulp, [0.0, 0.0]]))[n:] - base
                     for _ in range(40)], axis=0)
    linear = np.sqrt(np.sum((J[n:, :n] * ulp) ** 2, axis=1))
    # 40 samples estimate a standard deviation to ~15 %; the closure solved from the
    # unseparated conditions made the spread at x_- 9 times the linear response.
    assert np.all(spread < 1.5 * linear), (spread, linear)


@settings(max_examples=200, deadline=None)
@given(level=st.floats(1e-4, 1.0), slope=st.floats(-1e-2, 1e-2), target=st.floats(-1e-3, 1e-3),
       at_end=st.booleans())
def test_a_pinned_ghost_gives_its_fifth_difference_to_an_ulp_of_itself(level, slope, target, at_end):
    # The ghost is one float: its own rounding moves the fifth difference by up to half an
    # ulp of it / dz^5; the differences undone on the way are smaller than the values and
    # round below that (1 % allowed for them); the weighted sum added ~10 ulps of the cells.
    dz = 1.0 / CELLS
    known = level * (1.0 + slope * np.arange(5.0) + 1e-7 * np.arange(5.0) ** 2)  # smooth, as a deflection
    ghost = ghost_for_fifth_difference(known, target, dz, at_end)
    D = np.append(known, ghost) if at_end else np.insert(known, 0, ghost)
    assert abs(fifth_difference(D, dz)[0] - target) <= 0.5 * np.spacing(abs(ghost)) / dz**5 * 1.01
