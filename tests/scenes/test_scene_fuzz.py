"""Hypothesis-generated invalid scenes: always a SceneError naming the field, never a run.

Each example starts from a valid scene (drawn too) and breaks it one way: a wrong type,
a number out of its range or not finite, an unknown plugin, an unknown key, a missing
field, or a drop that does not fit between the clamp and x_+(0). Validation must raise
:class:`bendoframe.SceneError` whose message names the broken field, and no other
exception; reading the same scene from a file and running it must fail the same way
before the integrator is ever called.
"""

from __future__ import annotations

import copy
import json
import math
from typing import Any

import pytest
from hypothesis import given, note, settings
from hypothesis import strategies as st

import bendoframe as bf
import bendoframe.scenes.runner as run_module
from bendoframe.host.manager import default_plugins
from bendoframe.interfaces.discretiser import POSITION_MARGIN
from bendoframe.scenes.drops import Drop

# -- valid scenes -----------------------------------------------------------------------


@st.composite
def valid_scenes(draw) -> dict[str, Any]:
    """A scene that validates: the paper's model with drawn numbers."""
    rtol, atol = draw(st.floats(1e-10, 1e-3)), draw(st.floats(1e-14, 1e-6))
    # a drop the tolerances resolve: POSITION_MARGIN times the error allowed a meniscus position
    volume = draw(st.floats(max(0.01, POSITION_MARGIN * (rtol + atol)), 0.6))
    x_plus = draw(st.floats(volume + 1e-3, 1.0))
    return {
        "channel": {"support": draw(st.sampled_from(["clamped-free", "clamped-clamped"]))},
        "drop": {"volume": volume, "x_plus": x_plus},
        "physics": {"bendability": draw(st.floats(-50.0, 50.0)), "wetting": "equal-angles"},
        "numerics": {
            "discretiser": {"name": "finite-volume", "cells": draw(st.integers(8, 400))},
            "method": draw(st.sampled_from(["BDF", "Radau"])),
            "rtol": rtol,
            "atol": atol,
        },
        "run": {"t_end": draw(st.floats(1e-3, 1e4)), "touch_gap": draw(st.floats(1e-6, 0.5))},
    }


def test_the_generator_of_valid_scenes_is_valid():
    """The base scenes themselves validate (else every mutation test would be vacuous)."""

    @given(valid_scenes())
    def check(scene):
        note(json.dumps(scene))
        bf.validate(scene)

    check()


# -- ways to break a scene: (section, key, bad value, text the message must contain) ------

#: Values of the wrong type for a number. Booleans are not here: pydantic's lax mode reads
#: true as 1 (see test_booleans_are_not_numbers); numeric strings such as "30" are valid on
#: purpose, since ``--set`` overrides arrive as text.
not_numbers = st.one_of(
    st.lists(st.integers(), max_size=2),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
    st.text(alphabet="abcxyz_ -", min_size=1, max_size=6),
    st.none(),
)
non_finite = st.sampled_from([math.nan, math.inf, -math.inf])

#: (section, key) -> values outside the field's documented range
out_of_range = {
    ("drop", "volume"): st.one_of(st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
                                  st.floats(min_value=1.0, exclude_min=True, allow_nan=False, allow_infinity=False)),
    ("drop", "x_plus"): st.one_of(st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
                                  st.floats(min_value=1.0, exclude_min=True, allow_nan=False, allow_infinity=False)),
    ("numerics", "rtol"): st.one_of(st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
                                    st.floats(min_value=1.0, allow_nan=False, allow_infinity=False)),
    ("numerics", "atol"): st.one_of(st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
                                    st.floats(min_value=1.0, allow_nan=False, allow_infinity=False)),
    ("numerics", "max_steps"): st.one_of(st.integers(max_value=0), st.integers(min_value=10**9 + 1)),
    ("run", "t_end"): st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
    ("run", "touch_gap"): st.one_of(st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
                                    st.floats(min_value=1.0, allow_nan=False, allow_infinity=False)),
    ("run", "profiles"): st.integers(max_value=-1),
    ("run", "profile_points"): st.one_of(st.integers(max_value=1), st.integers(min_value=100_001)),
}
numeric_fields = sorted(out_of_range) + [("physics", "bendability")]
#: Numeric fields whose null means "the discretiser's default".
NULLABLE = {("numerics", "rtol"), ("numerics", "atol")}
#: The scheme's resolution, a parameter of the discretiser's table: outside finite volume's 8..2000.
out_of_range_cells = st.one_of(st.integers(max_value=7), st.integers(min_value=2001))
plugin_fields = {
    ("channel", "support"): "support",
    ("channel", "geometry"): "geometry",
    ("physics", "wetting"): "wetting",
    ("numerics", "discretiser"): "discretiser",
}


def unknown_name(kind: str) -> st.SearchStrategy[str]:
    """A plugin name nobody registered for ``kind``."""
    registered = set(default_plugins()[kind].names())
    return st.text(min_size=1, max_size=12).filter(lambda s: s not in registered)


@st.composite
def broken_scenes(draw) -> tuple[dict[str, Any], str]:
    """A valid scene broken in one way, and the field name its error must contain."""
    scene = draw(valid_scenes())
    how = draw(st.sampled_from(
        ["wrong type", "out of range", "resolution out of range", "not finite", "unknown plugin", "unknown effect",
         "bad plugin parameter", "unknown key", "unknown section", "missing", "section type",
         "does not fit"]
    ))
    if how == "wrong type":
        section, key = draw(st.sampled_from(numeric_fields))
        # null is a value of rtol and atol (the scheme's default), not a wrong type there
        scene[section][key] = draw(not_numbers.filter(lambda v: v is not None or (section, key) not in NULLABLE))
        return scene, f"{section}.{key}"
    if how == "out of range":
        section, key = draw(st.sampled_from(sorted(out_of_range)))
        scene[section][key] = draw(out_of_range[(section, key)])
        if (section, key) in {("drop", "volume"), ("drop", "x_plus")}:
            # either the field's own range or the fit x_-(0) = x_+(0) - V >= 0 is reported;
            # both messages name the field
            return scene, f"drop.{key}"
        return scene, f"{section}.{key}"
    if how == "resolution out of range":
        scene["numerics"]["discretiser"]["cells"] = draw(out_of_range_cells)
        return scene, "numerics.discretiser.cells"
    if how == "not finite":
        section, key = draw(st.sampled_from(numeric_fields))
        scene[section][key] = draw(non_finite)
        return scene, f"{section}.{key}"
    if how == "unknown plugin":
        section, key = draw(st.sampled_from(sorted(plugin_fields)))
        name = draw(unknown_name(plugin_fields[(section, key)]))
        scene[section][key] = draw(st.sampled_from([name, {"name": name}]))
        return scene, f"{section}.{key}"
    if how == "unknown effect":
        scene["physics"]["effects"] = [draw(unknown_name("effect"))]
        return scene, "physics.effects"
    if how == "bad plugin parameter":
        section, key = draw(st.sampled_from(sorted(plugin_fields)))
        name = scene[section].get(key) or {
            ("channel", "geometry"): "parallel", ("numerics", "discretiser"): "finite-volume"
        }[(section, key)]
        param = draw(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=8)
                     .filter(lambda s: s not in {"name", "boundary_flux", "cells"}))
        scene[section][key] = {"name": name, param: draw(st.integers())}
        return scene, f"{section}.{key}"
    if how == "unknown key":
        section = draw(st.sampled_from(["channel", "drop", "physics", "numerics", "run"]))
        key = draw(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=10)
                   .filter(lambda k: k not in scene[section] and k not in _FIELDS[section]))
        scene[section][key] = draw(st.integers())
        return scene, f"{section}.{key}"
    if how == "unknown section":
        key = draw(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=10)
                   .filter(lambda k: k not in _FIELDS and k != "laboratory"))
        scene[key] = {}
        return scene, key
    if how == "missing":
        which = draw(st.sampled_from(["drop", "drop.x_plus", "drop.volume", "physics.bendability"]))
        if which == "drop":
            del scene["drop"]
        else:
            section, key = which.split(".")
            del scene[section][key]
        return scene, which
    if how == "section type":
        section = draw(st.sampled_from(["channel", "drop", "physics", "numerics", "run"]))
        scene[section] = draw(st.one_of(st.integers(), st.text(max_size=5), st.lists(st.integers(), max_size=2)))
        return scene, section
    # does not fit: x_-(0) = x_+(0) - V < 0
    volume = scene["drop"]["volume"]
    scene["drop"]["x_plus"] = draw(st.floats(volume * 0.01, volume * 0.99))
    return scene, "x_-(0)"


_FIELDS = {
    name: set(model.model_fields)
    for name, model in {
        "channel": bf.Scene.model_fields["channel"].annotation,
        "drop": Drop,
        "physics": bf.Scene.model_fields["physics"].annotation,
        "numerics": bf.Scene.model_fields["numerics"].annotation,
        "run": bf.Scene.model_fields["run"].annotation,
    }.items()
}


#: Validation is cheap (~1 ms), so the fuzz tests draw five times the profile's count
#: (125 in ci, 2000 in thorough).
FUZZ = settings(max_examples=5 * settings.default.max_examples)


@FUZZ
@given(broken_scenes())
def test_an_invalid_scene_is_a_scene_error_naming_the_field(case):
    scene, field = case
    note(f"scene: {scene!r}\nfield: {field}")
    with pytest.raises(bf.SceneError) as err:
        bf.validate(copy.deepcopy(scene))
    assert field in str(err.value), f"the message does not name {field!r}:\n{err.value}"


@FUZZ
@given(case=broken_scenes())
def test_an_invalid_scene_file_never_runs(tmp_path_factory, monkeypatch_session, case):
    """Through the file reader and ``run_file``: the error comes before any integration."""
    scene, field = case
    try:
        text = json.dumps(scene, allow_nan=True)
    except (TypeError, ValueError):  # a value JSON cannot hold: the mapping test covers it
        return
    note(f"scene file: {text}")
    path = tmp_path_factory.mktemp("fuzz") / "scene.json"
    path.write_text(text)
    with pytest.raises(bf.SceneError) as err:
        bf.run_file(path)
    assert field in str(err.value), f"the message does not name {field!r}:\n{err.value}"


@pytest.fixture(scope="module")
def monkeypatch_session():
    """``run.integrate`` replaced by a trap: an invalid scene must never reach it."""

    def trap(*args, **kwargs):
        raise AssertionError("an invalid scene reached the integrator")

    patch = pytest.MonkeyPatch()
    patch.setattr(run_module, "integrate", trap)
    yield patch
    patch.undo()


def test_booleans_are_not_numbers():
    """``degree = true`` or ``volume = true`` is almost surely a typo, not 1."""
    with pytest.raises(bf.SceneError, match="drop.volume"):
        bf.validate({"drop": {"volume": True, "x_plus": 1.0}, "physics": {"bendability": 5.0}})
    with pytest.raises(bf.SceneError, match="numerics.discretiser.degree"):
        bf.validate({"drop": {"volume": 0.3, "x_plus": 1.0}, "physics": {"bendability": 5.0},
                     "numerics": {"discretiser": {"degree": True}}})
