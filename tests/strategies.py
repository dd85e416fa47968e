"""Hypothesis strategies shared by the physics tests: bendabilities, supports, channels."""

from __future__ import annotations

from hypothesis import settings
from hypothesis import strategies as st

from bendoframe.host.manager import default_plugins


def parameter_free(kind: str) -> list[str]:
    """The registered plugins of ``kind`` that need no parameters (every one is tested)."""
    registry = default_plugins()[kind]
    return [n for n in registry.names()
            if all(not f.is_required() for f in registry.get(n).Params.model_fields.values())]


signed_nu = st.floats(1.0, 20.0).flatmap(lambda m: st.sampled_from([m, -m]))
#: Every parameter-free support, and parallel or tapered channels.
supports = st.sampled_from(parameter_free("support"))
geometries = st.one_of(st.just("parallel"),
                       st.floats(-0.2, 0.2).map(lambda a: {"name": "linear-taper", "alpha": a}))

#: Each example is a simulation: a quarter of the profile's count (6 in ci, 100 in thorough).
SIMULATIONS = settings(max_examples=max(3, settings.default.max_examples // 4))
