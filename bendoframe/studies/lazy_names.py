"""A package's names loaded on first use, so that importing the package costs nothing.

A package whose parts need optional packages (pandas for a sweep's table, tqdm for a
convergence study's progress) lists each public name and its submodule, and takes its
module ``__getattr__`` from :func:`lazy_getattr`: ``import bendoframe.studies.sweep`` then
imports none of them, and a name's first use imports only its own submodule.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from importlib import import_module
from typing import Any


def lazy_getattr(package: str, names: dict[str, str]) -> Callable[[str], Any]:
    """The ``__getattr__`` of ``package`` that imports each of ``names`` (name -> relative
    submodule, ``".store"``) on first use and keeps it, so that later look-ups find it
    without coming here."""

    def __getattr__(name: str) -> Any:
        if name in names:
            value = getattr(import_module(names[name], package), name)
            setattr(sys.modules[package], name, value)
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__
