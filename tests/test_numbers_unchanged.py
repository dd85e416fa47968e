"""The redesign moved code, it did not change numbers: runs against values recorded before it.

The values in data/pre_redesign.json were computed by main at 24bbc7c (before the core moved
into layers) from the scenes stored beside them: the reference run in both schemes, a taper,
clamped/clamped, hysteresis, evaporation and point-force.

The balance-form runs (spectral-pressure: reference, hysteresis, evaporation) are advanced by
the same integrator as then and must agree to 1e-10 (hysteresis, restarted at each switch
its events locate, to its rtol: ``RESTARTED``). The ODE systems (finite-volume: reference,
taper, clamped/clamped; point-force) are now advanced by the NDF integrator of
bendoframe.solver.ode_form instead of scipy's BDF, a different integrator: they are checked
against independent values at the accuracy of their setting instead (see ``CHECKS``).
"""

import json
from pathlib import Path

import pytest

import bendoframe as bf

RECORDED = json.loads((Path(__file__).parent / "data" / "pre_redesign.json").read_text())["cases"]
#: Moving code changes no floating-point operation: only round-off in the order of summation
#: could differ, far below this.
RELATIVE = 1e-10
#: Events are now located by bendoframe.toolkit.roots instead of scipy's brentq: the same
#: roots to ~1e-16, but a pinning drop restarts the integrator at each located switch, and a
#: restart from a time 1e-16 away takes other steps, within the scene's tolerance (the pinned
#: front's time moved by 1.8e-9 relative, its position by 1e-16). Such runs are compared at
#: their rtol.
RESTARTED = {"hysteresis": 1e-6}
#: The continuum t_0.7 of the reference case (spectral-pressure N = 12, 16 at rtol 1e-10,
#: confirmed by extrapolated finite-volume values; docs/accuracy.md).
CONTINUUM_T07 = 0.9720733
#: The finite-volume scheme's second-order error constant on the reference: t_0.7(n) ~
#: continuum + 1.3 / n^2 (docs/performance.md, docs/accuracy.md).
FV_ERROR_CONSTANT = 1.3
ODE_CASES = ("reference_fv", "taper", "clamped_clamped", "point_force")


@pytest.mark.parametrize("name", sorted(set(RECORDED) - set(ODE_CASES)))
def test_same_numbers_as_before_the_redesign(name):
    before = RECORDED[name]
    summary = bf.run_scene(bf.validate(before["scene"])).summary()
    assert summary["status"] == before["status"]
    relative = RESTARTED.get(name, RELATIVE)
    for key in ("t", "t_07", "x_minus", "x_plus"):
        if before[key] is None:
            assert summary[key] is None, key
        else:
            assert summary[key] == pytest.approx(before[key], rel=relative, abs=0.0), key
    # The drift is round-off (1e-16 .. 1e-10) or an evaporation budget (0.03): compared
    # absolutely, at the same level.
    assert summary["volume_drift"] == pytest.approx(before["volume_drift"], rel=0.0, abs=RELATIVE)


def _summary(name):
    before = RECORDED[name]
    summary = bf.run_scene(bf.validate(before["scene"])).summary()
    assert summary["status"] == before["status"]
    return before, summary


def test_finite_volume_reference_has_its_discretisation_error():
    """40 cells at rtol 1e-6: t_0.7 is the continuum value plus the scheme's second-order
    error 1.3 / 40^2 = 8.1e-4; what remains (an n^-3 term, ~2e-5, and the temporal error,
    20-40 rtol) is below 1e-4. The conservative fluxes keep the volume to round-off."""
    _, summary = _summary("reference_fv")
    expected = CONTINUUM_T07 + FV_ERROR_CONSTANT / 40**2
    assert summary["t_07"] == pytest.approx(expected, abs=1e-4)
    assert abs(summary["volume_drift"]) < 1e-10


@pytest.mark.parametrize("name", ["taper", "clamped_clamped", "point_force"])
def test_ode_runs_agree_with_the_old_integrator_to_its_tolerance(name):
    """The same semi-discrete system by two integrators, each with a global error of 20-40
    rtol (rtol 1e-6 for the taper and clamped/clamped, 1e-8 for point-force): agreement to
    100 rtol. The equilibrium's positions are converged states, compared the same way; the
    time at which the equilibrium observer fires depends on the step sequence and is not
    compared."""
    before, summary = _summary(name)
    rtol = before["scene"]["numerics"]["rtol"]
    keys = ("x_minus", "x_plus") if before["status"] == "equilibrium" else ("t", "t_07", "x_minus", "x_plus")
    for key in keys:
        if before[key] is None:
            assert summary[key] is None, key
        else:
            assert summary[key] == pytest.approx(before[key], rel=100 * rtol), key
    assert abs(summary["volume_drift"]) < 1e-10  # a linear invariant, kept to round-off
