"""Refusing laboratory channels that no experiment has, with a guess at the unit mistake.

A metre typed for a millimetre (``length = 27`` for 27 mm) turns nu = 8.3 into 8.3e12, and
the run then ends ``walls_touch`` at t = 4e-9 without a word. A channel whose |nu| exceeds
:data:`MAX_BENDABILITY` or whose V_hat is below :data:`MIN_RELATIVE_VOLUME` is refused;
the message tries each field read in the units people most often mean instead (mm or um
for a length, GPa for a modulus, mPa s, mN/m, m^3 for a volume) and names the first one
that brings both groups back into range. Each drop of a train (``[[drops]]``) is checked
the same way, its message naming its own field (:func:`check_drop_volume`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bendoframe.scenes.laboratory import Laboratory

#: |nu| beyond this is no experiment (the paper's channels have |nu| of 0.1 to 30)
MAX_BENDABILITY = 1e4
#: V_hat below this is a drop shorter than 1e-4 of the channel
MIN_RELATIVE_VOLUME = 1e-4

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
_BARE_UNIT = {"length": "m", "width": "m", "strip_thickness": "m", "wall_separation": "m",
              "youngs_modulus": "Pa", "surface_tension": "N/m", "viscosity": "Pa s",
              "drop_volume": "uL", "drop_length": "m"}
#: field -> (low, high) in the bare unit: what bench experiments use; a value outside is the
#: first suspect for a unit mistake. Surface tensions above 1 N/m do not exist (mercury: 0.49),
#: so there the range is also a hard limit.
_TYPICAL = {
    "length": (1e-3, 1.0), "width": (1e-4, 0.1), "strip_thickness": (1e-7, 1e-2),
    "wall_separation": (1e-7, 1e-2), "youngs_modulus": (1e3, 1e12), "surface_tension": (1e-3, 1.0),
    "viscosity": (1e-5, 1e3), "drop_volume": (1e-3, 1e4), "drop_length": (1e-5, 1.0),
}


def _groups(lab: Laboratory) -> tuple[float, float | None]:
    return lab.bendability, lab.relative_volume


def _plausible(nu: float, V: float | None) -> bool:
    return math.isfinite(nu) and abs(nu) <= MAX_BENDABILITY and (V is None or V >= MIN_RELATIVE_VOLUME)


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
        return
    bad_nu = not (math.isfinite(nu) and abs(nu) <= MAX_BENDABILITY)
    problem = f"nu = {nu:.2g}" if bad_nu else f"V_hat = {V:.2g}"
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
        f"V_hat >= {MIN_RELATIVE_VOLUME:g}): check the units (bare numbers are SI, the drop "
        f"volume in uL){'; ' + odd if odd else ''}"
    )


def check_drop_volume(lab: Laboratory, volume: float, where: str) -> None:
    """Raise ``ValueError`` naming ``where`` (``drops.1.volume``) when a drop of ``volume``
    microlitres is shorter than any experiment's in ``lab``'s channel, with the likelier unit
    when one brings it into range (as :func:`check_plausible` does for ``drop_volume``)."""
    V = lab.relative_volume_of(volume)
    if V >= MIN_RELATIVE_VOLUME:
        return
    lo, hi = _TYPICAL["drop_volume"]
    for factor, unit in _LIKELY["drop_volume"]:
        if lo <= volume * factor <= hi and lab.relative_volume_of(volume * factor) >= MIN_RELATIVE_VOLUME:
            raise ValueError(f"{where} = {volume:g} uL gives V_hat = {V:.2g}: did you mean {volume:g} {unit}? "
                             f"give \"{volume:g} {unit}\"")
    raise ValueError(f"{where} = {volume:g} uL gives V_hat = {V:.2g}, outside any experiment "
                     f"(V_hat >= {MIN_RELATIVE_VOLUME:g}): check the units (a bare number is in uL)")
