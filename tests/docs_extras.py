"""Run a page's code with exactly the extras its text has named installed.

A reader installs what a page tells them to, when it tells them. So a block may import an
optional package only once the page's text, up to the end of that block, has named an
extra that installs it, as a pip line does: ``pip install 'bendoframe[plots]'`` or
``pip install -e ".[plots,sweep]"`` (``all`` names every feature; the tools' extras,
``test``, ``docs`` and ``bench``, are for working on bendoframe and grant nothing). Every
other optional package (:data:`bendoframe.extras.EXTRAS`) is hidden, as if not installed,
with ``sys.modules[name] = None``, so a block that draws without saying so fails.

:func:`run_hiding` runs one page so, in a child forked from the sweep's fork server
(bendoframe and its plugins imported, no optional package): a fork, not a fresh
interpreter, per page.
"""

from __future__ import annotations

import importlib.metadata
import re
from functools import cache
from pathlib import Path

from packaging.requirements import Requirement

from bendoframe.extras import EXTRAS

#: ``bendoframe[a,b]`` or ``.[a,b]``, as a pip line names extras
_NAMED = re.compile(r"(?:bendoframe|\.)\[([a-z,\s]+)\]")
FEATURES = set(EXTRAS) - {"all"}


def named_extras(text: str) -> set[str]:
    """The feature extras ``text`` names (``all``: every one)."""
    found = {extra.strip() for m in _NAMED.finditer(text) for extra in m.group(1).split(",")}
    return set(FEATURES) if "all" in found else found & FEATURES


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _closure(requirement: str, seen: set[str]) -> set[str]:
    """The distributions ``requirement`` installs, its dependencies' too (those installed here)."""
    req = Requirement(requirement)
    name = _canonical(req.name)
    if name in seen:
        return seen
    seen.add(name)
    try:
        dependencies = importlib.metadata.requires(req.name) or []
    except importlib.metadata.PackageNotFoundError:
        return seen
    for text in dependencies:
        dependency = Requirement(text)
        if dependency.marker is None or any(dependency.marker.evaluate({"extra": e}) for e in req.extras or {""}):
            _closure(text, seen)
    return seen


@cache
def importable(extras: frozenset[str]) -> frozenset[str]:
    """The optional packages (top-level import names) that installing ``extras`` brings: their
    own and those their dependencies need (matplotlib brings pillow, ``PIL``)."""
    distributions: set[str] = set()
    for extra in extras:
        for requirement in set(EXTRAS[extra].values()):
            _closure(requirement, distributions)
    owners = importlib.metadata.packages_distributions()
    return frozenset(name for name in EXTRAS["all"]
                     if {_canonical(d) for d in owners.get(name, [])} & distributions)


def run_hiding(page: str, with_slow: bool, cwd: str) -> str | None:
    """Run ``page`` (:func:`docs_harness.run_page`) in ``cwd`` with each optional package
    hidden until the text names an extra that installs it; the traceback of what failed,
    or ``None``. Call in a fresh child process: it hides packages for good."""
    import os
    import sys
    import traceback

    import numpy as np
    from docs_harness import run_page

    optional = set(EXTRAS["all"])
    loaded = sorted(m for m, module in sys.modules.items() if module is not None and m.split(".")[0] in optional)
    if loaded:
        return f"the child started with optional packages imported: {loaded}"
    os.chdir(cwd)
    os.environ["MPLBACKEND"] = "Agg"
    for name in optional:
        sys.modules[name] = None  # `import name` fails as for a package that is not installed

    def grant(text: str) -> None:
        for name in importable(frozenset(named_extras(text))):
            if name in sys.modules and sys.modules[name] is None:
                del sys.modules[name]

    np.seterr(divide="raise", over="raise", invalid="raise", under="ignore")  # as tests/conftest.py
    try:
        run_page(Path(page), with_slow, before_block=grant)
    except BaseException:  # noqa: BLE001 - the child reports whatever the page raised
        return traceback.format_exc()
    return None
