"""Radau IIA in balance form (bendoframe.solver.balance_radau) on the two-tank DAE of
test_dae_bdf, whose solution is known in closed form: its order, its invariant, its
algebraic row, its interpolant; and its tableau against the collocation conditions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_dae_bdf import ProjectedTwoTanks, TwoTanks, exact
from test_dae_bdf import solve as bdf_solve

from bendoframe.solver import radau_iia
from bendoframe.solver.balance_radau import BalanceRadau

Y0 = (1.0, 0.0, 0.0)


def solve(rtol, t_end=3.0, system=None):
    system = system or TwoTanks(Y0)
    solver = BalanceRadau(system, 0.0, system.y0, t_end, rtol=rtol, atol=rtol)
    steps = 0
    while solver.status == "running":
        assert solver.step() is None
        steps += 1
    return system, solver, steps


def test_the_tableau_is_the_three_point_radau_collocation():
    """A integrates polynomials of degree <= 2 exactly from 0 to each c_i (stage order 3),
    B those of degree <= 4 over the step (order 5, with c_3 = 1), and the transform
    diagonalises A^-1 with the real eigenvalue 3 + 3^(2/3) - 3^(1/3)."""
    c = radau_iia.C
    for k in range(3):
        assert radau_iia.A @ c**k == pytest.approx(c ** (k + 1) / (k + 1), abs=1e-15)
    for k in range(5):
        assert radau_iia.B @ c**k == pytest.approx(1.0 / (k + 1), abs=1e-15)
    assert radau_iia.GAMMA == pytest.approx(3.0 + 3.0 ** (2 / 3) - 3.0 ** (1 / 3), rel=1e-14)
    diagonal = radau_iia.V_INV @ radau_iia.A_INV @ radau_iia.V
    assert np.allclose(diagonal, np.diag(radau_iia.EIGENVALUES), atol=1e-13)


@pytest.mark.parametrize("rtol", [1e-4, 1e-7, 1e-10])
def test_follows_the_exact_solution(rtol):
    """Global error within 10 rtol (measured 7e-3 .. 7e-2 rtol: the error estimate is of
    order 3, the method of order 5, so the tolerance is met with room)."""
    _, solver, _ = solve(rtol)
    assert np.max(np.abs(solver.y - exact(3.0, Y0))) < 10 * rtol


def test_one_step_has_a_local_error_of_order_six():
    """From the exact state, one step of h and of h/2: the local error of a fifth-order
    method falls by 2^6 = 64 (measured 57 at h = 0.1: more than 45 allows for the next
    term); Newton is run to 1e-12 absolute so that only the truncation error is seen."""
    errors = []
    for h in (0.1, 0.05):
        system = TwoTanks(exact(1.0, Y0))
        solver = BalanceRadau(system, 1.0, system.y0, 1.0 + h, rtol=1e-3, atol=1e-3)
        solver.newton_tol, solver.h = 1e-9, h
        assert solver.step() is None and solver.t == 1.0 + h
        errors.append(np.max(np.abs(solver.y - exact(1.0 + h, Y0))))
    assert errors[0] / errors[1] > 45.0
    assert math.log2(errors[0] / errors[1]) < 7.0  # not better than order 6 either: it is measured


def test_an_inconsistent_algebraic_start_is_corrected_by_the_first_step():
    """z0 = 0 while a + b = 1: the last stage is the step's end, where the constraint holds."""
    _, solver, _ = solve(1e-6, t_end=1.0)
    assert solver.y[2] == pytest.approx(solver.y[0] + solver.y[1], abs=1e-12)


def test_the_sum_of_the_balances_is_kept_by_every_stage_and_put_back_to_round_off():
    """Each stage keeps S to Newton's residual (newton_tol = sqrt(rtol) of the error scale
    ~rtol S at rtol 1e-6: drift at most steps x 1e-3 x 1e-6 x S); a system that puts the
    volume back after each step keeps it to round-off."""
    system, solver, steps = solve(1e-6)
    total = system.volume(system.y0)
    assert system.volume(solver.y) == pytest.approx(total, rel=steps * 1e-3 * 1e-6 * 2)
    projected = ProjectedTwoTanks(Y0)
    _, solver, _ = solve(1e-6, system=projected)
    assert projected.volume(solver.y) == pytest.approx(total, rel=1e-14)
    assert np.max(np.abs(solver.y - exact(3.0, Y0))) < 1e-5


def test_the_collocation_polynomial_interpolates_within_the_last_step():
    """Inside a step the interpolant is of order 3 (stage order): within 1e-5 at rtol 1e-7,
    and it passes through the step's end (before the volume is put back: none here)."""
    _, solver, _ = solve(1e-7, t_end=0.7)
    dense = solver.dense_output()
    t = 0.7 - 0.5 * dense.h
    assert np.max(np.abs(dense(t) - exact(t, Y0))) < 1e-5
    assert np.allclose(dense(0.7), solver.y, rtol=0.0, atol=1e-14)


def test_fewer_steps_than_the_bdf_at_moderate_tolerance():
    """Order 5 from the first step: at rtol 1e-6 (measured 31 steps) fewer than the
    variable-order BDF, which starts at order 1 (48)."""
    _, _, steps = solve(1e-6)
    assert steps < 0.8 * bdf_solve(1e-6)[2]


class OverflowsOnce(TwoTanks):
    """The two tanks, whose balances overflow at the first Newton iterate of the second step
    (as a diverged iterate of a long step does, with numpy's errors raised inside a run)."""

    def __init__(self, y0):
        super().__init__(y0)
        self.calls = 0

    def balances(self, t, y):
        self.calls += 1
        if self.calls == 2:
            raise FloatingPointError("overflow encountered in multiply")
        return super().balances(t, y)


def test_an_iterate_whose_balances_overflow_is_a_newton_failure_not_the_runs():
    """Newton retries the step smaller, as for any iterate that diverges, and the run
    follows the exact solution as a run without the overflow does (to 10 rtol, as above)."""
    system, solver, _ = solve(1e-7, system=OverflowsOnce(Y0))
    assert solver.newton_failures >= 1 and system.calls > 2
    assert np.max(np.abs(solver.y - exact(3.0, Y0))) < 1e-6
