"""Checks of channel geometries: h0 and its derivatives."""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.interfaces import Geometry
from bendoframe.testing.params import instance


def check_geometry(cls: type[Geometry], params: dict[str, Any] | None = None) -> None:
    """h0 > 0 on the strip, defined a little beyond it, derivatives consistent, holomorphic."""
    geometry = instance(cls, params)
    x = np.linspace(-0.1, 1.1, 49)
    values = [np.asarray(geometry.h0(x, k)) for k in range(6)]
    for k, v in enumerate(values):
        assert v.shape == x.shape and np.all(np.isfinite(v)), (
            f"{cls.name}: h0(x, {k}) must be finite, shaped like x"
        )
    inside = (x >= 0.0) & (x <= 1.0)
    assert np.all(values[0][inside] > 0.0), (
        f"{cls.name}: the undeformed gap h0 must be > 0 on 0 <= x <= 1"
    )
    dx = 1e-5
    for k in range(5):
        central = (geometry.h0(x + dx, k) - geometry.h0(x - dx, k)) / (2 * dx)
        # O(dx^2 h0^(k+3)) ~ 1e-10 for O(1) derivatives, plus round-off 1e-16 / dx ~ 1e-11
        tol = 1e-6 * (1.0 + np.max(np.abs(values[k + 1])))
        assert np.allclose(central, values[k + 1], rtol=0.0, atol=tol), (
            f"{cls.name}: h0(x, {k + 1}) is not the derivative of h0(x, {k})"
        )
    complex_step = np.asarray(geometry.h0(x + 1e-20j, 0)).imag / 1e-20
    assert np.allclose(complex_step, values[1], rtol=1e-8, atol=1e-12), (
        f"{cls.name}: h0 must accept complex x and be holomorphic (the Jacobian is a complex step)"
    )
    flat = bool(np.all(values[1][inside] == 0.0))
    assert geometry.is_parallel() == flat, f"{cls.name}: is_parallel() must say whether h0' = 0"
