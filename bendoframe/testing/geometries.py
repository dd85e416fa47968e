"""Checks of channel geometries: an open gap on the whole strip, h0 and its derivatives, and a
short run in the channel that keeps the drop's volume."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bendoframe.interfaces import Geometry
from bendoframe.testing.params import instance
from bendoframe.testing.runs import Runs, reference_model

#: Where h0 and its derivatives are compared: the strip and a little beyond (ghost points).
AROUND = np.linspace(-0.1, 1.1, 49)
#: Where the gap must be open: the strip, finely enough that a gap closing between two
#: samples would have to open again within 1/4000 of the strip (then the root search of
#: :func:`check_open` finds it from the sign change of the other samples or not at all).
ON_STRIP = np.linspace(0.0, 1.0, 4001)


def check_open(geometry: Geometry) -> None:
    """h0 > 0 on the whole strip 0 <= x <= 1: the undeformed walls do not touch anywhere.

    A gap that closes is located by bisection between the last open sample and the first
    closed one, and reported with that x.
    """
    h0 = np.asarray(geometry.h0(ON_STRIP, 0), dtype=float)
    closed = np.flatnonzero(~(h0 > 0.0))
    if closed.size == 0:
        return
    k = int(closed[0])
    where = float(ON_STRIP[0])
    if k > 0:
        a, b = float(ON_STRIP[k - 1]), float(ON_STRIP[k])
        for _ in range(50):  # 1/4000 / 2^50: far below any x a scene gives
            mid = 0.5 * (a + b)
            a, b = (mid, b) if float(np.asarray(geometry.h0(np.array([mid]), 0))[0]) > 0.0 else (a, mid)
        where = b
    raise AssertionError(
        f"expected the undeformed half-gap h0 > 0 on the whole strip 0 <= x <= 1; it closes at "
        f"x = {where:.6g} (h0 = {h0[k]:.3g} at x = {ON_STRIP[k]:.6g})")


def check_finite(geometry: Geometry) -> None:
    """h0 and its derivatives finite and shaped like x, on the strip and a little beyond it."""
    for k in range(6):
        v = np.asarray(geometry.h0(AROUND, k))
        assert v.shape == AROUND.shape and np.all(np.isfinite(v)), (
            f"expected h0(x, {k}) finite and shaped like x on -0.1 <= x <= 1.1; got shape "
            f"{v.shape}, finite: {bool(np.all(np.isfinite(v)))}")


def check_derivatives(geometry: Geometry) -> None:
    """Each derivative is the derivative of the one before (central differences)."""
    values = [np.asarray(geometry.h0(AROUND, k)) for k in range(6)]
    dx = 1e-5
    for k in range(5):
        central = (geometry.h0(AROUND + dx, k) - geometry.h0(AROUND - dx, k)) / (2 * dx)
        # O(dx^2 h0^(k+3)) ~ 1e-10 for O(1) derivatives, plus round-off 1e-16 / dx ~ 1e-11
        tol = 1e-6 * (1.0 + np.max(np.abs(values[k + 1])))
        error = float(np.max(np.abs(central - values[k + 1])))
        assert error <= tol, (
            f"expected h0(x, {k + 1}) to be the derivative of h0(x, {k}); they differ by "
            f"{error:.3g} (central differences)")


def check_holomorphic(geometry: Geometry) -> None:
    """h0 accepts complex x and is holomorphic (the Jacobians are complex steps)."""
    complex_step = np.asarray(geometry.h0(AROUND + 1e-20j, 0)).imag / 1e-20
    slope = np.asarray(geometry.h0(AROUND, 1))
    assert np.allclose(complex_step, slope, rtol=1e-8, atol=1e-12), (
        "expected h0 to accept complex x and be holomorphic: its complex step differs from "
        f"h0(x, 1) by {float(np.max(np.abs(complex_step - slope))):.3g}")


def check_parallel(geometry: Geometry) -> None:
    """``is_parallel()`` says whether h0' = 0 on the strip."""
    inside = (AROUND >= 0.0) & (AROUND <= 1.0)
    flat = bool(np.all(np.asarray(geometry.h0(AROUND, 1))[inside] == 0.0))
    assert geometry.is_parallel() == flat, (
        f"expected is_parallel() = {flat} (h0' {'=' if flat else '!='} 0 on the strip); got "
        f"{geometry.is_parallel()}")


def check_volume(geometry: Geometry, runs: Runs) -> None:
    """A short reference run in the channel keeps the volume to the scheme's tolerance."""
    model = reference_model(runs.plugins, geometry=geometry)
    for scheme in runs.schemes(model, f"the reference drop in geometry {geometry.name!r}"):
        run = runs.run(scheme, model, "short")
        tolerance = scheme.volume_tolerance(run.system)
        assert run.traj.status.value != "failed" and run.volume_drift <= tolerance, (
            f"expected a run that keeps the volume to {tolerance:.0e}; it changed by "
            f"{run.volume_drift:.2e}: {run.describe()}")


def geometry_checks(cls: type[Geometry], params: dict[str, Any] | None, runs: Runs,
                    **options: Any) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of a geometry: h0 itself, then a short reference run."""
    def geometry() -> Geometry:
        return instance(cls, params)

    return [
        ("keeps_the_gap_open_on_the_strip", lambda: check_open(geometry())),
        ("is_finite_a_little_beyond_the_strip", lambda: check_finite(geometry())),
        ("has_consistent_derivatives", lambda: check_derivatives(geometry())),
        ("is_holomorphic_in_x", lambda: check_holomorphic(geometry())),
        ("says_whether_it_is_parallel", lambda: check_parallel(geometry())),
        ("keeps_its_volume", lambda: check_volume(geometry(), runs)),
    ]
