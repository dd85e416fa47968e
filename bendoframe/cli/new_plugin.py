"""``bendoframe new-plugin KIND NAME``: write the skeleton of a third-party plugin package.

The package has a ``pyproject.toml`` registering the entry point, a module whose plugin
class raises a clear "not implemented yet" error from each method it must provide (an
observer's skeleton works as it is), and a test file that runs the standard checks of
:mod:`bendoframe.testing` on it, one test per check
(:func:`~bendoframe.testing.parametrize_with_checks`), so the author's first ``pytest``
shows exactly what is left to write. What each kind's class holds is
:mod:`bendoframe.cli.skeleton_stubs`; here are the files around it.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
from pathlib import Path

from bendoframe.cli.skeleton_stubs import STUBS, Stub
from bendoframe.host.manager import KINDS, Plugins

_NAME = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")
#: Characters of a plugin name: it becomes a distribution, a package and a class name
#: (``bendoframe-NAME``, ``bendoframe_NAME``), each far below a file name's 255 bytes.
MAX_NAME = 64


def register(subparsers) -> None:
    p = subparsers.add_parser("new-plugin", help="write the skeleton of a plugin package")
    p.add_argument("kind", choices=sorted(KINDS), help="what the plugin adds")
    p.add_argument(
        "name", help="its registry name: lower-case words joined by '-', e.g. spring-support"
    )
    p.add_argument(
        "--dir", default=".", help="where to create the package directory (default: here)"
    )
    p.set_defaults(func=main)


def names(name: str) -> tuple[str, str, str]:
    """(distribution, module, class) names for a plugin called ``name``."""
    module = "bendoframe_" + name.replace("-", "_")
    return f"bendoframe-{name}", module, "".join(part.capitalize() for part in name.split("-"))


def _imports(stub: Stub) -> str:
    """The module's imports, in one block as ruff's isort orders it inside the new package
    (all third-party there: by module name)."""
    unused = "  # noqa: F401" if stub.hint_imports else ""
    imported = sorted(
        (*stub.interfaces, "PluginParams"), key=lambda n: (not n.isupper(), n.lower())
    )
    interfaces = f"from bendoframe.interfaces import {', '.join(imported)}"
    if len(interfaces) > 100 or unused:
        interfaces = (
            f"from bendoframe.interfaces import ({unused}\n"
            + "".join(f"    {n},\n" for n in imported)
            + ")"
        )
    lines = [interfaces, "from bendoframe.interfaces.hookspecs import hookimpl",
             "from pydantic import Field  # noqa: F401  (for parameters)"]
    lines += [stub.extra] if stub.extra else []
    header = f"import numpy as np{unused}\n" if stub.numpy else ""
    return header + "\n".join(sorted(lines, key=lambda line: line.split()[1])) + "\n"


def _stub_method(kind: str, name: str, stub: Stub) -> str:
    """The one method the author writes, raising a "not implemented yet" error that says where."""
    module = names(name)[1]
    method = stub.signature.split("(", 1)[0]
    summary, _, details = stub.returns.partition("\n\n")
    doc = "\n".join(
        ["        " + summary, ""] + ["        " + line for line in details.splitlines()]
    )
    return f'''
    def {stub.signature}:
        """{doc.lstrip()}
        """
        raise NotImplementedError(
            "{kind} {name!r}: {method}() is not implemented yet (edit {module}/__init__.py)"
        )
'''


def _module(kind: str, name: str) -> str:
    """The package's module: the parameters, the plugin class and the hook that registers it."""
    _, _, cls = names(name)
    stub = STUBS[kind]
    base = KINDS[kind][1].__name__
    methods = stub.body or _stub_method(kind, name, stub)
    return f'''"""The bendoframe {kind} plugin ``{name}``."""

from __future__ import annotations

{_imports(stub)}
__version__ = "0.1.0"


class {cls}Params(PluginParams):
    """The parameters a scene may give ``{name}`` (none yet).

    Add each as a field with its range, an example and its help text, e.g.
    ``stiffness: float = Field(1.0, ge=0.0, examples=[1.0], description="K = k L^3 / B")``.
    """


class {cls}({base}):
    """TODO: one line saying what this {kind} is (shown by `bendoframe plugins`)."""

    name = "{name}"
    Params = {cls}Params
{methods}

@hookimpl
def {KINDS[kind][0]}(registry):
    registry.add({cls})
'''


def _pyproject(kind: str, name: str) -> str:
    dist, module, _ = names(name)
    return f'''[build-system]
requires = ["setuptools>=64", "wheel"]
build-backend = "setuptools.build_meta"

[project]
name = "{dist}"
version = "0.1.0"
description = "A bendoframe {kind} plugin: {name}."
requires-python = ">=3.11"
dependencies = ["bendoframe"]

[project.optional-dependencies]
test = ["pytest>=8"]

# bendoframe loads the module named here and calls its @hookimpl functions.
[project.entry-points.bendoframe]
{name} = "{module}"

[tool.setuptools]
packages = ["{module}"]

[tool.ruff]
line-length = 100
'''


def _test(kind: str, name: str) -> str:
    """The package's test file: one test per standard check, and the entry point."""
    _, module, cls = names(name)
    return f'''"""The standard bendoframe plugin checks on ``{name}``, one test per check.

A failing check names itself in the test id ({name}-<check>) and says what it expected.
"""

from bendoframe.host.manager import default_plugins
from bendoframe.testing import parametrize_with_checks

from {module} import {cls}


@parametrize_with_checks([{cls}])
def test_conforms(plugin, check):
    check()


def test_is_registered_through_its_entry_point():
    """Needs the package installed: pip install -e ."""
    assert default_plugins()["{kind}"].get("{name}") is {cls}
'''


def _readme(kind: str, name: str) -> str:
    dist, module, _ = names(name)
    return f"""# {dist}

A [bendoframe](https://github.com/) {kind} plugin. Fill in `{module}/__init__.py`, then

    pip install -e .
    python -m pytest tests
    bendoframe plugins {name}
"""


def files(kind: str, name: str) -> dict[str, str]:
    """The skeleton's files, by relative path."""
    module = names(name)[1]
    return {
        "pyproject.toml": _pyproject(kind, name),
        f"{module}/__init__.py": _module(kind, name),
        f"tests/test_{module.removeprefix('bendoframe_')}.py": _test(kind, name),
        "README.md": _readme(kind, name),
    }


def create(kind: str, name: str, where: Path) -> Path:
    """Write the skeleton under ``where``; returns the package directory."""
    if kind not in STUBS:
        raise ValueError(f"KIND must be one of {', '.join(sorted(STUBS))}, got {kind!r}")
    if len(name) > MAX_NAME or not _NAME.match(name):
        raise ValueError(
            f"NAME {name[:MAX_NAME]!r}{'...' if len(name) > MAX_NAME else ''}: lower-case words joined by "
            f"'-', starting with a letter, at most {MAX_NAME} characters (e.g. spring-support)"
        )
    where = Path(where)
    if where.exists() and not where.is_dir():
        raise NotADirectoryError(f"--dir {str(where)!r} is not a directory")
    root = where / names(name)[0]
    if root.exists():
        raise FileExistsError(f"{root} already exists; choose another NAME or --dir")
    try:
        for relative, text in files(kind, name).items():
            path = root / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
    except BaseException:  # a half-written skeleton is worse than none
        shutil.rmtree(root, ignore_errors=True)
        raise
    return root


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    try:
        root = create(args.kind, args.name, Path(args.dir))
    except (ValueError, OSError) as exc:  # a bad NAME or --dir; a directory we cannot write
        message = str(exc) if isinstance(exc, (ValueError, FileExistsError, NotADirectoryError)) else (
            f"cannot write in --dir {args.dir!r}: {exc.strerror}")
        print(f"bendoframe: new-plugin: {message}", file=sys.stderr)
        return 2
    if args.name in plugins[args.kind]:
        print(
            f"note: a {args.kind} named {args.name!r} is already registered; installing this one "
            "will be refused as a duplicate",
            file=sys.stderr,
        )
    print(f"wrote {root}/ ; next: cd {root} && pip install -e . && python -m pytest tests")
    return 0
