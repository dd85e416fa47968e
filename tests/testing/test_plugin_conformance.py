"""Every registered plugin passes the standard checks of :mod:`bendoframe.testing`.

The list is read from the installed entry points when the tests are collected, so a new
plugin is checked as soon as it is registered. A plugin with required parameters should
give them ``Field(examples=[...])``; ``FALLBACK_PARAMS`` holds examples for built-ins
that have none yet.
"""

from __future__ import annotations

import pytest

from bendoframe import testing
from bendoframe.host.manager import default_plugins
from paths import SUPPORT_PLUGINS

#: Examples for required parameters of built-ins without ``Field(examples=...)``.
FALLBACK_PARAMS = {
    ("wetting", "hysteresis"): {"theta_advancing": 40.0, "theta_receding": 30.0, "theta_ref": 35.0},
    ("wetting", "unequal-angles"): {"theta_minus": 30.0, "theta_plus": 40.0, "theta_ref": 35.0},
    ("geometry", "linear-taper"): {"alpha": 0.1},
    ("geometry", "profile"): {"points": [[-0.1, 1.0], [0.3, 1.05], [0.7, 1.15], [1.1, 1.3]]},
    ("effect", "evaporation"): {"rate": 0.1},
    ("effect", "inclination"): {"bond": 0.5, "angle": 10.0},
    ("effect", "line-force"): {"ratio": 0.01},
}

#: Options of a kind's check where a plugin differs from the default expectation.
OPTIONS = {
    # An ODE for (x_-, x_+): no cells to refine, so no convergence order.
    ("discretiser", "point-force"): {"expected_order": None},
    # Spectral in the degree: no algebraic order (tests/plugins/test_spectral_pressure.py checks it).
    ("discretiser", "spectral-pressure"): {"expected_order": None},
    # Evaporation removes liquid by design.
    ("effect", "evaporation"): {"conserves_volume": False},
}

#: Parameters with which a plugin is a built-in in disguise (the second name; "none" for
#: an effect that switches itself off).
REDUCTIONS = {
    ("wetting", "unequal-angles"): (
        {"theta_minus": 35.0, "theta_plus": 35.0, "theta_ref": 35.0},
        "equal-angles",
    ),
    ("geometry", "linear-taper"): ({"alpha": 0.0}, "parallel"),
    ("geometry", "profile"): ({"points": [[-0.1, 1.0], [0.5, 1.0], [1.1, 1.0]]}, "parallel"),
    ("effect", "evaporation"): ({"rate": 0.0}, "none"),
    ("effect", "inclination"): ({"bond": 0.5, "angle": 0.0}, "none"),
    ("effect", "line-force"): ({"ratio": 0.0}, "none"),
}

REGISTERED = [
    (kind, name) for kind, reg in default_plugins().registries.items() for name in reg.names()
]


def _params(kind: str, name: str, cls) -> dict | None:
    """The fallback parameters if the plugin gives no examples itself, else ``None``."""
    try:
        testing.example_params(cls)
    except AssertionError:
        return FALLBACK_PARAMS.get((kind, name))
    return None


@pytest.mark.parametrize(("kind", "name"), REGISTERED, ids=[f"{k}:{n}" for k, n in REGISTERED])
def test_registered_plugin_conforms(kind: str, name: str) -> None:
    cls = default_plugins()[kind].get(name)
    testing.check_plugin(kind, cls, _params(kind, name, cls), **OPTIONS.get((kind, name), {}))


@pytest.mark.parametrize(
    ("kind", "name"), sorted(REDUCTIONS), ids=[f"{k}:{n}" for k, n in sorted(REDUCTIONS)]
)
def test_reduces_to_builtin(kind: str, name: str) -> None:
    if (kind, name) not in REGISTERED:
        pytest.skip(f"{kind} {name!r} is not installed")
    params, builtin = REDUCTIONS[(kind, name)]
    testing.check_reduces_to(kind, default_plugins()[kind].get(name), params, builtin)


def test_every_kind_has_a_check() -> None:
    assert set(testing.CHECKS) == set(default_plugins().registries)


# -- the checks themselves must fail on broken plugins ---------------------------------------


def test_rejects_a_support_that_leaves_the_strip_free() -> None:
    """Free at both ends: the unloaded strip can translate and rotate, so no solution."""
    import numpy as np

    from bendoframe.interfaces import MOMENT, SHEAR, BeamSupport, EndConditions, SupportConditions

    class FreeFree(BeamSupport):
        """Free at both ends."""

        name = "free-free"

        def conditions(self):
            free = EndConditions(np.array([MOMENT, SHEAR]))
            return SupportConditions(at_0=free, at_1=free)

    with pytest.raises(ValueError, match="rigid body"):
        testing.check_plugin("support", FreeFree)


def test_rejects_a_non_reciprocal_support() -> None:
    """w(1) = w_xx(1) mixed with the slope: a valid but non-self-adjoint end."""
    import numpy as np

    from bendoframe.interfaces import (
        DEFLECTION,
        MOMENT,
        SLOPE,
        BeamSupport,
        EndConditions,
        SupportConditions,
    )

    class Odd(BeamSupport):
        """Clamped, and a far end whose moment is tied to its deflection."""

        name = "odd"

        def conditions(self):
            return SupportConditions(
                at_0=EndConditions(np.array([DEFLECTION, SLOPE])),
                at_1=EndConditions(np.array([MOMENT - DEFLECTION, SLOPE + MOMENT])),
            )

    with pytest.raises(AssertionError, match="reciprocal"):
        testing.check_plugin("support", Odd)


def test_rejects_a_support_whose_energy_is_not_positive() -> None:
    """A tip spring of the wrong sign, stronger than the strip: reciprocal and well posed,
    but a tip load deflects the end against itself (w(1) = 1 / (3 - K) < 0)."""
    from pathlib import Path

    from bendoframe.host.manager import load_plugins

    path = SUPPORT_PLUGINS / "wrong_sign_spring.py"
    cls = load_plugins((str(path),))["support"].get("wrong-sign-spring")
    with pytest.raises(AssertionError, match="energy"):
        testing.check_plugin("support", cls)


def test_a_support_without_conditions_cannot_be_built() -> None:
    """Plugin is an ABC: the missing abstract method is named when the class is built."""
    from bendoframe.interfaces import BeamSupport

    class Forgetful(BeamSupport):
        """A support that forgot its conditions."""

        name = "forgetful"

    with pytest.raises(TypeError, match="conditions"):
        Forgetful()


def test_rejects_a_wetting_law_that_is_not_holomorphic() -> None:
    from bendoframe.interfaces import WettingLaw

    class AbsLaw(WettingLaw):
        """-nu / |h|: abs breaks the complex step."""

        name = "abs-law"

        def pressure(self, state):
            return -state.bendability / abs(state.h)

    with pytest.raises(AssertionError, match="holomorphic"):
        testing.check_plugin("wetting", AbsLaw)


def test_rejects_a_wetting_law_whose_array_form_is_another_law() -> None:
    import numpy as np

    from bendoframe.interfaces import WettingLaw

    class Hasty(WettingLaw):
        """-nu / h state by state, but its array form forgot the sign."""

        name = "hasty"

        def pressure(self, state):
            return -state.bendability / state.h

        def pressures(self, side, t, x, h, h_x, bendability, mode=None):
            return bendability / np.asarray(h)

    with pytest.raises(AssertionError, match="on arrays differs"):
        testing.check_plugin("wetting", Hasty)


def test_rejects_a_geometry_with_a_wrong_derivative() -> None:
    import numpy as np

    from bendoframe.interfaces import Geometry

    class Wrong(Geometry):
        """h0 = 1 + x / 10, with a slope off by a factor two."""

        name = "wrong"

        def h0(self, x, derivative=0):
            x = np.asarray(x)
            return {0: 1 + 0.1 * x, 1: 0.2 + 0 * x}.get(derivative, 0 * x)

    with pytest.raises(AssertionError, match="derivative"):
        testing.check_plugin("geometry", Wrong)


def test_rejects_undocumented_and_lax_parameters() -> None:
    from bendoframe_plugins.clamped_free import ClampedFree
    from pydantic import BaseModel

    from bendoframe.interfaces import PluginParams

    class NoHelp(PluginParams):
        stiffness: float = 1.0

    class Lax(BaseModel):
        stiffness: float = 1.0

    for params, match in ((NoHelp, "description"), (Lax, "PluginParams")):
        cls = type("Bad", (ClampedFree,), {"Params": params, "__doc__": "Bad."})
        with pytest.raises(AssertionError, match=match):
            testing.check_params("support", cls)


def test_point_load_matches_the_supplement_cantilever() -> None:
    """Clamped-free: w = (3 s x^2 - x^3) / 6 for x < s (eq. E:solutionf with -nu -> 1)."""
    import numpy as np
    from bendoframe_plugins.clamped_free import ClampedFree

    x = np.linspace(0.0, 1.0, 21)
    s = 0.6
    expected = np.where(x <= s, (3 * s * x**2 - x**3) / 6, (3 * s**2 * (x - s) + 2 * s**3) / 6)
    got = testing.point_load_deflection(ClampedFree().conditions(), s, x)
    assert np.allclose(got, expected, atol=1e-14)  # exact cubics: round-off only
