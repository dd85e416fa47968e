"""A channel whose undeformed half-gap h0(x) is given as a table of (x, h0) points."""

from __future__ import annotations

import numpy as np
from pydantic import Field, field_validator

from bendoframe.interfaces import Geometry, PluginParams
from bendoframe.interfaces.hookspecs import hookimpl

_CHECK_POINTS = 2049  # samples of 0 <= x <= 1 on which the interpolant must stay positive


def _spline(x: np.ndarray, h: np.ndarray):
    """The not-a-knot cubic spline through (x, h). scipy.interpolate is imported here, for
    the scenes that use a profile, not by every run that loads the plugins."""
    from scipy.interpolate import CubicSpline

    return CubicSpline(x, h)


class ProfileParams(PluginParams):
    points: list[tuple[float, float]] = Field(
        min_length=2,
        examples=[[[0.0, 1.0], [0.5, 1.08], [1.0, 1.1]]],
        description=(
            "the table [[x, h0], ...]: x strictly increasing from <= 0 to >= 1, h0 > 0 "
            "(scaled with the H0 in nu); interpolated by a not-a-knot cubic spline"
        ),
    )

    @field_validator("points", mode="before")
    @classmethod
    def _pairs(cls, points: object) -> object:
        # a TOML or JSON array of pairs arrives as lists; each pair is a (x, h0) tuple
        if isinstance(points, list):
            return [tuple(p) if isinstance(p, list) else p for p in points]
        return points

    @field_validator("points")
    @classmethod
    def _table(cls, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        table = np.array(points, dtype=float)
        x, h = table[:, 0], table[:, 1]
        if not np.all(np.isfinite(table)):
            raise ValueError("points: every x and h0 must be finite")
        if np.any(np.diff(x) <= 0.0):
            raise ValueError("points: x must be strictly increasing")
        if x[0] > 0.0 or x[-1] < 1.0:
            raise ValueError(f"points: x must cover 0 <= x <= 1 (got {x[0]:g} .. {x[-1]:g})")
        if np.any(h <= 0.0):
            raise ValueError("points: h0 must be > 0 at every point")
        sample = _spline(x, h)(np.linspace(0.0, 1.0, _CHECK_POINTS))
        if np.min(sample) <= 0.0:
            raise ValueError("points: the interpolated h0 falls to <= 0 between the points")
        return points


class Profile(Geometry):
    """h0(x) from a table of (x, h0) points, interpolated by a C2 cubic spline.

    Notes
    -----
    The spline (not-a-knot ends, so a table of a linear or cubic h0 is reproduced exactly)
    is evaluated here by Horner's rule on its piecewise-polynomial coefficients, so it
    accepts complex x: the finite-volume Jacobian is taken by complex step through h0.
    The interval of a complex x is chosen by its real part; outside the table the end
    cubics are extended. Derivatives 4 and 5 of a cubic spline vanish; the beam equation
    only acts on w = h - h0, so no scheme needs them. The table is data: nothing in a
    scene is ever evaluated as code.
    """

    name = "profile"
    Params = ProfileParams

    def __init__(self, params: ProfileParams | None = None) -> None:
        super().__init__(params)
        table = np.array(self.params.points, dtype=float)
        spline = _spline(table[:, 0], table[:, 1])
        self._breaks = spline.x
        # coefficients of each derivative, highest power first, shape (4 - d, intervals)
        self._coefficients = [spline.c] + [spline.derivative(d).c for d in (1, 2, 3)]
        self._parallel = bool(np.all(table[:, 1] == table[0, 1]))

    def h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        if not 0 <= derivative <= 5:
            raise ValueError(f"derivative must be 0 .. 5 (got {derivative})")
        x = np.asarray(x)
        if derivative > 3:
            return np.zeros(x.shape)
        c = self._coefficients[derivative]
        i = np.clip(np.searchsorted(self._breaks, np.real(x), side="right") - 1, 0, c.shape[1] - 1)
        d = x - self._breaks[i]
        out = c[0, i] * np.ones_like(d)
        for row in c[1:]:
            out = out * d + row[i]
        return out

    def is_parallel(self) -> bool:
        return self._parallel


@hookimpl
def bendoframe_register_geometries(registry):
    registry.add(Profile)
