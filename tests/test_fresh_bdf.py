"""BDF with a fresh Jacobian per step: exact solutions, the Newton test, the reference run."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import BDF
from scipy.optimize import brentq

import bendoframe as bf
from bendoframe.fresh_bdf import NEWTON_TOL, FreshJacobianBDF, solve_newton
from bendoframe.integrate import integrate
from bendoframe.jacobian import GroupedJacobian
from bendoframe.plugin_manager import default_plugins
from bendoframe.runner import build_model

LAMBDA = np.array([-1.0, -1e3, -1e8])  # one slow and two stiff components


def _prothero_robinson(sparse: bool):
    """y' = lambda (y - sin t) + cos t: the exact solution is y = sin t for y(0) = 0."""
    fun = lambda t, y: LAMBDA * (y - np.sin(t)) + np.cos(t)
    jac = (lambda t, y: sp.csc_matrix(np.diag(LAMBDA))) if sparse else (lambda t, y: np.diag(LAMBDA))
    return fun, jac


@pytest.mark.parametrize("sparse", [True, False], ids=["sparse", "dense"])
def test_follows_the_exact_solution_of_a_stiff_problem(sparse):
    fun, jac = _prothero_robinson(sparse)
    solver = FreshJacobianBDF(fun, 0.0, np.zeros(3), 3.0, jac=jac, rtol=1e-6, atol=1e-9)
    while solver.status == "running":
        solver.step()
    assert solver.status == "finished"
    # Local errors of rtol per step accumulate over ~100 steps on the slow component; the
    # stiff ones are slaved to sin t to O(1 / |lambda|): 1e-5 is ten times the rtol.
    np.testing.assert_allclose(solver.y, np.sin(3.0), atol=1e-5)
    # One factorisation per Jacobian, none reused stale (scipy's constructor adds one J at t0).
    assert solver.njev == solver.nlu + 1


def test_agrees_with_scipys_bdf_on_a_smooth_problem():
    fun, jac = _prothero_robinson(True)
    ours = FreshJacobianBDF(fun, 0.0, np.zeros(3), 2.0, jac=jac, rtol=1e-8, atol=1e-11)
    theirs = BDF(fun, 0.0, np.zeros(3), 2.0, jac=jac, rtol=1e-8, atol=1e-11)
    for solver in (ours, theirs):
        while solver.status == "running":
            solver.step()
    np.testing.assert_allclose(ours.y, theirs.y, atol=1e-7)  # both within ~1e-8 of sin 2


def _linear_newton(noise: float, rng):
    """BDF's Newton, y = y_p + c f(y) - psi, for f = -y plus a round-off-like noise of size
    ``noise``, with psi = -c y_p: the predictor y_p solves it, so every correction is noise."""
    fun = lambda t, y: -y + noise * rng.standard_normal(y.size)
    c = 0.5
    refactor = lambda y: (lambda b: b / (1.0 + c))  # exact (I - c J)^-1
    scale = np.full(4, 1e-6)
    y_p = np.full(4, 0.5)
    return solve_newton(fun, 0.0, y_p, c, -c * y_p, refactor, scale, refreshes=0)


def test_newton_accepts_a_noise_floor_below_its_tolerance(rng):
    # Noise of 1e-10 against a tolerance scale of 1e-6: the corrections stall near 1e-4 of
    # the tolerance, which scipy's test (1e-3 at rtol = 1e-6) would still reject when stalled.
    converged, _, y, _ = _linear_newton(1e-10, rng)
    assert converged
    np.testing.assert_allclose(y, 0.5, atol=1e-9)


def test_newton_rejects_a_noise_floor_above_its_tolerance(rng):
    # Corrections of ~10 tolerances are not a converged Newton iteration, noise or not.
    converged, _, _, _ = _linear_newton(1e-6 / NEWTON_TOL, rng)
    assert not converged


def _reference_system(cells: int):
    """The paper's reference case (nu = 5, V = 0.3, x_+(0) = 0.7) on ``cells`` cells."""
    plugins = default_plugins()
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                         "numerics": {"cells": cells}})
    return plugins["discretiser"].create("finite-volume", {}).build(build_model(scene, plugins), cells)


def test_reference_run_matches_scipys_bdf_with_the_complex_step_jacobian():
    """t_0.7 at 40 cells: the new path (fresh analytic J, full Newton) against the old one.

    Both integrate the same semi-discrete system at rtol = 1e-6; each has a temporal error
    of ~2e-5 there (measured by refining rtol), so they agree to 5e-5.
    """
    system = _reference_system(40)
    ours = integrate(system, t_end=10.0, rtol=1e-6, atol=1e-9)
    old = BDF(system.rhs, 0.0, system.y0, 10.0, rtol=1e-6, atol=1e-9,
              jac=GroupedJacobian(system.rhs, system.jac_sparsity, complex_step=True))
    while old.status == "running" and old.y[-1] < 1.0:
        old.step()
    dense = old.dense_output()
    t_old = brentq(lambda s: dense(s)[-1] - 1.0, old.t_old, old.t)
    assert ours.status == bf.Status.REACHED_END
    assert ours.t[-1] == pytest.approx(t_old, rel=5e-5)
    # Conservative boundary fluxes: the volume is a linear invariant of the scheme, kept by
    # BDF up to the round-off of the Newton solves (cond(I - cJ) ~ 1e10 at 40 cells).
    assert abs(ours.volume[-1] / ours.volume[0] - 1.0) < 1e-10
