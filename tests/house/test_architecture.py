"""The architecture, checked: the layer contract, the packaging, module sizes, capabilities.

docs/architecture.md draws the layers these tests hold the code to.
"""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from paths import ROOT

import bendoframe as bf

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())

#: One concept per module and one step per function: the limits, in lines of code (a
#: function's docstring, comments and blank lines aside).
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80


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


def _code_lines(source: list[str], node: ast.AST) -> int:
    """Lines of ``node`` that hold code: not blank, not a comment, not its docstring."""
    first, last = node.lineno, node.end_lineno
    body = getattr(node, "body", [])
    skip: set[int] = set()
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
            and isinstance(body[0].value.value, str):
        skip = set(range(body[0].lineno, body[0].end_lineno + 1))
    return sum(1 for n in range(first, last + 1)
               if n not in skip and source[n - 1].strip() and not source[n - 1].strip().startswith("#"))


def _core_files() -> list[Path]:
    return [p for d in ("bendoframe", "plugins") for p in (ROOT / d).rglob("*.py")]


def test_modules_are_small() -> None:
    """One concept per module: at most MAX_MODULE_LINES lines in bendoframe/ and plugins/."""
    sizes = {str(p.relative_to(ROOT)): len(p.read_text().splitlines()) for p in _core_files()}
    long = sorted(path for path, n in sizes.items() if n > MAX_MODULE_LINES)
    assert not long, f"over {MAX_MODULE_LINES} lines: {long}"


def test_functions_are_short() -> None:
    """One step per function: at most MAX_FUNCTION_LINES lines of code in bendoframe/ and plugins/."""
    long = []
    for path in _core_files():
        text = path.read_text()
        source = text.splitlines()
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = _code_lines(source, node)
                if n > MAX_FUNCTION_LINES:
                    long.append(f"{path.relative_to(ROOT)}:{node.name} ({n})")
    assert not long, f"over {MAX_FUNCTION_LINES} lines of code: {long}"


def test_a_discretiser_refuses_an_effect_it_cannot_carry() -> None:
    """point-force has no body-force term: a scene asking for inclination with it is refused
    before anything runs, with both names in the one-line error."""
    scene = bf.validate({
        "drop": {"volume": 0.05, "x_plus": 0.7},
        "physics": {"bendability": 5.0, "effects": [{"name": "inclination", "bond": 0.5, "angle": 10.0}]},
        "numerics": {"discretiser": "point-force"},
    })
    with pytest.raises(bf.SceneError) as refused:
        bf.run_scene(scene)
    message = str(refused.value)
    assert "point-force" in message and "inclination" in message and "\n" not in message
