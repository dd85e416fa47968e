"""Reductions: a plugin that, at some parameters, is a registered plugin in disguise."""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.interfaces import Plugin
from bendoframe.testing.params import instance
from bendoframe.testing.runs import reference_model, short_run
from bendoframe.testing.supports import same_end
from bendoframe.testing.wetting import pressures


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
