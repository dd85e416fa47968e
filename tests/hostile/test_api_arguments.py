"""The Python API checks its arguments as the command line does: a value of the wrong kind
raises TypeError, one out of range ValueError, each naming the argument, before anything
runs; never an AttributeError from deep inside. The limits are the command line's own
(:mod:`bendoframe.results.arguments`)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.results.arguments import JOBS, PROGRESS, SNAPSHOTS

SCENE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
         "run": {"t_end": 1e-4, "profiles": 2}}
#: Anything a caller might pass by mistake: every kind of Python value, nested.
SCALARS = st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8) | st.binary(max_size=4)
ANYTHING = st.recursive(
    SCALARS,
    lambda inner: st.lists(inner, max_size=3) | st.tuples(inner) | st.dictionaries(SCALARS, inner, max_size=2),
    max_leaves=6,
)


@pytest.fixture(scope="module")
def result() -> bf.Result:
    return bf.run(SCENE)


def _raises_naming(call, name: str) -> None:
    """``call()`` raises TypeError or ValueError (SceneError is one) whose message names ``name``,
    or returns; nothing else escapes."""
    try:
        call()
    except (TypeError, ValueError) as exc:
        if type(exc) in (TypeError, ValueError):  # ours; a SceneError names the scene's fields
            assert name in str(exc), (name, str(exc))


@given(value=ANYTHING)
def test_run_overrides_of_any_kind(value):
    _raises_naming(lambda: bf.run(SCENE, value), "overrides")


@given(value=ANYTHING)
def test_load_scene_overrides_of_any_kind(tmp_path_factory, value):
    path = tmp_path_factory.getbasetemp() / "s.toml"
    path.write_text('[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n')
    _raises_naming(lambda: bf.load_scene(path, value), "overrides")


@given(value=ANYTHING)
def test_validate_data_of_any_kind(value):
    _raises_naming(lambda: bf.validate(value), "data")


@given(value=ANYTHING.filter(lambda v: not isinstance(v, (str, dict))))
def test_run_scene_of_any_kind(value):
    with pytest.raises(TypeError, match="scene"):
        bf.run(value)


@given(value=ANYTHING)
def test_result_plot_snapshots_of_any_kind(result, value):
    if isinstance(value, int) and not isinstance(value, bool) and 2 <= value <= 12:
        return  # in range: would draw
    with pytest.raises((TypeError, ValueError), match="snapshots"):
        result.plot(snapshots=value)


@given(value=ANYTHING)
def test_t_X_of_any_kind(result, value):
    if isinstance(value, float) and 0.0 < value < 1.0:
        return
    with pytest.raises((TypeError, ValueError), match="X must be"):
        result.t_X(value)


@pytest.mark.parametrize(("call", "kind", "words"), [
    (lambda: bf.run("example:reference", "drop.volume=0.1"), TypeError, "overrides must be a mapping"),
    (lambda: bf.run("example:reference", ["drop.volume=0.1"]), TypeError, "overrides must be a mapping"),
    (lambda: bf.run(SCENE, {1: 0.1}), TypeError, "overrides: a key is a field name"),
    (lambda: bf.run(SCENE, plugins="all"), TypeError, "plugins must be a plugin set"),
    (lambda: bf.load_scene("example:reference", {"drop.volume": 0.1}), TypeError, "overrides must be a list"),
    (lambda: bf.load_scene("example:reference", "drop.volume=0.1"), TypeError, "overrides must be a list"),
    (lambda: bf.run_file("example:reference", [1]), TypeError, "overrides must hold 'key=value' strings"),
    (lambda: bf.load_scene(5), TypeError, "path must be a path"),
    (lambda: bf.run_scene("example:reference"), TypeError, "scene must be a validated Scene"),
    (lambda: bf.run_scene(bf.validate(SCENE), watchers=3), TypeError, "watchers must be a list of Observer"),
    (lambda: bf.build_model({}), TypeError, "scene must be a validated Scene"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, jobs=0), ValueError, "jobs must be a whole number"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, jobs=2.0), TypeError, "jobs must be a whole number"),
    (lambda: bf.sweep(SCENE, ["physics.bendability"]), TypeError, "axes must be a mapping"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": 5.0}), TypeError, "axes['physics.bendability'] must be a list"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, combine="all"), ValueError, "combine must be one of"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, t_X=0.7), TypeError, "t_X must be a list"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, t_X=[1.5]), ValueError, "t_X must be a number in 0 < t_X < 1"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, output=3), TypeError, "output must be a path"),
    (lambda: bf.sweep(SCENE, {"physics.bendability": [5.0]}, progress="yes"), TypeError, "progress must be True or False"),
])
def test_wrong_arguments_name_themselves(call, kind, words):
    with pytest.raises(kind) as caught:
        call()
    assert type(caught.value) is kind and words in str(caught.value), str(caught.value)


@pytest.mark.parametrize(("method", "kind", "words"), [
    (lambda r: r.plot(snapshots=0), ValueError, "snapshots must be a whole number in 2 <= snapshots <= 12"),
    (lambda r: r.plot(snapshots=4.0), TypeError, "snapshots must be a whole number"),
    (lambda r: r.plot(walls=1), TypeError, "walls must be one of"),
    (lambda r: r.plot(path=3), TypeError, "path must be a path"),
    (lambda r: r.t_X(2.0), ValueError, "X must be a number in 0 < X < 1"),
    (lambda r: r.t_X("0.7"), TypeError, "X must be a number"),
    (lambda r: r.t_X(0.7, drop=True), TypeError, "drop must be a whole number"),
    (lambda r: r.way_out(-1.0), ValueError, "X must be a number"),
    (lambda r: r.t_X_error(math.nan), ValueError, "X must be a number"),
    (lambda r: r.wall("1"), TypeError, "t must be a finite number"),
    (lambda r: r.wall(math.inf), ValueError, "t must be a finite number"),
    (lambda r: r.seconds("1"), TypeError, "t must be a finite number"),
    (lambda r: r.save(3), TypeError, "path must be a path"),
    (lambda r: bf.Result.load(3), TypeError, "path must be a path"),
])
def test_result_methods_check_their_arguments(result, method, kind, words):
    with pytest.raises(kind) as caught:
        method(result)
    assert words in str(caught.value), str(caught.value)


def test_a_result_is_saved_only_to_an_npz_file(result, tmp_path):
    """The rule ``run -o`` follows: a scene (or any file not ``.npz``) is never replaced."""
    scene = tmp_path / "s.toml"
    scene.write_text("[drop]\nvolume = 0.3\n")
    for path, words in ((scene, "a result is written as .npz (by suffix; got '.toml')"),
                        (tmp_path / "r", "got no suffix")):
        with pytest.raises(ValueError, match="^path ") as caught:
            result.save(path)
        assert words in str(caught.value), str(caught.value)
    assert scene.read_text() == "[drop]\nvolume = 0.3\n" and not (tmp_path / "r").exists()
    assert bf.Result.load(result.save(tmp_path / "r.NPZ")).status == result.status


def test_the_api_and_the_command_line_share_one_definition_of_each_limit():
    """The command line's messages come from the same ranges (``--jobs`` there, ``jobs`` here)."""
    assert JOBS.refusal(0, "--jobs").replace("--jobs", "jobs") == JOBS.refusal(0, "jobs")
    assert SNAPSHOTS.low == 2 and SNAPSHOTS.high == 12
    assert PROGRESS.refusal(0.7, "X") is None and PROGRESS.refusal(1.0, "X") is not None
