"""The extras: what bendoframe.extras says each installs is what pyproject installs, every
import of an optional package goes through ``needs``, and the message reads as one line.

What each feature says when its package is missing is checked feature by feature in
tests/cli/test_missing_extras.py.
"""

from __future__ import annotations

import ast
import importlib.metadata
import pickle
import re
import tomllib

import pytest
from paths import ROOT

from bendoframe.extras import EXTRAS, OptionalDependencyError, needs, require

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
#: The extras that are tools for working on bendoframe, not features of it.
TOOLS = {"test", "docs", "bench"}


def _installs(extra: str) -> set[str]:
    """The requirements (names with their extras, no versions) pyproject's ``extra`` installs,
    its ``bendoframe[...]`` entries expanded."""
    out = set()
    for requirement in PYPROJECT["project"]["optional-dependencies"][extra]:
        name = re.match(r"[A-Za-z0-9_.\-]+(\[[a-z,]+\])?", requirement).group()
        if name.startswith("bendoframe["):
            for inner in name[len("bendoframe["):-1].split(","):
                out |= _installs(inner)
        else:
            out.add(name.lower())
    return out


@pytest.mark.parametrize("extra", sorted(set(PYPROJECT["project"]["optional-dependencies"]) - TOOLS))
def test_each_extra_installs_what_the_messages_say(extra):
    assert set(EXTRAS[extra].values()) == _installs(extra)


def test_all_is_every_feature_and_no_tool():
    features = set(PYPROJECT["project"]["optional-dependencies"]) - TOOLS - {"all"}
    assert set(EXTRAS) == features | {"all"}
    assert _installs("all") == set().union(*(_installs(e) for e in features))
    assert not _installs("all") & set().union(*(_installs(t) for t in TOOLS - {"test"}))


def test_each_import_name_is_its_requirements_package():
    """``PIL`` is pillow's, ``imageio_ffmpeg`` imageio-ffmpeg's (in this environment, which has them all)."""
    owners = importlib.metadata.packages_distributions()
    for name, requirement in EXTRAS["all"].items():
        distribution = requirement.partition("[")[0]
        wanted = {"dask[distributed]": {"dask", "distributed"}}.get(requirement, {distribution})
        assert {d.lower() for d in owners[name]} & wanted, (name, owners.get(name))


def _optional_imports_outside_needs(tree: ast.AST) -> list[int]:
    """Lines importing a package of an extra other than inside ``with needs(...)``, under
    ``if TYPE_CHECKING`` or in a ``try`` that catches ``ImportError`` (a deliberate fallback)."""
    bad = []

    def visit(node: ast.AST, covered: bool) -> None:
        if isinstance(node, ast.With):
            covered = covered or any(isinstance(i.context_expr, ast.Call)
                                     and getattr(i.context_expr.func, "id", None) == "needs" for i in node.items)
        elif isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            covered = True
        elif isinstance(node, ast.Try):
            caught = {getattr(h.type, "id", None) for h in node.handlers}
            covered = covered or bool(caught & {"ImportError", "ModuleNotFoundError"})
        elif isinstance(node, (ast.Import, ast.ImportFrom)) and not covered:
            absolute = isinstance(node, ast.Import) or node.level == 0
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
            if absolute and any(n.partition(".")[0] in EXTRAS["all"] for n in names):
                bad.append(node.lineno)
        for child in ast.iter_child_nodes(node):
            visit(child, covered)

    visit(tree, False)
    return bad


def test_every_optional_import_goes_through_needs():
    offenders = []
    for path in sorted((ROOT / "bendoframe").rglob("*.py")):
        for lineno in _optional_imports_outside_needs(ast.parse(path.read_text())):
            offenders.append(f"{path.relative_to(ROOT)}:{lineno}")
    assert offenders == []


def test_the_check_of_imports_sees_an_unguarded_one():
    code = "import pandas\nwith needs('x', 'sweep'):\n    import pyarrow\ntry:\n    import tqdm\nexcept ImportError:\n    pass\n"
    assert _optional_imports_outside_needs(ast.parse(code)) == [1]


def test_the_message_names_feature_packages_and_extra_on_one_line():
    error = OptionalDependencyError("bendoframe sweep", ["pandas", "pyarrow", "tqdm"], "sweep")
    assert str(error) == "bendoframe sweep needs pandas, pyarrow and tqdm: pip install 'bendoframe[sweep]'"
    assert isinstance(error, ImportError) and error.name == "pandas" and error.packages == ["pandas", "pyarrow", "tqdm"]
    video = OptionalDependencyError("an MP4", ["imageio_ffmpeg"], "video", instead="or write a .gif")
    assert str(video) == "an MP4 needs imageio-ffmpeg: pip install 'bendoframe[video]' (or write a .gif)"
    assert str(pickle.loads(pickle.dumps(video))) == str(video)  # from a worker process, whole


def test_needs_names_the_outer_feature_when_its_extra_installs_the_package():
    def inner():
        with needs("bendoframe.studies.sweep", "sweep"):
            raise ModuleNotFoundError("No module named 'pandas'", name="pandas")

    figure = pytest.raises(OptionalDependencyError, match=r"^bendoframe figure needs pandas: .*\[figures\]'$")
    with figure, needs("bendoframe figure", "figures"):
        inner()
    # another extra's package keeps its own feature and extra
    mp4 = pytest.raises(OptionalDependencyError, match=r"^an MP4 needs imageio-ffmpeg: .*\[video\]'")
    with mp4, needs("bendoframe animate", "plots"), needs("an MP4", "video"):
        raise ModuleNotFoundError("No module named 'imageio_ffmpeg'", name="imageio_ffmpeg")
    # a module no extra installs is not the user's environment: it passes as it is
    with pytest.raises(ModuleNotFoundError, match="bendoframe_nowhere"), needs("bendoframe plot", "plots"):
        import bendoframe_nowhere  # noqa: F401


def test_require_names_every_missing_package_without_importing(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pyarrow", None)
    monkeypatch.setitem(sys.modules, "tqdm", None)
    with pytest.raises(OptionalDependencyError, match=r"^bendoframe sweep needs pyarrow and tqdm: "):
        require("bendoframe sweep", "pandas", "pyarrow", "tqdm", extra="sweep")
    require("bendoframe sweep", "pandas", extra="sweep")  # there: nothing raised
    with pytest.raises(ValueError, match="does not install"):
        require("x", "emcee", extra="sweep")
