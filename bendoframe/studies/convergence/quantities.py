"""Quantities of interest: the number (or wall shape) a convergence study refines.

Each quantity may adjust the scene before it runs (``wall_shape:T`` stops the run at T
and records the profile there) and extracts its value from the :class:`Result`, or says
why it has none (the drop touched the walls before reaching the end, ...).

Specs, as on the command line:

- ``t_X:X`` - the paper's t_X, the time for x_+ to go from X to 1 (``t_X:0.7`` is t_0.7);
- ``x_plus_final`` - x_+ when the run ends (informative when it ends at ``run.t_end``);
- ``touch_time`` - when the walls touch (status ``walls_touch``);
- ``wall_shape:T`` - the half-gap h(x, T) on the scene's ``run.profile_points`` grid,
  compared in the max norm; tables show its narrowest half-gap, min_x h(x, T).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from bendoframe.interfaces.status import Status
from bendoframe.results.result import Result

SPECS = "t_X:X (0 < X < 1), x_plus_final, touch_time or wall_shape:T (T > 0)"
_AT_T = 1e-12  # a profile recorded within this of T (relative) is the profile at T


class QuantityUndefined(Exception):
    """The run finished but has no value of the quantity; the message says why."""


class Quantity(ABC):
    """One quantity of interest, with what it needs from the scene."""

    #: the spec it was parsed from, e.g. ``"t_X:0.7"``
    spec: str
    #: a short label for tables and axes, e.g. ``"t_0.7"``
    label: str

    def prepare(self, data: dict[str, Any]) -> dict[str, Any]:
        """Adjust a scene mapping (in place) so that a run yields this quantity."""
        return data

    @abstractmethod
    def extract(self, result: Result) -> float | np.ndarray:
        """The value, or :class:`QuantityUndefined` with the reason."""

    def summary(self, value: float | np.ndarray) -> float:
        """The one number a table shows for a value (the value itself for a scalar)."""
        return float(value)

    def __repr__(self) -> str:
        return f"<quantity {self.spec}>"


def _ended(result: Result) -> str:
    return f"the run ended with status {result.status.value} at t={result.t[-1]:.6g}, x_+={result.x_plus[-1]:.6g}"


class TimeToEnd(Quantity):
    """t_X: the time for x_+ to travel from X to the free end (``Result.t_X``)."""

    def __init__(self, X: float) -> None:
        if not 0.0 < X < 1.0:
            raise ValueError(f"t_X:{X:g}: X is a position on the strip, 0 < X < 1")
        self.X = X
        self.spec = f"t_X:{X:g}"
        self.label = f"t_{X:g}"

    def extract(self, result: Result) -> float:
        value = result.t_X(self.X)
        if value is None:
            raise QuantityUndefined(f"{self.label} is undefined: {_ended(result)}")
        return float(value)


class FinalFront(Quantity):
    """x_+ at the end of the run."""

    spec = label = "x_plus_final"

    def extract(self, result: Result) -> float:
        return float(result.x_plus[-1])


class TouchTime(Quantity):
    """The time at which the walls touch (the smallest half-gap reaches ``run.touch_gap``)."""

    spec = label = "touch_time"

    def extract(self, result: Result) -> float:
        if result.status != Status.WALLS_TOUCH:
            raise QuantityUndefined(f"the walls did not touch: {_ended(result)}")
        return float(result.t[-1])


class WallShape(Quantity):
    """h(x, T) on 0 <= x <= 1: the run stops at T and records the profile there."""

    def __init__(self, T: float) -> None:
        if not (T > 0.0 and math.isfinite(T)):
            raise ValueError(f"wall_shape:{T:g}: T is a time, T > 0")
        self.T = T
        self.spec = f"wall_shape:{T:g}"
        self.label = f"h(x, {T:g})"

    def prepare(self, data: dict[str, Any]) -> dict[str, Any]:
        run = data.setdefault("run", {})
        run["t_end"] = self.T
        run["profiles"] = 2  # at t = 0 and at the end of the run, t = T
        return data

    def extract(self, result: Result) -> np.ndarray:
        if result.status != Status.T_END or not result.profile_t.size or not math.isclose(
            float(result.profile_t[-1]), self.T, rel_tol=_AT_T
        ):
            raise QuantityUndefined(f"no wall shape at T={self.T:g}: {_ended(result)}")
        return np.asarray(result.profile_h[-1], dtype=float)

    def summary(self, value: np.ndarray) -> float:
        """The narrowest half-gap, min_x h(x, T)."""
        return float(np.min(value))


def parse_quantity(spec: str) -> Quantity:
    """A :class:`Quantity` from its spec; ``ValueError`` naming the allowed specs otherwise."""
    name, sep, arg = spec.strip().partition(":")
    takes_arg = {"t_X": TimeToEnd, "wall_shape": WallShape}
    plain = {"x_plus_final": FinalFront, "touch_time": TouchTime}
    if name in plain and not sep:
        return plain[name]()
    if name in takes_arg and sep:
        try:
            value = float(arg)
        except ValueError:
            raise ValueError(f"quantity {spec!r}: {arg!r} is not a number; expected {SPECS}") from None
        return takes_arg[name](value)
    raise ValueError(f"unknown quantity {spec!r}; expected {SPECS}")
