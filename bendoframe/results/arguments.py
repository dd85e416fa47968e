"""The limits of the arguments the command line and the Python API share, defined once.

Each limit is a range; :meth:`Range.refusal` says what is wrong with a value in one line
naming the argument as the caller calls it (``--snapshots`` on the command line,
``snapshots`` in Python), and :meth:`Range.check` raises it: :class:`TypeError` for a value
of the wrong kind (a string, a bool or a float where a whole number belongs), else
:class:`ValueError`. The command line prints the same line and exits 2.
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Range:
    """A closed range of numbers, whole (``integer``) or real and finite; ``high`` None: unbounded."""

    low: float
    high: float | None = None
    integer: bool = True
    #: the ends themselves are excluded (a tolerance: > 0; a fraction of the way: < 1)
    open_low: bool = False
    open_high: bool = False

    def words(self, name: str) -> str:
        """The range in words: ``in 2 <= snapshots <= 12``, or ``finite`` for any finite number."""
        if not math.isfinite(self.low) and self.high is None:
            return "finite"
        shown = (lambda x: str(int(x))) if self.integer else (lambda x: f"{x:g}")
        low = f"{shown(self.low)} {'<' if self.open_low else '<='} {name}"
        high = f" {'<' if self.open_high else '<='} {shown(self.high)}" if self.high is not None else ""
        return f"in {low}{high}"

    def refusal(self, value: Any, name: str) -> str | None:
        """Why ``value`` is not in the range, or ``None``."""
        kind = numbers.Integral if self.integer else numbers.Real
        span = self.words(name)
        what = "a finite number" if span == "finite" else f"{'a whole number' if self.integer else 'a number'} {span}"
        if isinstance(value, bool) or not isinstance(value, kind):
            return f"{name} must be {what} (got {type(value).__name__} {value!r:.40})"
        low_ok = value > self.low if self.open_low else value >= self.low
        high_ok = self.high is None or (value < self.high if self.open_high else value <= self.high)
        if not (math.isfinite(value) and low_ok and high_ok):
            return f"{name} must be {what} (got {value:g})"
        return None

    def check(self, value: Any, name: str) -> Any:
        """``value``, or :class:`TypeError` / :class:`ValueError` saying why not."""
        problem = self.refusal(value, name)
        if problem is None:
            return value
        kind = numbers.Integral if self.integer else numbers.Real
        wrong_kind = isinstance(value, bool) or not isinstance(value, kind)
        raise (TypeError if wrong_kind else ValueError)(problem)


#: Worker processes of a sweep, a figure or a fit (1: in this process).
JOBS = Range(1, 4096)
#: Runs advanced together (``--batch``; :func:`~bendoframe.scenes.runner.run_scenes`; 1: one at a time).
BATCH = Range(1, None)
#: Channel snapshots of ``plot`` / ``Result.plot``.
SNAPSHOTS = Range(2, 12)
#: X of t_X, the fraction of the way out the leading meniscus sets out from (the paper's 0.7).
PROGRESS = Range(0.0, 1.0, integer=False, open_low=True, open_high=True)
#: A time of the run (its range is the run's own: :meth:`Result.wall` says it).
TIME = Range(-math.inf, None, integer=False)


def check_path(value: Any, name: str, optional: bool = False) -> Any:
    """``value`` if it is a path (``str`` or ``os.PathLike``; ``None`` when ``optional``), else TypeError."""
    if (value is None and optional) or isinstance(value, (str, os.PathLike)):
        return value
    raise TypeError(f"{name} must be a path (str or pathlib.Path), not {type(value).__name__}")


def check_overrides(value: Any, name: str = "overrides") -> list[str]:
    """``--set``-style overrides: a sequence of ``"key=value"`` strings, not one string."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise TypeError(f"{name} must be a list of 'key=value' strings, e.g. ['drop.volume=0.1'], "
                        f"not {type(value).__name__}")
    for item in value:
        if not isinstance(item, str):
            raise TypeError(f"{name} must hold 'key=value' strings, not {type(item).__name__} {item!r:.40}")
    return list(value)


def check_mapping(value: Any, name: str, optional: bool = True,
                  example: str = "{'drop.volume': 0.1}") -> Mapping[str, Any]:
    """A mapping with string keys (``None`` when ``optional``: an empty one), else TypeError."""
    if value is None and optional:
        return {}
    if not isinstance(value, Mapping):
        raise TypeError(f"{name} must be a mapping with string keys, e.g. {example}, not {type(value).__name__}")
    for key in value:
        if not isinstance(key, str):
            raise TypeError(f"{name}: a key is a field name (str), not {type(key).__name__} {key!r:.40}")
    return value


def check_choice(value: Any, name: str, choices: Sequence[str]) -> str:
    """``value`` if it is one of ``choices``, else TypeError (not a str) or ValueError."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {', '.join(map(repr, choices))}, not {type(value).__name__}")
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))} (got {value!r:.40})")
    return value
