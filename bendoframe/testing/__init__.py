"""Standard conformance checks for bendoframe plugins, importable by plugin authors.

Every registered support, wetting law, geometry, discretiser and effect goes through the
same checks (``tests/testing/test_plugin_conformance.py`` runs them on every installed plugin);
a third-party package runs them on its own classes::

    from bendoframe.testing import check_plugin, check_reduces_to

    def test_my_support_conforms():
        check_plugin("support", MySupport)

    def test_zero_springs_are_clamped_free():
        check_reduces_to("support", MySupport, {"k": 0.0}, "clamped-free")

Each check raises :class:`AssertionError` saying what is wrong, or
:class:`NotImplementedError` from a stub that is not filled in yet.

Parameters for the checks come from ``params``, else from each field's default, else from
the first of its ``Field(examples=[...])``: give a required parameter an example.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.interfaces import Plugin
from bendoframe.testing.geometries import check_geometry
from bendoframe.testing.params import check_params, example_params, instance
from bendoframe.testing.runs import (
    REFERENCE,
    SHORT_T,
    check_discretiser,
    check_effect,
    observed_order,
    reference_model,
    short_run,
)
from bendoframe.testing.supports import check_support, point_load_deflection, same_end
from bendoframe.testing.wetting import check_wetting_law, pressures

__all__ = [
    "CHECKS",
    "REFERENCE",
    "SHORT_T",
    "check_discretiser",
    "check_effect",
    "check_geometry",
    "check_params",
    "check_plugin",
    "check_reduces_to",
    "check_support",
    "check_wetting_law",
    "example_params",
    "instance",
    "observed_order",
    "point_load_deflection",
    "reference_model",
    "short_run",
]

CHECKS = {
    "support": check_support,
    "wetting": check_wetting_law,
    "geometry": check_geometry,
    "discretiser": check_discretiser,
    "effect": check_effect,
}


def check_plugin(
    kind: str, cls: type[Plugin], params: dict[str, Any] | None = None, **options: Any
) -> None:
    """All the standard checks of one kind on ``cls`` (``options`` go to the kind's check)."""
    if kind not in CHECKS:
        raise ValueError(f"unknown kind {kind!r}; one of {', '.join(CHECKS)}")
    check_params(kind, cls, params)
    CHECKS[kind](cls, params, **options)


def check_reduces_to(
    kind: str,
    cls: type[Plugin],
    params: dict[str, Any],
    builtin: str,
    plugins: Plugins | None = None,
) -> None:
    """With ``params``, ``cls`` must be the registered plugin ``builtin`` in disguise.

    Supports: the same conditions at both ends. Wetting laws: the same pressure on every
    sampled meniscus state. Geometries: the same h0 and derivatives. Effects (``builtin``
    is ``"none"``): the same short reference run as without the effect.
    """
    plugins = plugins or default_plugins()
    mine = instance(cls, params)
    if kind == "effect":
        assert builtin == "none", "an effect reduces to no effect: builtin='none'"
        fv = plugins["discretiser"].create("finite-volume")
        with_it = short_run(fv, reference_model(plugins, effects=(mine,)), 16)
        without = short_run(fv, reference_model(plugins), 16)
        # Same equations up to terms that vanish: the integrator's path agrees to rtol.
        assert abs(with_it.x_plus[-1] - without.x_plus[-1]) <= 1e-7, (
            f"{cls.name} does not reduce to no effect"
        )
        return
    theirs = plugins[kind].create(builtin)
    if kind == "support":
        a, b = mine.conditions(), theirs.conditions()
        assert same_end(a.at_0, b.at_0) and same_end(a.at_1, b.at_1), f"{cls.name} is not {builtin}"
    elif kind == "wetting":
        assert np.allclose(pressures(mine), pressures(theirs), rtol=1e-12, atol=0.0), (
            f"{cls.name} is not {builtin}"
        )
    elif kind == "geometry":
        x = np.linspace(-0.1, 1.1, 25)
        for k in range(6):
            assert np.allclose(mine.h0(x, k), theirs.h0(x, k), rtol=1e-12, atol=1e-12), (
                f"{cls.name} is not {builtin}"
            )
    else:
        raise ValueError(f"no reduction check for {kind!r}")
