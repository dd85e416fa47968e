"""What bounds every input the scenes layer reads, and the error a bad one raises."""

from __future__ import annotations

import re
import sys

from bendoframe.results.bounded_read import InputFileError

#: A scene or sweep file larger than this is refused (the largest example is ~2 KB; a
#: sweep listing 100 000 axis values inline is ~2 MB).
MAX_FILE_BYTES = 4 * 1024 * 1024
#: Tables and arrays nested deeper than this are refused (a scene needs 4 levels).
MAX_DEPTH = 32
#: Characters of an offending value shown in a message.
MAX_ECHO = 60
#: Characters of one error line.
MAX_LINE = 400
#: Python refuses to convert longer digit strings to int (``sys.get_int_max_str_digits``).
MAX_DIGITS = sys.get_int_max_str_digits() or 4300
LONG_NUMBER = re.compile(rf"\d{{{MAX_DIGITS + 1},}}")


class SceneError(InputFileError):
    """A scene that cannot be read or does not validate; the message names each field."""


def shorten(text: str, limit: int = MAX_ECHO) -> str:
    """``text`` cut to ``limit`` characters, saying how much was left out."""
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text) - limit} more characters)"


def one_line(text: str, limit: int = MAX_LINE) -> str:
    """A message on one line (its lines joined by ``; ``), at most ``limit`` characters."""
    return shorten("; ".join(line.strip() for line in str(text).splitlines() if line.strip()), limit)
