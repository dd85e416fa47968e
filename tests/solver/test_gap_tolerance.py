"""The integrator's tolerances where a front closes the gap (bendoframe.solver.gap_tolerance),
and the integrators taking new tolerances mid-run (Stepper.retune)."""

from __future__ import annotations

import numpy as np
import pytest
from test_dae_bdf import TwoTanks, exact

from bendoframe.solver.balance_bdf import BalanceBDF
from bendoframe.solver.balance_radau import BalanceRadau
from bendoframe.solver.gap_tolerance import FLOOR, GapTolerance, gap_factor
from bendoframe.solver.steppers import NDFStepper

Y0 = (1.0, 0.0, 0.0)


@pytest.mark.parametrize(("gap", "factor"), [(1.0, 1.0), (0.5, 1.0), (0.25, 1.0 / 3.0), (0.01, 0.01 / 0.99),
                                             (1e-3, 1e-3 / (1 - 1e-3)), (1e-5, FLOOR)])
def test_the_factor_is_the_gap_over_the_deflection_that_closes_it(gap, factor):
    """g / (1 - g) below a half-gap of one half (the front's masses are g times the mean, the
    deflection 1 - g), never below FLOOR."""
    assert gap_factor(gap) == pytest.approx(factor, rel=1e-15)


@pytest.mark.parametrize("integrator", [BalanceRadau, BalanceBDF])
def test_a_retuned_integrator_steps_as_one_started_at_its_tolerances(integrator):
    """Tolerances set mid-run are those a fresh integrator would have (its Newton tolerance
    with them), and the steps follow: tightened a hundredfold, the rest of the run takes more
    steps and ends closer to the exact solution than at the loose tolerance throughout."""
    def run(retune_at):
        system = TwoTanks(Y0)
        solver = integrator(system, 0.0, system.y0, 3.0, rtol=1e-4, atol=1e-4)
        steps = 0
        while solver.status == "running":
            if retune_at is not None and solver.t >= retune_at and solver.rtol == 1e-4:
                solver.retune(1e-6, 1e-6)
                fresh = integrator(system, solver.t, solver.y, 3.0, rtol=1e-6, atol=1e-6)
                assert (solver.rtol, solver.atol, solver.newton_tol) == (fresh.rtol, fresh.atol, fresh.newton_tol)
            assert solver.step() is None
            steps += 1
        return steps, float(np.max(np.abs(solver.y[:2] - exact(solver.t, Y0)[:2])))

    loose_steps, loose_error = run(None)
    tight_steps, tight_error = run(1.0)
    assert tight_steps > loose_steps and tight_error < loose_error


def test_the_stepper_follows_the_gap_of_its_state():
    """GapTolerance sets rtol and atol times the factor of the system's narrowest gap."""
    class Narrow(TwoTanks):
        def min_gap(self, y):
            return 0.01, 1.0

    system = Narrow(Y0)
    stepper = NDFStepper(BalanceRadau(system, 0.0, system.y0, 3.0, rtol=1e-5, atol=1e-8))
    GapTolerance(1e-5, 1e-8).follow(stepper, system)
    assert stepper.solver.rtol == pytest.approx(1e-5 * gap_factor(0.01), rel=1e-15)
    assert stepper.solver.atol == pytest.approx(1e-8 * gap_factor(0.01), rel=1e-15)


def test_scipy_radau_is_retuned_as_it_would_start():
    """The ODE-form Radau (scipy's) reads rtol, atol and newton_tol at every step: retuned,
    they are a fresh solver's."""
    from scipy.integrate import Radau

    from bendoframe.solver.steppers import ScipyStepper

    def decay(t, y):
        return -y

    stepper = ScipyStepper(Radau(decay, 0.0, np.ones(2), 1.0, rtol=1e-4, atol=1e-4), None)
    stepper.step()
    stepper.retune(1e-7, 1e-9)
    fresh = Radau(decay, stepper.t, stepper.y, 1.0, rtol=1e-7, atol=1e-9)
    s = stepper.solver
    assert (s.rtol, s.atol, s.newton_tol) == (fresh.rtol, fresh.atol, fresh.newton_tol)
    while not stepper.finished:
        assert stepper.step() is None
    assert stepper.y == pytest.approx(np.exp(-1.0), rel=1e-6)
