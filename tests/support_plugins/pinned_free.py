"""Supports that live only in the test tree, pinned at x = 0 (w = w_xx = 0).

Loaded by the tests with ``bendoframe -p tests/support_plugins/pinned_free.py`` or
``load_plugins((path,))``; the core knows nothing of them. A pinned/free strip turns freely
about its pin (the unloaded cubic is not unique), so the core must refuse it; pinned/clamped
is well posed and runs.
"""

import numpy as np

from bendoframe.interfaces import (
    DEFLECTION,
    MOMENT,
    SLOPE,
    BeamSupport,
    EndConditions,
    SupportConditions,
)
from bendoframe.interfaces.hookspecs import hookimpl


class PinnedClamped(BeamSupport):
    """w = w_xx = 0 at x = 0 (a pin); w = w_x = 0 at x = 1 (a clamp)."""

    name = "pinned-clamped"

    def conditions(self) -> SupportConditions:
        return SupportConditions(
            at_0=EndConditions(np.array([DEFLECTION, MOMENT])),
            at_1=EndConditions(np.array([DEFLECTION, SLOPE])),
        )


class PinnedFree(BeamSupport):
    """w = w_xx = 0 at x = 0, w_xx = w_xxx = 0 at x = 1: a rigid rotation is free (ill posed)."""

    name = "pinned-free"

    def conditions(self) -> SupportConditions:
        return SupportConditions(
            at_0=EndConditions(np.array([DEFLECTION, MOMENT])),
            at_1=EndConditions(np.array([MOMENT, np.array([0.0, 0.0, 0.0, 1.0])])),
        )


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(PinnedClamped)
    registry.add(PinnedFree)
