"""Laboratory quantities as numbers or as strings with units (``"27 mm"``, ``"48 mPa s"``).

A bare number is in the field's own unit (SI, except the drop volume in microlitres and the
contact angle in degrees, as they have always been read). A string is parsed by pint (the
``units`` extra, needed only when a string is given) and converted to that unit after a
check that its dimensions are the field's: ``"27 kg"`` for a length is refused by name.
"""

from __future__ import annotations

import math
import re
import tokenize
from functools import lru_cache
from typing import Any

from bendoframe.extras import needs

#: Longest string read as a quantity: a quantity is short, and an error echoes it.
MAX_CHARS = 64


@lru_cache(maxsize=1)
def registry():
    """pint's unit registry (built once: building it takes a few tenths of a second)."""
    with needs("a quantity with units", "units"):
        import pint
    return pint.UnitRegistry()


def to_unit(value: Any, unit: str, what: str, field: str = "a quantity") -> float:
    """``value`` in ``unit``: a finite number as it is, a string with units converted.

    Parameters
    ----------
    value
        An ``int`` or ``float`` (already in ``unit``) or a string such as ``"27 mm"``.
    unit
        The field's unit, in pint's spelling (``"m"``, ``"Pa*s"``, ``"uL"``, ``"degree"``).
    what
        The field's quantity, for messages (``"a length"``).
    field
        The field's name, for the message when pint is missing (``"laboratory.length"``).

    Raises
    ------
    ValueError
        For a boolean, a string without units, a string pint cannot read, the wrong
        dimensions, or a value that is not finite; the message says which.
    OptionalDependencyError
        For a string with units when pint is not installed: not a ``ValueError``, so that
        validation stops at the first such field and says it once, not once per field.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        # ValueError, not TypeError: pydantic reports a validator's ValueError against the field
        raise ValueError(f"expected a number in {unit} or a string with units, not {type(value).__name__}")  # noqa: TRY004
    if isinstance(value, str):
        value = _parse(value, unit, what, field)
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"must be finite, in {unit}")
    return number


#: a number, then a unit expression of names, powers, products and quotients
_QUANTITY = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z\u00b5\u03bc\u00b0\u2126][\w\u00b5\u03bc\u00b0\u2126 */^\u00b7]*?)?\s*")


def _parse(text: str, unit: str, what: str, field: str) -> float:
    if len(text) > MAX_CHARS:
        raise ValueError(f"a quantity is at most {MAX_CHARS} characters, e.g. '{_example(unit)}'")
    match = _QUANTITY.fullmatch(text)
    if match is None:
        raise ValueError(f"{text!r} is not a number followed by a unit, e.g. '{_example(unit)}'")
    number, unit_text = match.groups()
    if unit_text is None:
        raise ValueError(f"{text!r} has no unit: give a bare number (in {unit}) or a string such as '{_example(unit)}'")
    with needs(f"{field} = {text!r}", "units", instead="or give bare numbers: SI, the drop volume in uL, "
               "the contact angle in degrees"):
        ureg = registry()
        import pint

    try:
        given = ureg.parse_units(unit_text)
    # pint's parser reports a malformed expression by any of these, AssertionError included
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, AssertionError, KeyError,
            tokenize.TokenError) as exc:
        raise ValueError(f"{text!r}: pint cannot read the unit {unit_text!r} ({type(exc).__name__})") from None
    try:
        factor = ureg.Quantity(1.0, given).to(unit).magnitude
    except pint.errors.DimensionalityError:
        raise ValueError(f"{text!r} is not {what} (its dimensions are {given.dimensionality}; "
                         f"expected {ureg.Unit(unit).dimensionality})") from None
    # The text is decimal with at most 15 significant digits in any sensible input; the
    # conversion's binary round-off (180 um -> 1.7999999999999998e-4 m) sits below them.
    return float(f"{float(number) * factor:.15g}")


def _example(unit: str) -> str:
    return {"m": "27 mm", "Pa": "63 GPa", "Pa*s": "48 mPa s", "N/m": "22 mN/m", "uL": "15 uL",
            "degree": "0 deg"}.get(unit, f"1 {unit}")
