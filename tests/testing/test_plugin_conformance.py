"""Every registered plugin passes the named checks of :mod:`bendoframe.testing`, and the checks
fail broken plugins with the check and the reason.

The list is read from the installed entry points when the tests are collected, so a new
plugin is checked as soon as it is registered, one test id per check
(``clamped-clamped-comes_to_rest_where_no_end_is_free``). A plugin with required parameters
should give them ``Field(examples=[...])``; ``FALLBACK_PARAMS`` holds examples for built-ins
that have none yet.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

from bendoframe import testing
from bendoframe.host.manager import default_plugins, load_plugins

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


def _entries() -> list[tuple]:
    plugins = default_plugins()
    return [(cls := plugins[kind].get(name), _params(kind, name, cls)) for kind, name in REGISTERED]


@testing.parametrize_with_checks(_entries())
def test_registered_plugin_conforms(plugin, check) -> None:
    check()


@pytest.mark.parametrize(
    ("kind", "name"), sorted(REDUCTIONS), ids=[f"{k}:{n}" for k, n in sorted(REDUCTIONS)]
)
def test_reduces_to_builtin(kind: str, name: str) -> None:
    if (kind, name) not in REGISTERED:
        pytest.skip(f"{kind} {name!r} is not installed")
    params, builtin = REDUCTIONS[(kind, name)]
    testing.check_reduces_to(kind, default_plugins()[kind].get(name), params, builtin)


def test_every_kind_has_checks() -> None:
    assert set(testing.CHECKS) == set(default_plugins().registries)


# -- the check set itself ---------------------------------------------------------------------


def test_each_check_is_one_test_id_named_for_the_plugin_and_the_check() -> None:
    plugins = default_plugins()
    mark = testing.parametrize_with_checks([plugins["support"].get("clamped-clamped")])
    ids = mark.kwargs["ids"]
    assert "clamped-clamped-comes_to_rest_where_no_end_is_free" in ids
    assert "clamped-clamped-leaves_by_a_free_end" not in ids  # the one the support implies
    assert len(ids) == len(set(ids)) and all(i.startswith("clamped-clamped-") for i in ids)
    assert mark.args[0] == ("plugin", "check")


def test_listing_the_checks_runs_no_model(monkeypatch) -> None:
    """Collection lists the checks; the runs are made when a check first needs them."""
    from bendoframe.testing import runs

    def no_runs(*args, **kwargs):
        raise AssertionError("a model was run while the checks were listed")

    monkeypatch.setattr(runs, "integrate", no_runs)
    for kind, name in REGISTERED:
        cls = default_plugins()[kind].get(name)
        assert list(testing.checks(kind, cls, _params(kind, name, cls)))


def test_the_kit_imports_without_pytest() -> None:
    code = "import sys, bendoframe.testing; assert 'pytest' not in sys.modules, 'pytest imported'"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr


# -- the checks must fail broken plugins, naming the check and why -------------------------------


def broken(module: str, kind: str, name: str):
    """A plugin of the test tree's ``support_plugins/<module>.py``, loaded as ``-p`` would."""
    return load_plugins((str(SUPPORT_PLUGINS / f"{module}.py"),))[kind].get(name)


def named_check(kind: str, cls, name: str, params: dict | None = None):
    found = dict(testing.checks(kind, cls, params))
    assert name in found, f"{cls.name} has no check {name!r}: {sorted(found)}"
    return found[name]


def test_a_geometry_whose_gap_closes_inside_the_strip_says_where() -> None:
    cls = broken("closing_gap", "geometry", "closing-gap")
    with pytest.raises(AssertionError, match=r"geometry 'closing-gap' fails keeps_the_gap_open_on_the_strip"
                                             r".* closes at x = 0\.9 "):
        named_check("geometry", cls, "keeps_the_gap_open_on_the_strip")()
    named_check("geometry", cls, "has_consistent_derivatives")()  # only the gap is wrong


def test_a_wetting_law_with_the_wrong_sign_for_its_nu_fails_the_sign_check() -> None:
    cls = broken("wrong_sign_wetting", "wetting", "wrong-sign")
    with pytest.raises(AssertionError, match=r"wrong-sign' fails gives_the_pressure_sign_its_nu_implies: "
                                             r"expected p < 0 for a wetting nu > 0 .* nu = 5.* p = 6\.25"):
        named_check("wetting", cls, "gives_the_pressure_sign_its_nu_implies")()
    # bendotaxis runs the same way for either sign: the runs cannot tell, only the sign check
    named_check("wetting", cls, "moves_the_drop_toward_the_free_end_for_both_signs_of_nu")()


def test_an_active_support_sends_the_drop_the_wrong_way() -> None:
    """A tip propped open tapers the channel: a wetting drop runs to the narrow end, a
    non-wetting one to the wide end. Every static check passes (its matrices are a propped
    cantilever's); the runs refuse it."""
    cls = broken("wrong_way_supports", "support", "lifted-tip")
    for name in ("is_reciprocal", "stores_positive_elastic_energy"):
        named_check("support", cls, name)()
    with pytest.raises(AssertionError, match=r"lifted-tip' fails comes_to_rest_where_no_end_is_free: "
                                             r"expected equilibrium: .* maximum at s = 0\.58.* ended (reached_x0|failed)"):
        named_check("support", cls, "comes_to_rest_where_no_end_is_free")()
    with pytest.raises(AssertionError, match=r"fails moves_the_same_way_for_both_signs_of_nu: expected both "
                                             r"signs of nu to end the same way; nu = \+5: .* reached_x0.* "
                                             r"nu = -5: .* reached_x1"):
        named_check("support", cls, "moves_the_same_way_for_both_signs_of_nu")()


def test_a_follower_load_stops_the_drop_short_of_the_free_end() -> None:
    """A moment that follows the tip's deflection is not reciprocal: the drop's drift, G_x(s; s),
    reverses before the tip although G(s, s) rises all the way."""
    cls = broken("wrong_way_supports", "support", "follower-moment")
    with pytest.raises(AssertionError, match="fails is_reciprocal: expected G"):
        named_check("support", cls, "is_reciprocal")()
    with pytest.raises(AssertionError, match=r"follower-moment' fails leaves_by_a_free_end: expected reached_x1: "
                                             r"G\(s, s\) rises .* to x = 1.* ended equilibrium"):
        named_check("support", cls, "leaves_by_a_free_end")()


def test_the_fate_checks_are_both_listed_when_the_conditions_cannot_be_solved() -> None:
    from bendoframe.interfaces import MOMENT, SHEAR, BeamSupport, EndConditions, SupportConditions

    class FreeFree(BeamSupport):
        """Free at both ends."""

        name = "free-free"

        def conditions(self):
            free = EndConditions(np.array([MOMENT, SHEAR]))
            return SupportConditions(at_0=free, at_1=free)

    found = dict(testing.checks("support", FreeFree))
    assert {"leaves_by_a_free_end", "comes_to_rest_where_no_end_is_free"} <= set(found)
    for name in ("fixes_a_unique_deflection", "leaves_by_a_free_end"):
        with pytest.raises(AssertionError, match=f"free-free' fails {name}: .*rigid body"):
            found[name]()


def test_an_observer_that_only_watches_passes() -> None:
    cls = broken("observers", "observer", "narrowest-gap")
    for _, check in testing.checks("observer", cls):
        check()


@pytest.mark.parametrize(
    ("name", "check", "why"),
    [
        ("meddling", "does_not_change_the_run", "expected the same path as without the observer; t differs"),
        ("impatient", "finishes_the_reference_run", "expected the watched run to reach its end time; .* equilibrium"),
        ("array-valued", "gives_a_json_value", "expected value\\(\\) to be JSON .* not JSON serializable"),
    ],
)
def test_an_observer_that_does_more_than_watch_fails(name: str, check: str, why: str) -> None:
    cls = broken("observers", "observer", name)
    with pytest.raises(AssertionError, match=f"observer '{name}' fails {check}: {why}"):
        named_check("observer", cls, check)()


def test_rejects_a_non_reciprocal_support() -> None:
    """w(1) = w_xx(1) mixed with the slope: a valid but non-self-adjoint end."""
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

    with pytest.raises(AssertionError, match="odd' fails is_reciprocal"):
        named_check("support", Odd, "is_reciprocal")()


def test_rejects_a_support_whose_energy_is_not_positive() -> None:
    """A tip spring of the wrong sign, stronger than the strip: reciprocal and well posed,
    but a tip load deflects the end against itself (w(1) = 1 / (3 - K) < 0)."""
    cls = broken("wrong_sign_spring", "support", "wrong-sign-spring")
    named_check("support", cls, "is_reciprocal")()
    with pytest.raises(AssertionError, match="fails stores_positive_elastic_energy: expected a positive"):
        named_check("support", cls, "stores_positive_elastic_energy")()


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

    with pytest.raises(AssertionError, match="abs-law' fails is_holomorphic_in_h"):
        named_check("wetting", AbsLaw, "is_holomorphic_in_h")()


def test_rejects_a_wetting_law_whose_array_form_is_another_law() -> None:
    from bendoframe.interfaces import WettingLaw

    class Hasty(WettingLaw):
        """-nu / h state by state, but its array form forgot the sign."""

        name = "hasty"

        def pressure(self, state):
            return -state.bendability / state.h

        def pressures(self, side, t, x, h, h_x, bendability, mode=None):
            return bendability / np.asarray(h)

    with pytest.raises(AssertionError, match="on arrays to be pressure"):
        named_check("wetting", Hasty, "gives_the_same_pressures_on_arrays")()


def test_a_batched_wetting_law_is_checked_with_one_nu_per_state() -> None:
    from bendoframe.interfaces import WettingLaw

    class Plain(WettingLaw):
        """-nu / h, on arrays by the default loop over its states."""

        name = "plain"

        def pressure(self, state):
            return -state.bendability / state.h

    class PerState(Plain):
        """-nu / h, on arrays with one nu per state."""

        name = "per-state"
        batched = True

        def pressures(self, side, t, x, h, h_x, bendability, mode=None):
            return -np.asarray(bendability) / np.asarray(h)

    class OneNu(PerState):
        """-nu / h, but on arrays the first state's nu for all."""

        name = "one-nu"

        def pressures(self, side, t, x, h, h_x, bendability, mode=None):
            return -np.ravel(bendability)[0] / np.asarray(h)

    named_check("wetting", PerState, "takes_one_nu_per_state_when_batched")()
    with pytest.raises(AssertionError, match="with one nu per state"):
        named_check("wetting", OneNu, "takes_one_nu_per_state_when_batched")()
    # a law that does not declare it is not asked to take an array of nu
    assert "takes_one_nu_per_state_when_batched" not in dict(testing.checks("wetting", Plain, None))


def test_rejects_a_geometry_with_a_wrong_derivative() -> None:
    from bendoframe.interfaces import Geometry

    class Wrong(Geometry):
        """h0 = 1 + x / 10, with a slope off by a factor two."""

        name = "wrong"

        def h0(self, x, derivative=0):
            x = np.asarray(x)
            return {0: 1 + 0.1 * x, 1: 0.2 + 0 * x}.get(derivative, 0 * x)

    with pytest.raises(AssertionError, match="wrong' fails has_consistent_derivatives: expected h0"):
        named_check("geometry", Wrong, "has_consistent_derivatives")()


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
        with pytest.raises(AssertionError, match=f"fails documents_its_parameters: .*{match}"):
            testing.check_params("support", cls)


def test_point_load_matches_the_supplement_cantilever() -> None:
    """Clamped-free: w = (3 s x^2 - x^3) / 6 for x < s (eq. E:solutionf with -nu -> 1)."""
    from bendoframe_plugins.clamped_free import ClampedFree

    x = np.linspace(0.0, 1.0, 21)
    s = 0.6
    expected = np.where(x <= s, (3 * s * x**2 - x**3) / 6, (3 * s**2 * (x - s) + 2 * s**3) / 6)
    got = testing.point_load_deflection(ClampedFree().conditions(), s, x)
    assert np.allclose(got, expected, atol=1e-14)  # exact cubics: round-off only


@pytest.mark.parametrize("method", ["cases_speeds", "cases_balances", "cases_spatial_errors"])
def test_a_scheme_whose_cases_are_crossed_fails_the_case_axis_check(monkeypatch, method):
    """A vectorised pass that gives case b the values of another case is named, with the
    method and the array that differ."""
    from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem

    from bendoframe.testing.case_axis import check_cases_agree

    own = getattr(SpectralPressureSystem, method)

    def crossed(self, systems, *arrays):
        return tuple(np.roll(part, 1, axis=0) for part in own(self, systems, *arrays)) \
            if method != "cases_speeds" else np.roll(own(self, systems, *arrays), 1, axis=0)

    monkeypatch.setattr(SpectralPressureSystem, method, crossed)
    plugins = default_plugins()
    with pytest.raises(AssertionError, match=f"expected {method}"):
        check_cases_agree(plugins["discretiser"].get("spectral-pressure"), None, plugins, 8)


def test_a_batched_effect_that_gives_every_row_one_rows_terms_fails():
    """A body force declared batched that reads the first row's nu for all rows is named."""
    from bendoframe_plugins.inclination import Inclination

    from bendoframe.testing.effects import check_batched_effect
    from bendoframe.testing.params import instance

    class FirstRowsNu(Inclination):
        name = "first-rows-nu"

        def body_force(self, state, x):
            nu = np.ravel(state.bendability)[0]
            return super().body_force(dataclasses.replace(state, bendability=nu), x)

    with pytest.raises(AssertionError, match="body_force on a DropState of 3 rows to give each row's own value"):
        check_batched_effect(instance(FirstRowsNu, {"bond": 0.5, "angle": 10.0}))
    check_batched_effect(instance(Inclination, {"bond": 0.5, "angle": 10.0}))  # the built-in passes
