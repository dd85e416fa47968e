"""Channel geometry: the undeformed half-gap h0(x) on 0 <= x <= 1 (scaled with H0)."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from bendoframe.interfaces.params import Plugin


class Geometry(Plugin):
    """The undeformed half-gap profile h0(x); the beam equation acts on w = h - h0."""

    @abstractmethod
    def h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """The ``derivative``-th x-derivative of h0 at ``x`` (0 <= derivative <= 5).

        Must be defined slightly outside [0, 1] too (a discretiser's ghost points reach
        past a meniscus that sits near an end); extend it smoothly.
        """

    def is_parallel(self) -> bool:
        """True when h0 is constant, so the channel has no intrinsic taper."""
        x = np.linspace(0.0, 1.0, 65)
        return bool(np.all(self.h0(x, 1) == 0.0))
