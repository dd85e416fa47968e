"""Refusing laboratory channels that no experiment has, with a guess at the unit mistake.

A metre typed for a millimetre (``length = 27`` for 27 mm) turns nu = 8.3 into 8.3e12, and
the run then ends ``walls_touch`` at t = 4e-9 without a word. A channel whose |nu| exceeds
:data:`MAX_BENDABILITY` or whose V_hat is below :data:`MIN_RELATIVE_VOLUME` is refused;
the message tries each field read in the units people most often mean instead (mm or um
for a length, GPa for a modulus, mPa s, mN/m, m^3 for a volume) and names the first one
that brings both groups back into range. A drop longer than the channel (V_hat > 1) cannot
be placed at all: ``drop_volume = "2 ml"`` for 2 uL gives V_hat = 34 in the paper's channel,
and the run would end in ``x_-(0) = -33.8 must be >= 0``; it is refused naming the field,
and when V_hat is beyond :data:`SLIP_RELATIVE_VOLUME` the volume a thousandth as large
(mL typed for uL, or a bare number in nL) is offered. Each drop of a train (``[[drops]]``)
is checked the same way, its message naming its own field (:func:`check_drop_volume`).

Every quantity is also checked on its own, when nu and V_hat are in range: a value can be
wrong without moving them out of it (``strip_thickness = 180`` and ``wall_separation = 430``,
both micrometres typed bare, give nu = 1e-18: a channel that cannot bend, which would run
and say nothing), and the viscosity enters neither (``viscosity = 48`` for 48 mPa s only makes
tau_c a thousand times too long). A length, a modulus, a surface tension, a viscosity or a
drop outside what bench experiments use (:data:`QUANTITIES`, the ranges in ``_TYPICAL``) is
refused, with the unit that brings it back (``did you mean 180 um?``, ``48 mPa s?``).
When nu or V_hat is out of range and no single field explains it, the message names the
fields they are derived from.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bendoframe.scenes.laboratory import Laboratory

#: |nu| beyond this is no experiment (the paper's channels have |nu| of 0.1 to 30)
MAX_BENDABILITY = 1e4
#: V_hat below this is a drop shorter than 1e-4 of the channel
MIN_RELATIVE_VOLUME = 1e-4
#: V_hat above this is a drop longer than the channel, which it cannot fit in
MAX_RELATIVE_VOLUME = 1.0
#: V_hat above this is no drop measured a little long but a unit slip: a factor of 1000
#: (mL for uL) takes the paper's drops (V_hat 0.05 to 0.5) to 50 to 500
SLIP_RELATIVE_VOLUME = 10.0

#: field -> [(factor from what was typed to the field's unit, how it would be written)]
_LIKELY = {
    "length": [(1e-3, "mm"), (1e-2, "cm"), (1e-6, "um")],
    "width": [(1e-3, "mm"), (1e-2, "cm"), (1e-6, "um")],
    "strip_thickness": [(1e-6, "um"), (1e-3, "mm")],
    "wall_separation": [(1e-6, "um"), (1e-3, "mm")],
    "youngs_modulus": [(1e9, "GPa"), (1e6, "MPa"), (1e3, "kPa")],
    "surface_tension": [(1e-3, "mN/m")],
    "viscosity": [(1e-3, "mPa s")],
    "drop_volume": [(1e9, "m^3"), (1e-3, "nL")],
    "drop_length": [(1e-3, "mm"), (1e-6, "um")],
}
#: the drop's field -> [(factor to the value likely meant, its unit, that unit in the field's)]:
#: what a drop far longer than the channel was likely meant to be
_SMALLER = {
    "drop_volume": [(1e-3, "uL", 1.0), (1e-6, "uL", 1.0)],  # mL, L typed for uL (or bare nL, pL)
    "drop_length": [(1e-3, "mm", 1e-3)],  # a bare number in mm (m is the field's unit)
}
#: The lengths checked against their range even when nu and V_hat are plausible.
LENGTHS = ("length", "width", "strip_thickness", "wall_separation", "drop_length")
#: Every quantity so checked: the lengths, the strips' modulus, the liquid's, the drop's volume.
QUANTITIES = (*LENGTHS, "youngs_modulus", "surface_tension", "viscosity", "drop_volume")
#: Each derived group, and the fields it is computed from (eq. 1 and the supplement's scales).
_DERIVED_FROM = {
    "nu": "nu = L^4 gamma cos(theta) / (H0^2 E b^3 / 12), from laboratory.length, surface_tension, "
          "contact_angle, wall_separation, youngs_modulus and strip_thickness",
    "drop_volume": "V_hat = V / (2 H0 w L), from laboratory.drop_volume, wall_separation, width and length",
    "drop_length": "V_hat = drop_length / L, from laboratory.drop_length and length",
}
#: field -> (what its range covers, a value written with its unit for the message)
_WHAT = {"length": ("free lengths of bench channels", "27 mm"), "width": ("widths of bench channels", "5 mm"),
         "strip_thickness": ("strip thicknesses of bench channels", "180 um"),
         "wall_separation": ("wall separations of bench channels", "430 um"),
         "drop_length": ("drop lengths of bench channels", "8 mm"),
         "youngs_modulus": ("Young's moduli of strips", "63 GPa"),
         "surface_tension": ("surface tensions of liquids", "22 mN/m"),
         "viscosity": ("viscosities of bench liquids", "48 mPa s"),
         "drop_volume": ("drop volumes of bench channels", "15 uL")}
_BARE_UNIT = {"length": "m", "width": "m", "strip_thickness": "m", "wall_separation": "m",
              "youngs_modulus": "Pa", "surface_tension": "N/m", "viscosity": "Pa s",
              "drop_volume": "uL", "drop_length": "m"}
#: field -> (low, high) in the bare unit: what bench experiments use; a value outside is the
#: first suspect for a unit mistake. Surface tensions above 1 N/m do not exist (mercury: 0.49),
#: so there the range is also a hard limit. Viscosities run from the thinnest liquids (acetone,
#: 0.3 mPa s) to honey's (about 10 Pa s); the paper's drops are 35.9 to 480 mPa s, so 48 for
#: 48 mPa s (48 Pa s, a drop a thousand times slower) is out.
_TYPICAL = {
    "length": (1e-3, 1.0), "width": (1e-4, 0.1), "strip_thickness": (1e-7, 1e-2),
    "wall_separation": (1e-7, 1e-2), "youngs_modulus": (1e3, 1e12), "surface_tension": (1e-3, 1.0),
    "viscosity": (1e-4, 10.0), "drop_volume": (1e-3, 1e4), "drop_length": (1e-5, 1.0),
}


def _groups(lab: Laboratory) -> tuple[float, float | None]:
    return lab.bendability, lab.relative_volume


def _plausible(nu: float, V: float | None) -> bool:
    return math.isfinite(nu) and abs(nu) <= MAX_BENDABILITY and (
        V is None or MIN_RELATIVE_VOLUME <= V <= MAX_RELATIVE_VOLUME)


def _suspects(lab: Laboratory) -> list[str]:
    """The fields outside their typical range."""
    return [name for name, (lo, hi) in _TYPICAL.items()
            if getattr(lab, name) is not None and not lo <= getattr(lab, name) <= hi]


def _guess(lab: Laboratory, name: str) -> tuple[float, str] | None:
    """The first likelier unit that brings ``name`` into its range and nu, V_hat into theirs."""
    value = getattr(lab, name)
    lo, hi = _TYPICAL[name]
    for factor, unit in _LIKELY[name]:
        trial = lab.model_construct(**{**dict(lab), name: value * factor})
        if lo <= value * factor <= hi and _plausible(*_groups(trial)):
            return value, unit
    return None


def check_plausible(lab: Laboratory) -> None:
    """Raise ``ValueError`` naming the likely field and unit when a value, nu or V_hat is implausible."""
    nu, V = _groups(lab)
    gamma = lab.surface_tension
    if gamma > _TYPICAL["surface_tension"][1]:
        raise ValueError(f"laboratory.surface_tension = {gamma:g} N/m: no liquid has more than 1 N/m; "
                         f"did you mean {gamma:g} mN/m? give \"{gamma:g} mN/m\"")
    if _plausible(nu, V):
        _check_ranges(lab)
        return
    drop = "drop_volume" if lab.drop_volume is not None else "drop_length"
    if V is not None and V > MAX_RELATIVE_VOLUME and not set(_suspects(lab)) - {drop}:
        # the channel is a bench's: the drop's own field is the one to blame
        V_of = lab.relative_volume_of if drop == "drop_volume" else (lambda length: length / lab.length)
        raise _too_long(f"laboratory.{drop}", getattr(lab, drop), _BARE_UNIT[drop], V_of, _SMALLER[drop])
    bad_nu = not (math.isfinite(nu) and abs(nu) <= MAX_BENDABILITY)
    problem = f"nu = {nu:.2g}" if bad_nu else f"V_hat = {V:.2g}"
    origin = _DERIVED_FROM["nu" if bad_nu else drop]
    for name in _suspects(lab):
        found = _guess(lab, name)
        if found is not None:
            value, unit = found
            raise ValueError(
                f"laboratory.{name} = {value:g} {_BARE_UNIT[name]} gives {problem}: "
                f"did you mean {value:g} {unit}? give \"{value:g} {unit}\""
            )
    odd = "; ".join(f"laboratory.{n} = {getattr(lab, n):g} {_BARE_UNIT[n]} is outside "
                    f"{_TYPICAL[n][0]:g} .. {_TYPICAL[n][1]:g}" for n in _suspects(lab))
    raise ValueError(
        f"laboratory: {problem} is outside any experiment (|nu| <= {MAX_BENDABILITY:g}, "
        f"{MIN_RELATIVE_VOLUME:g} <= V_hat <= {MAX_RELATIVE_VOLUME:g}; {origin}): check the units (bare "
        f"numbers are SI, the drop volume in uL){'; ' + odd if odd else ''}"
    )


def _check_ranges(lab: Laboratory) -> None:
    """Raise ``ValueError`` for the first of :data:`QUANTITIES` outside a bench experiment's
    range, with the unit that brings it into range (and keeps nu and V_hat in theirs) when one does."""
    for name in QUANTITIES:
        value = getattr(lab, name)
        lo, hi = _TYPICAL[name]
        if value is None or lo <= value <= hi:
            continue
        unit = _BARE_UNIT[name]
        what, example = _WHAT[name]
        said = f"laboratory.{name} = {value:g} {unit} is outside the {what} ({lo:g} .. {hi:g} {unit})"
        found = _guess(lab, name)
        if found is not None:
            raise ValueError(f"{said}: did you mean {value:g} {found[1]}? give \"{value:g} {found[1]}\"")
        raise ValueError(f"{said}: check its unit (a bare number is in {unit}; or give e.g. \"{example}\")")


def _too_long(where: str, value: float, unit: str, V_of: Callable[[float], float],
              smaller: list[tuple[float, str, float]]) -> ValueError:
    """The refusal of a drop of ``value`` (in ``unit``) longer than the channel: V_hat =
    ``V_of(value)`` > 1; beyond :data:`SLIP_RELATIVE_VOLUME`, with the first of ``smaller``
    that makes it a drop of the bench."""
    V = V_of(value)
    said = (f"{where} = {value:g} {unit} gives V_hat = {V:.3g}: a drop {V:.3g} times as long as the "
            f"channel, which holds at most {1.0 / V_of(1.0):.3g} {unit}")
    if V > SLIP_RELATIVE_VOLUME:
        for factor, meant, size in smaller:
            if MIN_RELATIVE_VOLUME <= V_of(value * factor) <= MAX_RELATIVE_VOLUME:
                text = f"{value * factor / size:g} {meant}"
                return ValueError(f"{said}; did you mean {text}? give \"{text}\"")
    return ValueError(f"{said} (V_hat <= {MAX_RELATIVE_VOLUME:g})")


def check_drop_volume(lab: Laboratory, volume: float, where: str) -> None:
    """Raise ``ValueError`` naming ``where`` (``drops.1.volume``) when a drop of ``volume``
    microlitres is shorter than any experiment's in ``lab``'s channel, or longer than the
    channel, with the likelier unit when one brings it into range (as :func:`check_plausible`
    does for ``drop_volume``)."""
    V = lab.relative_volume_of(volume)
    if V > MAX_RELATIVE_VOLUME:
        raise _too_long(where, volume, "uL", lab.relative_volume_of, _SMALLER["drop_volume"])
    if V >= MIN_RELATIVE_VOLUME:
        return
    lo, hi = _TYPICAL["drop_volume"]
    for factor, unit in _LIKELY["drop_volume"]:
        if lo <= volume * factor <= hi and lab.relative_volume_of(volume * factor) >= MIN_RELATIVE_VOLUME:
            raise ValueError(f"{where} = {volume:g} uL gives V_hat = {V:.2g}: did you mean {volume:g} {unit}? "
                             f"give \"{volume:g} {unit}\"")
    raise ValueError(f"{where} = {volume:g} uL gives V_hat = {V:.2g}, outside any experiment "
                     f"(V_hat >= {MIN_RELATIVE_VOLUME:g}): check the units (a bare number is in uL)")
