"""``bendoframe plugins [NAME]``: parameters with defaults and help; one plugin in full."""

from __future__ import annotations

import tomllib

import pytest

from bendoframe import validate
from bendoframe.cli import main
from bendoframe.host.manager import default_plugins

REGISTERED = [
    (kind, name) for kind, reg in default_plugins().registries.items() for name in reg.names()
]


def test_the_list_shows_every_parameter_with_default_and_help(capsys) -> None:
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    for kind, name in REGISTERED:
        cls = default_plugins()[kind].get(name)
        assert name in out
        for field, info in cls.Params.model_fields.items():
            shown = "required" if info.is_required() else f"= {info.default!r}"
            assert f"{field}: " in out and shown in out and info.description in out


def test_one_plugin_in_full(capsys) -> None:
    assert main(["plugins", "finite-volume"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("finite-volume (discretiser)")
    assert "boundary_flux: Literal['paper', 'conservative'] = 'paper'" in out
    assert '[numerics]\n  discretiser = "finite-volume"' in out


def test_bounds_and_required_fields_are_shown(capsys) -> None:
    if "linear-taper" not in default_plugins()["geometry"]:
        pytest.skip("linear-taper is not installed")
    assert main(["plugins", "linear-taper"]) == 0
    out = capsys.readouterr().out
    assert "alpha: float required" in out and "> -1" in out


def test_unknown_name_exits_2_and_lists_what_exists(capsys) -> None:
    assert main(["plugins", "no-such-plugin"]) == 2
    err = capsys.readouterr().err
    assert "no plugin named 'no-such-plugin'" in err and "clamped-free" in err


@pytest.mark.parametrize(("kind", "name"), REGISTERED, ids=[f"{k}:{n}" for k, n in REGISTERED])
def test_the_scene_line_shown_is_a_valid_scene(kind: str, name: str, capsys) -> None:
    """Copying the shown scene lines into a scene works (when no value is left to fill in)."""
    assert main(["plugins", name]) == 0
    out = capsys.readouterr().out
    block = out.split("in a scene:\n", 1)[1].split("\n\n", 1)[0]
    if "<" in block:
        pytest.skip("a required parameter has no example to show")
    section = tomllib.loads("\n".join(line.strip() for line in block.splitlines()))
    base = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
    for key, table in section.items():
        base[key] = {**base.get(key, {}), **table}
    validate(base)
