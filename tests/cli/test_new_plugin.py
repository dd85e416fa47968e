"""``bendoframe new-plugin KIND NAME``: the skeleton registers, fails clearly, and is real."""

from __future__ import annotations

import importlib
import importlib.util
import tomllib
from pathlib import Path

import pytest

from bendoframe import testing
from bendoframe.cli import main
from bendoframe.cli.new_plugin import names
from bendoframe.cli.skeleton_stubs import STUBS
from bendoframe.host.manager import KINDS, collect, new_manager


def make(kind: str, name: str, where: Path) -> Path:
    assert main(["new-plugin", kind, name, "--dir", str(where)]) == 0
    return where / names(name)[0]


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_skeleton_registers_and_says_what_is_missing(
    kind: str, tmp_path: Path, monkeypatch
) -> None:
    name = f"trial-{kind}"
    root = make(kind, name, tmp_path)
    dist, module_name, _ = names(name)
    project = tomllib.loads((root / "pyproject.toml").read_text())
    assert project["project"]["name"] == dist
    assert project["project"]["entry-points"]["bendoframe"] == {name: module_name}
    monkeypatch.syspath_prepend(str(root))
    module = importlib.import_module(module_name)
    registry = collect(new_manager([module], entry_points=False))[kind]
    cls = registry.get(name)
    cls()  # every abstract method of the base has a stub, so the class can be built
    # Plugin is an ABC: the same class without its stub cannot be built (an effect's terms
    # are optional, so its base has no abstract method).
    base = KINDS[kind][1]
    method = STUBS[kind].signature.split("(")[0]
    if kind != "effect":
        assert method in base.__abstractmethods__
        stubless = type(cls.__name__, (base,), {"name": name, "Params": cls.Params})
        with pytest.raises(TypeError, match=method):
            stubless()
    testing.check_params(kind, cls)  # the skeleton's parameters already conform
    if kind == "observer":  # a working observer: it counts steps and keeps the furthest front
        testing.check_plugin(kind, cls)
        return
    with pytest.raises(NotImplementedError, match="not implemented yet"):
        testing.check_plugin(kind, cls)


def test_every_kind_has_a_stub() -> None:
    assert set(STUBS) == set(KINDS)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["new-plugin", "support", "Bad_Name"], "NAME 'Bad_Name'"),
        (["new-plugin", "support", "9lives"], "NAME '9lives'"),
    ],
)
def test_bad_names_are_refused(args: list[str], message: str, tmp_path: Path, capsys) -> None:
    assert main([*args, "--dir", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_an_existing_directory_is_not_overwritten(tmp_path: Path, capsys) -> None:
    root = make("geometry", "twice", tmp_path)
    marker = root / "README.md"
    marker.write_text("mine")
    assert main(["new-plugin", "geometry", "twice", "--dir", str(tmp_path)]) == 2
    assert "already exists" in capsys.readouterr().err
    assert marker.read_text() == "mine"


def generated_checks(root: Path, module: str) -> tuple[list, list[str]]:
    """The (plugin, check) pairs and the test ids of a skeleton's generated conformance test."""
    spec = importlib.util.spec_from_file_location("generated_test", root / "tests" / f"test_{module}.py")
    generated = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generated)
    (mark,) = [m for m in generated.test_conforms.pytestmark if m.name == "parametrize"]
    return mark.args[1], mark.kwargs["ids"]


def test_filled_in_skeleton_passes_its_own_test(tmp_path: Path, monkeypatch) -> None:
    """Replace the stub with the paper's conditions: the generated test, one id per check, passes."""
    root = make("support", "filled", tmp_path)
    code = root / "bendoframe_filled" / "__init__.py"
    text = code.read_text()
    start = text.index("        raise NotImplementedError(")
    end = text.index("\n\n\n@hookimpl")
    code.write_text(
        text[:start] + "        return SupportConditions(\n"
        "            at_0=EndConditions(np.array([DEFLECTION, SLOPE])),\n"
        "            at_1=EndConditions(np.array([MOMENT, SHEAR])),\n"
        "        )" + text[end:]
    )
    monkeypatch.syspath_prepend(str(root))
    pairs, ids = generated_checks(root, "filled")
    assert "filled-leaves_by_a_free_end" in ids and "filled-keeps_its_volume" in ids
    assert len(ids) == len(set(ids)) == len(pairs)
    for _, check in pairs:
        check()  # raised NotImplementedError before


def test_the_observer_skeleton_reports_a_value(tmp_path: Path, monkeypatch) -> None:
    """The observer's skeleton works as it is: its generated checks pass and its value is real."""
    root = make("observer", "furthest-front", tmp_path)
    monkeypatch.syspath_prepend(str(root))
    pairs, ids = generated_checks(root, "furthest_front")
    assert "furthest-front-gives_a_json_value" in ids
    for _, check in pairs:
        check()
    cls = pairs[0][0]
    result = observed_value(cls)
    assert result["steps"] > 0 and 0.7 < result["x_plus"] <= 1.0 and result["t"] > 0.0


def observed_value(cls) -> dict:
    """The observer's value after the reference drop runs to the free end."""
    from bendoframe.host.manager import default_plugins
    from bendoframe.solver.integrate import integrate
    from bendoframe.solver.settings import RunSettings

    observer = cls()
    system = default_plugins()["discretiser"].create("spectral-pressure").build(testing.reference_model())
    integrate(system, RunSettings(t_end=10.0, method="Radau", rtol=1e-5, atol=1e-8), observers=[observer])
    return observer.value()
