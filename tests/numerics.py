"""Scene fragments the tests share: a discretiser at a resolution, by the scheme's own name for it."""

from __future__ import annotations

#: Each scheme's resolution parameter (its ``settings.resolution``; point-force has none).
RESOLUTION = {"finite-volume": "cells", "spectral-pressure": "degree", "point-force": None}


def discretiser(name: str, resolution: int) -> dict:
    """``{"name": name, <its resolution>: resolution}``, as ``numerics.discretiser`` (the
    resolution left out for a scheme that has none)."""
    key = RESOLUTION[name]
    return {"name": name} if key is None else {"name": name, key: resolution}
