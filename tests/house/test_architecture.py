"""The architecture, checked: the layer contract, the packaging, module sizes, capabilities.

docs/architecture.md draws the layers these tests hold the code to.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import bendoframe as bf
from paths import ROOT

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())

#: Modules allowed past ~300 lines, each with why (one concept that has not been split yet).
LONG_MODULES = {
    # the scheme's right-hand side, ghosts, profile and pinning hooks: one state layout
    "plugins/finite_volume/system.py": "one scheme's system, its parts share the ghost layout",
    "plugins/spectral_pressure/system.py": "one scheme's system, its parts share the Galerkin maps",
    "bendoframe/studies/convergence/studies.py": "the study driver and its skip/timeout rules",
    "bendoframe/studies/trapping/quasi_static.py": "the rest states of a pinned drop: one linear problem and its scans",
}
MAX_LINES = 300


def test_import_contracts_hold() -> None:
    """``lint-imports``: the layers of pyproject's [tool.importlinter] and the plugin rules."""
    pytest.importorskip("importlinter")
    exe = shutil.which("lint-imports", path=str(Path(sys.executable).parent)) or shutil.which("lint-imports")
    if exe is None:
        pytest.skip("import-linter's lint-imports is not on the path")
    out = subprocess.run([exe], cwd=ROOT, capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "0 broken" in out.stdout


def test_no_top_level_plugins_module_is_installed(tmp_path: Path) -> None:
    """The built-ins install as ``bendoframe_plugins``; nothing importable is called ``plugins``
    (checked from outside the repository, where its folder ``plugins/`` is not on the path)."""
    code = (
        "import importlib.util as u; "
        "print(u.find_spec('plugins') is None, u.find_spec('bendoframe_plugins') is not None)"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                         check=True)
    assert out.stdout.split() == ["True", "True"]


def test_every_package_folder_is_listed_for_setuptools() -> None:
    """pyproject lists its packages (the built-ins' name differs from their folder's), so a
    folder added on disk and not there would be missing from an install."""
    listed = set(PYPROJECT["tool"]["setuptools"]["packages"])
    assert PYPROJECT["tool"]["setuptools"]["package-dir"] == {"bendoframe_plugins": "plugins"}
    on_disk = set()
    for top, name in (("bendoframe", "bendoframe"), ("plugins", "bendoframe_plugins")):
        for init in (ROOT / top).rglob("__init__.py"):
            parts = init.parent.relative_to(ROOT / top).parts
            on_disk.add(".".join((name, *parts)))
    assert on_disk == listed


def _python_files() -> list[Path]:
    return [p for d in ("bendoframe", "plugins", "tests", "docs")
            for p in (ROOT / d).rglob("*.py")]


def test_no_file_imports_scipys_private_integrators() -> None:
    private = re.compile(r"^\s*(from|import)\s+scipy\.integrate\._ivp", re.MULTILINE)
    offenders = [str(p.relative_to(ROOT)) for p in _python_files() if private.search(p.read_text())]
    assert offenders == []


def test_modules_are_small() -> None:
    """One concept per module, most under ~300 lines; the exceptions are listed with why."""
    sizes = {str(p.relative_to(ROOT)): len(p.read_text().splitlines())
             for d in ("bendoframe", "plugins") for p in (ROOT / d).rglob("*.py")}
    long = {path for path, n in sizes.items() if n > MAX_LINES}
    assert long <= set(LONG_MODULES), f"over {MAX_LINES} lines: {sorted(long - set(LONG_MODULES))}"
    stale = {path for path in LONG_MODULES if sizes.get(path, 0) <= MAX_LINES}
    assert not stale, f"no longer long, remove from LONG_MODULES: {sorted(stale)}"


def test_a_discretiser_refuses_an_effect_it_cannot_carry() -> None:
    """point-force has no body-force term: a scene asking for inclination with it is refused
    before anything runs, with both names in the one-line error."""
    scene = bf.validate({
        "drop": {"volume": 0.05, "x_plus": 0.7},
        "physics": {"bendability": 5.0, "effects": [{"name": "inclination", "bond": 0.5, "angle": 10.0}]},
        "numerics": {"discretiser": "point-force", "cells": 1},
    })
    with pytest.raises(bf.SceneError) as refused:
        bf.run_scene(scene)
    message = str(refused.value)
    assert "point-force" in message and "inclination" in message and "\n" not in message
