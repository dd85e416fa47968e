"""The balance-form BDF (bendoframe.solver.balance_bdf) on a DAE with a closed-form solution.

Two tanks exchange mass, d(e^a)/dt = -(e^a - e^b), d(e^b)/dt = e^a - e^b, and an algebraic
unknown follows them, 0 = z - (a + b). The masses are nonlinear in the unknowns, their sum
S is conserved, and u = e^a - e^b decays as u0 exp(-2 t).
"""

from __future__ import annotations

import numpy as np
import pytest

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.solver.balance_bdf import BalanceBDF


class TwoTanks(BalanceSystem):
    algebraic = np.array([False, False, True])
    measured = ()

    def __init__(self, y0):
        self._y0 = np.asarray(y0, dtype=float)

    @property
    def y0(self):
        return self._y0

    def balance(self, t, y):
        a, b, z = y
        flow = np.exp(a) - np.exp(b)
        return np.array([np.exp(a), np.exp(b), 0.0]), np.zeros((3, 3)), np.array([-flow, flow, z - a - b])

    def balance_jacobian(self, t, y):
        a, b, _ = y
        phi_y = np.diag([np.exp(a), np.exp(b), 0.0])
        force_y = np.array([[-np.exp(a), np.exp(b), 0.0], [np.exp(a), -np.exp(b), 0.0], [-1.0, -1.0, 1.0]])
        return phi_y, force_y

    def menisci(self, y):
        return 0.0, 1.0

    def meniscus_speeds(self, t, y):
        return 0.0, 0.0

    def volume(self, y):
        return float(np.exp(y[0]) + np.exp(y[1]))

    def profile(self, y, x):
        return np.ones_like(x)

    def min_gap(self, y):
        return 1.0, 0.0


def exact(t, y0):
    total, u = np.exp(y0[0]) + np.exp(y0[1]), (np.exp(y0[0]) - np.exp(y0[1])) * np.exp(-2.0 * t)
    a, b = np.log((total + u) / 2.0), np.log((total - u) / 2.0)
    return np.array([a, b, a + b])


def solve(rtol, t_end=3.0, y0=(1.0, 0.0, 0.0)):
    system = TwoTanks(y0)
    solver = BalanceBDF(system, 0.0, system.y0, t_end, rtol=rtol, atol=rtol)
    steps = 0
    while solver.status == "running":
        assert solver.step() is None
        steps += 1
    return system, solver, steps


@pytest.mark.parametrize("rtol", [1e-4, 1e-7])
def test_follows_the_exact_solution(rtol):
    """Global error within 50 rtol (a BDF code's error is the local tolerance times the
    accumulation over the run, here ~30 steps at rtol 1e-4 and ~150 at 1e-7)."""
    _, solver, _ = solve(rtol)
    assert np.max(np.abs(solver.y - exact(3.0, (1.0, 0.0, 0.0)))) < 50 * rtol


def test_an_inconsistent_algebraic_start_is_corrected_by_the_first_step():
    """z0 = 0 while a + b = 1: the first backward-Euler step puts z on the constraint."""
    _, solver, _ = solve(1e-6, t_end=1.0)
    assert solver.y[2] == pytest.approx(solver.y[0] + solver.y[1], abs=1e-12)


class ProjectedTwoTanks(TwoTanks):
    volume_coordinate = 1  # the integrator moves b to put S back


def test_the_sum_of_the_balances_is_kept_to_the_newton_tolerance_or_to_round_off():
    """The formulas are linear in the masses, so S changes only through Newton's residual,
    below ``newton_tol`` (3 % here) of the error scale (~rtol S) in each step: drift at most
    steps x newton_tol x rtol (measured 2.2e-7 over 52 steps, the bound 1.6e-6); a system
    that puts the volume back after each step keeps it to round-off."""
    system, solver, steps = solve(1e-6)
    drift_bound = steps * solver.newton_tol * 1e-6
    assert solver.E[0][:2].sum() == pytest.approx(system.volume(system.y0), rel=drift_bound)
    projected = ProjectedTwoTanks((1.0, 0.0, 0.0))
    solver = BalanceBDF(projected, 0.0, projected.y0, 3.0, rtol=1e-6, atol=1e-6)
    while solver.status == "running":
        solver.step()
    assert projected.volume(solver.y) == pytest.approx(projected.volume(projected.y0), rel=1e-14)
    assert np.max(np.abs(solver.y - exact(3.0, (1.0, 0.0, 0.0)))) < 50e-6


def test_dense_output_interpolates_within_the_last_step():
    _, solver, _ = solve(1e-7, t_end=0.7)
    dense = solver.dense_output()
    t = 0.7 - 0.5 * dense.h
    assert np.max(np.abs(dense(t) - exact(t, (1.0, 0.0, 0.0)))) < 1e-5
    assert np.allclose(dense(0.7), solver.y, rtol=0.0, atol=1e-14)


def test_higher_orders_are_used_when_accuracy_is_asked_for():
    """Fewer steps at tight tolerance than order 1 would need: order rises to 3 or more."""
    _, solver, steps = solve(1e-8)
    assert solver.order >= 3 and steps < 400


def test_an_iterate_whose_balances_overflow_is_a_newton_failure_not_the_runs():
    """An overflow at one Newton iterate (numpy's errors are raised inside a run) retries the
    step smaller, as any diverging iterate does; the run still follows the exact solution
    (to the 50 rtol the test above allows)."""

    class OverflowsOnce(TwoTanks):
        calls = 0

        def balance(self, t, y):
            OverflowsOnce.calls += 1
            if OverflowsOnce.calls == 3:
                raise FloatingPointError("overflow encountered in multiply")
            return super().balance(t, y)

    y0 = (1.0, 0.0, 0.0)
    system = OverflowsOnce(y0)
    solver = BalanceBDF(system, 0.0, system.y0, 3.0, rtol=1e-7, atol=1e-7)
    while solver.status == "running":
        assert solver.step() is None
    assert solver.newton_failures >= 1
    assert np.max(np.abs(solver.y - exact(3.0, y0))) < 50 * 1e-7
