"""Free parameters of a fit: dotted scene keys (and the track's time offset) with bounds.

``--free physics.bendability=1:20,t0`` frees nu between 1 and 20 and the offset t0
without bounds. A key names any number in the scene, including a plugin's parameter
(``channel.geometry.alpha``) and an effect's, by its name or its place in the list
(``physics.effects.hysteresis.window`` or ``physics.effects.0.window``).

``t0`` is the track's time at which the model's t = 0 falls: the model is compared with
the measurement at ``t_track - t0``, because an experiment's clock does not start when the
walls are released.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any

from bendoframe.host.manager import Plugins
from bendoframe.scenes import dotted
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.studies.fit.errors import FitInputError

T0 = "t0"


@dataclass(frozen=True)
class FreeParameter:
    """One free parameter: its key, bounds (``-inf``/``inf`` if none), start and size.

    ``scale`` is a size of the parameter the search works in (its start's magnitude, or a
    tenth of the track's duration for t0): steps and starts are fractions of it.
    """

    key: str
    lower: float
    upper: float
    initial: float
    scale: float

    @property
    def bounded(self) -> bool:
        return math.isfinite(self.lower) and math.isfinite(self.upper)


def parse_free(texts: list[str]) -> list[tuple[str, float, float]]:
    """``["a.b=1:2,t0", "c"]`` -> ``[("a.b", 1, 2), ("t0", -inf, inf), ("c", -inf, inf)]``."""
    out: list[tuple[str, float, float]] = []
    for text in texts:
        for item in (part.strip() for part in text.split(",")):
            if not item:
                raise FitInputError(f"--free {text!r}: an empty key (expected KEY[=LO:HI][,...])")
            key, sep, bounds = item.partition("=")
            key = key.strip()
            lower, upper = -math.inf, math.inf
            if sep:
                lo, colon, hi = bounds.partition(":")
                try:
                    if not colon:
                        raise ValueError
                    lower = float(lo) if lo.strip() else -math.inf
                    upper = float(hi) if hi.strip() else math.inf
                except ValueError:
                    raise FitInputError(f"--free {item!r}: bounds are LO:HI, e.g. {key}=0.5:2") from None
                if math.isnan(lower) or math.isnan(upper) or not lower < upper:
                    raise FitInputError(f"--free {item!r}: the bounds need LO < HI (got {lower:g}, {upper:g})")
            if any(key == k for k, _, _ in out):
                raise FitInputError(f"--free: {key!r} is listed twice")
            out.append((key, lower, upper))
    if not out:
        raise FitInputError("--free: name at least one parameter, e.g. --free physics.bendability")
    return out


def get_dotted(mapping: dict[str, Any], key: str) -> Any:
    """The value at a dotted key of a scene mapping (:func:`bendoframe.scenes.dotted.get_dotted`)."""
    try:
        return dotted.get_dotted(mapping, key)
    except SceneError as exc:
        raise FitInputError(f"--free {exc} (set it with --set to free it)") from None


def set_dotted(mapping: dict[str, Any], key: str, value: float) -> dict[str, Any]:
    """A copy of ``mapping`` with the dotted key set to ``value``."""
    return dotted.set_dotted(copy.deepcopy(mapping), key, value)


def _check_settable(mapping: dict[str, Any], key: str, value: float, plugins: Plugins, what: str) -> None:
    try:
        validate(set_dotted(mapping, key, float(value)), plugins)
    except SceneError as exc:
        first = str(exc).splitlines()[0]
        raise FitInputError(f"--free {key}: {what} {value:g} is not allowed: {first}") from None


def free_parameters(
    parsed: list[tuple[str, float, float]],
    mapping: dict[str, Any],
    plugins: Plugins,
    t0_scale: float,
) -> list[FreeParameter]:
    """Check each free key against the scene mapping and give it a start and a size.

    A key must hold a real number (not a bool, string or table) that can be varied
    continuously (an integer setting such as ``numerics.discretiser.degree`` cannot), and finite bounds
    must themselves give valid scenes. ``t0`` starts at 0 (clipped into its bounds).
    """
    out = []
    for key, lower, upper in parsed:
        if key == T0:
            start = min(max(0.0, lower), upper)
            out.append(FreeParameter(key, lower, upper, start, t0_scale))
            continue
        value = get_dotted(mapping, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FitInputError(
                f"--free {key}: the scene's value {value!r} is not a number, so it cannot be fitted"
            )
        value = float(value)
        _check_settable(mapping, key, value * (1.0 + 1e-3) + 1e-9, plugins, "a nearby value")
        for bound in (lower, upper):
            if math.isfinite(bound):
                _check_settable(mapping, key, bound, plugins, "the bound")
        start = min(max(value, lower), upper)
        scale = abs(start) if start != 0.0 else (upper - lower) / 10.0 if math.isfinite(upper - lower) else 1.0
        out.append(FreeParameter(key, lower, upper, start, scale))
    return out
