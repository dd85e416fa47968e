"""The paper's channel: parallel walls, h0 = 1."""

import numpy as np

from bendoframe.interfaces import Geometry
from bendoframe.interfaces.hookspecs import hookimpl


class Parallel(Geometry):
    """Initially parallel walls a distance 2 H0 apart: h0(x) = 1."""

    name = "parallel"

    def h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        return np.full(np.shape(x), 1.0 if derivative == 0 else 0.0)

    def is_parallel(self) -> bool:
        return True


@hookimpl
def bendoframe_register_geometries(registry):
    registry.add(Parallel)
