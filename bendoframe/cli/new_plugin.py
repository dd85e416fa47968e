"""``bendoframe new-plugin KIND NAME``: write the skeleton of a third-party plugin package.

The package has a ``pyproject.toml`` registering the entry point, a module whose plugin
class raises a clear "not implemented yet" error from each method it must provide, and a
test file that runs the standard checks of :mod:`bendoframe.testing` on it, so the
author's first ``pytest`` shows exactly what is left to write.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

from bendoframe.host.manager import KINDS, Plugins
from bendoframe.interfaces.effect import TERMS

_NAME = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")
#: Characters of a plugin name: it becomes a distribution, a package and a class name
#: (``bendoframe-NAME``, ``bendoframe_NAME``), each far below a file name's 255 bytes.
MAX_NAME = 64


@dataclass(frozen=True)
class Stub:
    """A kind's skeleton: what it imports, the method to write and what that returns."""

    interfaces: tuple[str, ...]
    signature: str
    returns: str
    numpy: bool = False
    extra: str = ""
    #: The imports are there for the author's first lines (the stub does not use them).
    hint_imports: bool = False


STUBS = {
    "support": Stub(
        (
            "DEFLECTION",
            "MOMENT",
            "SHEAR",
            "SLOPE",
            "BeamSupport",
            "EndConditions",
            "SupportConditions",
        ),
        "conditions(self) -> SupportConditions",
        "Two linear conditions on (w, w_x, w_xx, w_xxx) at x = 0 and two at x = 1.\n\n"
        "The paper's strip (supplement eq. E:BC_base) is\n"
        "SupportConditions(at_0=EndConditions(np.array([DEFLECTION, SLOPE])),\n"
        "                  at_1=EndConditions(np.array([MOMENT, SHEAR]))).",
        numpy=True,
        hint_imports=True,
    ),
    "wetting": Stub(
        ("MeniscusState", "WettingLaw"),
        "pressure(self, state: MeniscusState) -> float",
        "The dimensionless pressure w_xxxx just inside the drop at this meniscus.\n\n"
        "Units B H0 / L^4; equal, constant angles give -state.bendability / state.h\n"
        "(supplement eq. E:BC_pressure). state.h may be complex (complex-step Jacobian).",
    ),
    "geometry": Stub(
        ("Geometry",),
        "h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray",
        "The derivative-th x-derivative (0..5) of the undeformed half-gap h0(x).\n\n"
        "Scaled with H0, shaped like x, defined a little beyond 0 <= x <= 1 and\n"
        "holomorphic in x (complex-step Jacobian).",
        numpy=True,
    ),
    "discretiser": Stub(
        ("Discretiser", "SemiDiscreteSystem"),
        "build(self, model: Model, cells: int) -> SemiDiscreteSystem",
        "An ODE system dy/dt = f(t, y) for the model, `cells` degrees of freedom in the drop.\n\n"
        'See bendoframe.interfaces.discretiser and the supplement, "Numerical solution".',
        extra="from bendoframe.interfaces.model import Model",
    ),
    "effect": Stub(
        ("Effect",),
        "body_force(self, state: DropState, x: np.ndarray) -> np.ndarray",
        "The body-force pressure gradient G at positions x in the drop.\n\n"
        "It enters the flux as q = -h^3 (p_x - G) / (3 |nu|). An effect may provide any of\n"
        f"{', '.join(TERMS)}; replace this method if yours provides another.",
        numpy=True,
        extra="from bendoframe.interfaces.effect import DropState",
    ),
}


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


def files(kind: str, name: str) -> dict[str, str]:
    """The skeleton's files, by relative path."""
    dist, module, cls = names(name)
    stub = STUBS[kind]
    method = stub.signature.split("(", 1)[0]
    base = KINDS[kind][1].__name__
    # One block, as ruff's isort orders it inside the new package (all third-party there).
    unused = "  # noqa: F401" if stub.hint_imports else ""
    header = f"import numpy as np{unused}\n" if stub.numpy else ""
    header += "from bendoframe.interfaces.hookspecs import hookimpl\n"
    imported = sorted(
        (*stub.interfaces, "PluginParams"), key=lambda n: (not n.isupper(), n.lower())
    )
    one_line = f"from bendoframe.interfaces import {', '.join(imported)}"
    if len(one_line) > 100 or unused:
        one_line = (
            f"from bendoframe.interfaces import ({unused}\n"
            + "".join(f"    {n},\n" for n in imported)
            + ")"
        )
    header += one_line + "\n" + (stub.extra + "\n" if stub.extra else "")
    header += "from pydantic import Field  # noqa: F401  (for parameters)\n"
    summary, _, details = stub.returns.partition("\n\n")
    doc = "\n".join(
        ["        " + summary, ""] + ["        " + line for line in details.splitlines()]
    )
    code = f'''"""The bendoframe {kind} plugin ``{name}``."""

from __future__ import annotations

{header}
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

    def {stub.signature}:
        """{doc.lstrip()}
        """
        raise NotImplementedError(
            "{kind} {name!r}: {method}() is not implemented yet (edit {module}/__init__.py)"
        )


@hookimpl
def {KINDS[kind][0]}(registry):
    registry.add({cls})
'''
    pyproject = f'''[build-system]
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
    test = f'''"""The standard bendoframe plugin checks, run on ``{name}``."""

from bendoframe.host.manager import default_plugins
from bendoframe.testing import check_plugin

from {module} import {cls}


def test_conforms_to_the_standard_checks():
    check_plugin("{kind}", {cls})


def test_is_registered_through_its_entry_point():
    """Needs the package installed: pip install -e ."""
    assert default_plugins()["{kind}"].get("{name}") is {cls}
'''
    readme = f"""# {dist}

A [bendoframe](https://github.com/) {kind} plugin. Fill in `{module}/__init__.py`, then

    pip install -e .
    python -m pytest tests
    bendoframe plugins {name}
"""
    return {
        "pyproject.toml": pyproject,
        f"{module}/__init__.py": code,
        f"tests/test_{module.removeprefix('bendoframe_')}.py": test,
        "README.md": readme,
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
