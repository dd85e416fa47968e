"""The NDF integrator on ODEs (bendoframe.solver.ode_form): exact solutions, invariants, failure.

An ODE dy/dt = f is the balance form with Phi = y, G = 0, F = f, advanced by the same
formulas, Newton rules and step-size control as the balance-form DAEs (tests/solver/test_dae_bdf.py).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.linalg import expm

from bendoframe.solver.ode_form import OdeBDF

LAMBDA = np.array([-1.0, -1e3, -1e8])  # one slow and two stiff components


def _prothero_robinson(sparse: bool):
    """y' = lambda (y - sin t) + cos t: the exact solution is y = sin t for y(0) = 0."""
    fun = lambda t, y: LAMBDA * (y - np.sin(t)) + np.cos(t)
    jac = (lambda t, y: sp.csc_matrix(np.diag(LAMBDA))) if sparse else (lambda t, y: np.diag(LAMBDA))
    return fun, jac


def _run(solver: OdeBDF) -> OdeBDF:
    while solver.status == "running":
        assert solver.step() is None
    return solver


@pytest.mark.parametrize("sparse", [True, False], ids=["sparse", "dense"])
def test_global_error_follows_the_tolerance_on_a_stiff_problem(sparse):
    """The error at t = 3 is within 30 rtol at each tolerance (local errors of rtol per step
    accumulate over the run; the stiff components are slaved to sin t to 1/|lambda|), and
    it falls with the tolerance: three decades of rtol buy at least two of error."""
    fun, jac = _prothero_robinson(sparse)
    errors = []
    for rtol in (1e-5, 1e-8):
        solver = _run(OdeBDF(fun, jac, 0.0, np.zeros(3), 3.0, rtol=rtol, atol=rtol))
        errors.append(np.max(np.abs(solver.y - np.sin(3.0))))
        assert errors[-1] < 30 * rtol
    assert errors[1] < 1e-2 * errors[0]


def test_a_linear_problem_needs_one_jacobian():
    """J is constant, so Newton with the first J converges every step: one evaluation, and an
    LU only when the step changes."""
    fun, jac = _prothero_robinson(True)
    solver = _run(OdeBDF(fun, jac, 0.0, np.zeros(3), 3.0, rtol=1e-6, atol=1e-6))
    counts = solver.counts()
    assert counts["jacobian_evaluations"] == 1
    assert counts["newton_failures"] == 0
    assert counts["lu_decompositions"] <= sum(counts[f"steps_at_order_{k}"] for k in range(1, 6))
    assert counts["steps_at_order_5"] + counts["steps_at_order_4"] > 0  # high orders are used


def _exchange(n: int):
    """A chain of n tanks with exchange rates k_i between neighbours: y' = K y, the columns of
    K sum to zero, so sum(y) is a linear invariant; stiff (rates 1 .. 1e3)."""
    rates = np.logspace(0, 3, n - 1)
    K = np.zeros((n, n))
    for i, k in enumerate(rates):
        K[i, i] -= k
        K[i + 1, i] += k
        K[i, i + 1] += k
        K[i + 1, i + 1] -= k
    return (lambda t, y: K @ y), (lambda t, y: sp.csc_matrix(K)), K


def test_a_linear_invariant_is_kept_to_round_off():
    """NDF formulas are linear in the differences and the Newton matrix I - cK keeps column
    sums, so sum(y) changes only by the round-off of the LU solves, eps cond(I - cK) per
    step (cond <= 1e3 c here): below 1e-12 of the total over the ~100 steps."""
    fun, jac, K = _exchange(12)
    y0 = np.linspace(1.0, 2.0, 12)
    solver = _run(OdeBDF(fun, jac, 0.0, y0, 5.0, rtol=1e-6, atol=1e-9))
    assert abs(solver.y.sum() - y0.sum()) < 1e-12 * y0.sum()
    # and the state is the exact solution exp(5 K) y0 to 30 rtol (the accumulated local errors)
    np.testing.assert_allclose(solver.y, expm(5.0 * K) @ y0, rtol=0.0, atol=30 * 1e-6 * y0.max())


def test_dense_output_interpolates_within_the_last_step():
    """The interpolant's error in the last step is of the order of the local tolerance."""
    fun, jac = _prothero_robinson(False)
    solver = _run(OdeBDF(fun, jac, 0.0, np.zeros(3), 1.0, rtol=1e-8, atol=1e-8))
    dense = solver.dense_output()
    t = 1.0 - 0.5 * dense.h
    np.testing.assert_allclose(dense(t), np.sin(t), atol=1e-6)
    np.testing.assert_allclose(dense(1.0), solver.y, atol=1e-14)


def test_a_blow_up_ends_with_a_reason_not_a_hang():
    """y' = y^2, y(0) = 1 blows up at t = 1: the step size collapses and ``step`` says so."""
    solver = OdeBDF(lambda t, y: y * y, lambda t, y: np.diag(2.0 * y), 0.0, np.ones(1), 2.0,
                    rtol=1e-6, atol=1e-6)
    message = None
    for _ in range(100_000):
        message = solver.step()
        if message is not None:
            break
    assert solver.status == "failed" and "step size" in message
    assert solver.t == pytest.approx(1.0, abs=1e-3)
