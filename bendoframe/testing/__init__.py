"""Standard conformance checks for bendoframe plugins, importable by plugin authors.

Every registered support, wetting law, geometry, discretiser, effect and observer goes through
the same named checks (``tests/testing/test_plugin_conformance.py`` runs them on every installed
plugin): the static ones (names, help, parameters, and what the kind's physics asks of the
plugin alone) and runs of the paper's reference case with the plugin swapped in, on every
installed discretiser that declares it can carry it. A third-party package's test file is two
lines, one test id per check::

    from bendoframe.testing import parametrize_with_checks

    @parametrize_with_checks([MySupport, MyObserver])
    def test_conforms(plugin, check):
        check()

and ``check_plugin("support", MySupport)`` runs them all at once. A failing check raises
:class:`AssertionError` naming the plugin, the check, what was expected and what happened (a
stub that is not filled in yet raises its :class:`NotImplementedError`).
:func:`check_reduces_to` says that a plugin at some parameters is a built-in in disguise.

Parameters for the checks come from ``params``, else from each field's default, else from
the first of its ``Field(examples=[...])``: give a required parameter an example. pytest is
needed by :func:`parametrize_with_checks` alone, and importing the kit runs no model.
"""

from __future__ import annotations

from bendoframe.testing.checkset import (
    CHECKS,
    check_params,
    check_plugin,
    checks,
    kind_of,
    parametrize_with_checks,
)
from bendoframe.testing.compliance import (
    Fate,
    point_load_deflection,
    predicted_fate,
    self_compliance,
    small_drop_speed,
)
from bendoframe.testing.discretisers import observed_order
from bendoframe.testing.params import example_params, instance
from bendoframe.testing.reductions import check_reduces_to
from bendoframe.testing.runs import REFERENCE, SHORT_T, reference_model, short_run

__all__ = [
    "CHECKS",
    "REFERENCE",
    "SHORT_T",
    "Fate",
    "check_params",
    "check_plugin",
    "check_reduces_to",
    "checks",
    "example_params",
    "instance",
    "kind_of",
    "observed_order",
    "parametrize_with_checks",
    "point_load_deflection",
    "predicted_fate",
    "reference_model",
    "self_compliance",
    "short_run",
    "small_drop_speed",
]
