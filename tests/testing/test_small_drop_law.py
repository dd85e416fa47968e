"""The small-drop law the support checks rest on, dx/dt = (|nu| V_hat / 6) d/ds G(s, s), checked.

It generalises the supplement's eq. S43 from the clamped/free strip to any passive elastic
support (:mod:`bendoframe.testing.compliance` derives it): first against its own two steps
(the point-force deflection h - 1 = -nu V_hat G(x; s) and the kinematic law dx/dt =
-(sign nu) h_x / 3) on supports of every kind, then against the supplement's closed forms, then
against the full model on a support the paper never ran.
"""

from __future__ import annotations

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

from bendoframe import testing
from bendoframe.host.manager import default_plugins, load_plugins
from bendoframe.interfaces import (
    DEFLECTION,
    MOMENT,
    SHEAR,
    SLOPE,
    BeamSupport,
    EndConditions,
    SupportConditions,
)
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings

#: Pinned at x = 0, clamped at x = 1: the test tree's support (tests/support_plugins/pinned_free.py).
PinnedClamped = load_plugins((str(SUPPORT_PLUGINS / "pinned_free.py"),))["support"].get("pinned-clamped")
S = np.linspace(0.1, 0.9, 9)
NU, VOLUME = 5.0, 0.1


class PinnedPinned(BeamSupport):
    """w = w_xx = 0 at both ends."""

    name = "pinned-pinned"

    def conditions(self) -> SupportConditions:
        pin = EndConditions(np.array([DEFLECTION, MOMENT]))
        return SupportConditions(at_0=pin, at_1=pin)


class Sprung(BeamSupport):
    """Clamped at x = 0; springs K_t = 3, K_r = 1 at x = 1."""

    name = "sprung"

    def conditions(self) -> SupportConditions:
        springs = EndConditions(np.array([MOMENT + 1.0 * SLOPE, SHEAR - 3.0 * DEFLECTION]))
        return SupportConditions(at_0=EndConditions(np.array([DEFLECTION, SLOPE])), at_1=springs)


def supports() -> list[BeamSupport]:
    plugins = default_plugins()["support"]
    return [plugins.create("clamped-free"), plugins.create("clamped-clamped"), PinnedPinned(),
            PinnedClamped(), Sprung()]


@pytest.mark.parametrize("support", supports(), ids=lambda s: s.name)
@pytest.mark.parametrize("nu", [NU, -NU])
def test_the_law_is_the_slope_of_the_point_force_deflection(support: BeamSupport, nu: float) -> None:
    """-(sign nu) h_x(s) / 3 with h - 1 = -nu V_hat G(x; s) is (|nu| V_hat / 6) d/ds G(s, s):
    the symmetry of G turns the slope at the load into half the derivative along the diagonal."""
    conditions = support.conditions()
    dx = 1e-6
    slope = np.array([
        (testing.point_load_deflection(conditions, s, np.array([s + dx]))[0]
         - testing.point_load_deflection(conditions, s, np.array([s - dx]))[0]) / (2 * dx)
        for s in S
    ])
    h_x = -nu * VOLUME * slope
    direct = -np.sign(nu) * h_x / 3.0
    law = testing.small_drop_speed(conditions, S, nu, VOLUME)
    # two central differences of smooth cubics: ~1e-10 each, against speeds of 1e-4..1e-1
    assert np.allclose(law, direct, rtol=0.0, atol=1e-9)


def test_the_clamped_free_law_is_the_supplements_eq_s43() -> None:
    """G(s, s) = s^3 / 3, so dx_+/dt = |nu| V_hat s^2 / 6."""
    clamped_free = default_plugins()["support"].create("clamped-free").conditions()
    assert np.allclose(testing.self_compliance(clamped_free, S), S**3 / 3, rtol=0.0, atol=1e-14)
    assert np.allclose(testing.small_drop_speed(clamped_free, S, -NU, VOLUME),
                       NU * VOLUME * S**2 / 6, rtol=0.0, atol=1e-10)


def test_the_clamped_clamped_law_settles_at_the_centre_with_the_supplements_time() -> None:
    """G(s, s) = s^3 (1 - s)^3 / 3: the drift vanishes at s = 1/2 with slope -|nu| V_hat / 48,
    the decay time 48 / (|nu| V_hat) of the supplement's doubly clamped state."""
    clamped = default_plugins()["support"].create("clamped-clamped").conditions()
    assert np.allclose(testing.self_compliance(clamped, S), S**3 * (1 - S) ** 3 / 3, atol=1e-14)
    ds = 1e-3
    speeds = testing.small_drop_speed(clamped, np.array([0.5 - ds, 0.5, 0.5 + ds]), NU, VOLUME)
    assert abs(speeds[1]) < 1e-10
    decay = -(speeds[2] - speeds[0]) / (2 * ds)  # exact for the cubic term: O(ds^2) from the rest
    assert decay == pytest.approx(NU * VOLUME / 48, rel=1e-5)


def test_the_full_model_follows_the_law_on_a_pinned_clamped_strip() -> None:
    """A small drop (V_hat = 0.1) on a strip pinned at x = 0 and clamped at x = 1, a support the
    paper never ran, takes the time the law predicts, the integral of ds / (dx/dt), to move its
    centre from s = 0.2 to 0.3 toward the maximum of G(s, s).

    The law is the leading order in V_hat; measured, the spectral-pressure scheme (degree 8,
    Radau at rtol 1e-8) differs from it by 0.06 % at V_hat = 0.1 and by 0.17 % at 0.05, so 1 %
    is a few times the measured O(V_hat) difference.
    """
    conditions = PinnedClamped().conditions()
    start, stop = 0.2, 0.3
    s = np.linspace(start, stop, 201)
    # trapezoid rule on 201 points of a smooth integrand: ~1e-6 relative
    predicted = float(np.trapezoid(1.0 / testing.small_drop_speed(conditions, s, NU, VOLUME), s))
    model = testing.reference_model(support=PinnedClamped(), volume=VOLUME, x_plus0=start + VOLUME / 2)
    scheme = default_plugins()["discretiser"].create("spectral-pressure").at(8)
    traj = integrate(scheme.build(model), RunSettings(t_end=1.5 * predicted, method="Radau",
                                                      rtol=1e-8, atol=1e-11))
    centre = 0.5 * (traj.x_minus + traj.x_plus)
    assert np.all(np.diff(centre) > 0.0) and centre[-1] > stop  # it climbs, past s = 0.3
    assert float(np.interp(stop, centre, traj.t)) == pytest.approx(predicted, rel=0.01)
