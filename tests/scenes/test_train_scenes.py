"""A train of drops in a scene (``[[drops]]``): what is accepted, what is refused and how,
and that one drop written as a train is the ``[drop]`` scene."""

from __future__ import annotations

import copy
import json
import math
import re

import numpy as np
import pytest
from hypothesis import given, note, settings
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.api import with_overrides
from bendoframe.interfaces.model import DropAt
from bendoframe.scenes.scene_io import apply_overrides

TRAIN = {"drops": [{"volume": 0.2, "x_plus": 0.45}, {"volume": 0.2, "x_plus": 0.75}], "physics": {"bendability": 5.0}}
#: The paper's channel (Fig. 2): 2 H0 = 430 um, w = 5 mm, L = 27 mm.
LAB = {"youngs_modulus": "63 GPa", "strip_thickness": "180 um", "wall_separation": "430 um",
       "length": "27 mm", "width": "5 mm", "viscosity": "48 mPa s", "surface_tension": "22 mN/m",
       "contact_angle": 0.0}


def refusal(data: dict) -> str:
    """The one-line message of the SceneError ``data`` raises."""
    with pytest.raises(bf.SceneError) as err:
        bf.validate(data)
    message = str(err.value)
    assert "\n" not in message, message
    return message


def with_drops(*drops: tuple) -> dict:
    return {**TRAIN, "drops": [{"volume": v, "x_plus": x} for v, x in drops]}


# -- accepted -----------------------------------------------------------------------------


def test_a_train_gives_every_drop_in_order():
    scene = bf.validate(TRAIN)
    assert scene.drops == (DropAt(0.2, 0.45), DropAt(0.2, 0.75))
    assert scene.volume == pytest.approx(0.4, abs=1e-15)  # all the liquid
    assert (scene.x_minus0, scene.x_plus0) == pytest.approx((0.25, 0.75), abs=1e-15)  # the outermost


def test_one_drop_is_a_list_of_one():
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}})
    assert scene.drops == (DropAt(0.3, 0.7),)
    assert scene.x_plus0 == 0.7 and scene.train is None


def test_a_train_is_written_back_as_drops_and_reads_back_the_same():
    scene = bf.validate(TRAIN)
    dumped = scene.model_dump(mode="json", exclude_none=True)
    assert dumped["drops"] == TRAIN["drops"] and "drop" not in dumped
    assert bf.validate(json.loads(json.dumps(dumped))).drops == scene.drops


def test_set_addresses_one_drop_of_the_train(tmp_path):
    path = tmp_path / "two.toml"
    path.write_text("[[drops]]\nvolume = 0.2\nx_plus = 0.45\n[[drops]]\nvolume = 0.2\nx_plus = 0.75\n"
                    "[physics]\nbendability = 5.0\n")
    scene = bf.load_scene(path, ["drops.1.x_plus=0.8", "drops.0.volume=0.1"])
    assert scene.drops == (DropAt(0.1, 0.45), DropAt(0.2, 0.8))
    with pytest.raises(bf.SceneError, match="drops.2.x_plus: no entry '2'"):
        bf.load_scene(path, ["drops.2.x_plus=0.9"])
    with pytest.raises(bf.SceneError, match=r"drops\.1\.x_plus"):  # set, then checked like the file
        bf.load_scene(path, ["drops.1.x_plus=0.5"])


# -- refused, one line naming the drop and the field ----------------------------------------


@pytest.mark.parametrize(
    ("drops", "named"),
    [
        ([(0.2, 0.45), (0.2, 0.6)], "drops.1.x_plus"),  # x_-(0) = 0.4 before the rear drop's 0.45
        ([(0.2, 0.45), (0.2, 0.65)], "drops.1.x_plus"),  # x_-(0) = 0.45 at the rear drop's front: touching
        ([(0.2, 0.75), (0.2, 0.45)], "drops.1.x_plus"),  # out of order
        ([(0.2, 0.45), (0.1, 0.45)], "drops.1.x_plus"),  # two fronts at one place
        ([(0.2, 0.45), (0.2, 1.2)], "drops.1.x_plus"),  # past x = 1
        ([(0.2, 0.0), (0.2, 0.75)], "drops.0.x_plus"),  # at x = 0
        ([(0.3, 0.2), (0.2, 0.75)], "drops.0.x_plus"),  # x_-(0) = -0.1 < 0
        ([(0.2, 0.45), (0.0, 0.75)], "drops.1.volume"),
        ([(0.2, 0.45), (-0.1, 0.75)], "drops.1.volume"),
        ([(1.5, 1.0)], "drops.0.volume"),
        ([(0.2, 0.45), ("0.2", 0.75)], "drops.1.volume"),  # a string is a laboratory volume
        ([(True, 0.45)], "drops.0.volume"),  # a boolean is not a number
        ([(0.2, 0.45), (math.nan, 0.75)], "drops.1.volume"),
        ([(0.2, 0.45), (0.2, math.inf)], "drops.1.x_plus"),
    ],
)
def test_a_bad_train_is_refused_naming_the_drop_and_field(drops, named):
    message = refusal(with_drops(*drops))
    assert message.startswith(named), message


@pytest.mark.parametrize(
    ("entry", "named"),
    [({"volume": 0.2}, "drops.1.x_plus: Field required"), ({"x_plus": 0.75}, "drops.1.volume: Field required"),
     ({"volume": 0.2, "x_plus": 0.75, "colour": "red"}, "drops.1.colour"), (0.75, "drops.1:")],
)
def test_a_malformed_entry_is_refused_naming_it(entry, named):
    data = copy.deepcopy(TRAIN)
    data["drops"][1] = entry
    assert named in refusal(data)


def test_drop_and_drops_together_or_neither_or_an_empty_train_are_refused():
    both = refusal({**TRAIN, "drop": {"volume": 0.3, "x_plus": 0.7}})
    assert "[drop]" in both and "[[drops]]" in both and "not both" in both
    neither = refusal({"physics": {"bendability": 5.0}})
    assert "[drop]" in neither and "[[drops]]" in neither
    assert refusal({**TRAIN, "drops": []}).startswith("drops: an empty train")
    assert refusal({**TRAIN, "drops": 3}).startswith("drops: Input should be a valid list")


@st.composite
def broken_trains(draw) -> tuple[list[dict], int]:
    """A valid train of one to six drops, then one drop ``i`` broken one way: ``(drops, i)``."""
    n = draw(st.integers(1, 6))
    ends = sorted(draw(st.lists(st.floats(0.0, 1.0), min_size=2 * n, max_size=2 * n, unique=True)))
    if min(np.diff(ends)) < 1e-6:  # keep the valid train clear of round-off in x_+ - V_hat
        ends = list(np.linspace(0.0, 1.0, 2 * n + 1)[1:])
    drops = [{"volume": ends[2 * k + 1] - ends[2 * k], "x_plus": ends[2 * k + 1]} for k in range(n)]
    i = draw(st.integers(0, n - 1))
    how = draw(st.sampled_from(["x_plus range", "volume range", "type"]
                               + (["below 0"] if drops[i]["x_plus"] < 1.0 else [])
                               + (["overlap", "order"] if i > 0 else [])))
    drop = drops[i]
    if how == "x_plus range":
        drop["x_plus"] = draw(st.one_of(st.floats(max_value=0.0), st.floats(min_value=1.0, exclude_min=True)))
    elif how == "volume range":
        drop["volume"] = draw(st.one_of(st.floats(max_value=0.0), st.floats(min_value=1.0, exclude_min=True)))
    elif how == "type":
        key = draw(st.sampled_from(["volume", "x_plus"]))
        drop[key] = draw(st.one_of(st.booleans(), st.none(), st.lists(st.integers(), max_size=2), st.text(max_size=4)))
    elif how == "below 0":  # longer than the strip up to its front
        drop["volume"] = draw(st.floats(drop["x_plus"], 1.0, exclude_min=True))
    elif how == "overlap":  # its rear at or before the front of the drop before it
        rear = drops[i - 1]["x_plus"]
        drop["volume"] = drop["x_plus"] - draw(st.floats(0.0, rear))
        if drop["x_plus"] - drop["volume"] > rear:  # round-off moved the rear past: put it at x = 0
            drop["volume"] = drop["x_plus"]
    else:  # listed before the drop it lies beyond
        drops[i - 1], drops[i] = drops[i], drops[i - 1]
    return drops, i


@settings(max_examples=5 * settings.default.max_examples)  # validation is cheap: 125 in ci
@given(broken_trains())
def test_any_broken_train_is_refused_naming_the_broken_drop(case):
    drops, i = case
    note(f"drops: {drops}, broken: {i}")
    with pytest.raises(bf.SceneError) as err:
        bf.validate({**TRAIN, "drops": drops})
    message = str(err.value)
    named = re.match(r"drops\.(\d+)[.:]", message)
    assert named and int(named.group(1)) == i, message
    assert "\n" not in message


# -- laboratory volumes ---------------------------------------------------------------------


def lab_train(*volumes, **lab) -> dict:
    xs = (0.45, 0.75, 0.95)
    return {"laboratory": {**LAB, **lab}, "drops": [{"volume": v, "x_plus": x} for v, x in zip(volumes, xs)]}


def test_a_laboratory_train_gives_each_volume_with_units():
    scene = bf.validate(lab_train("2 uL", 3.0, "2e-9 m^3"))
    # V_hat = V / (2 H0 w L), by hand: the channel holds 430e-6 * 5e-3 * 27e-3 m^3 = 58.05 uL
    expected = [2.0 / 58.05, 3.0 / 58.05, 2.0 / 58.05]
    np.testing.assert_allclose([d.volume for d in scene.drops], expected, rtol=1e-13)  # round-off of logs
    # the volumes are kept in microlitres: the dump validates back to the same drops
    dumped = scene.model_dump(mode="json", exclude_none=True)
    assert [d["volume"] for d in dumped["drops"]] == [2.0, 3.0, 2.0]
    assert bf.validate(dumped).drops == scene.drops


@pytest.mark.parametrize(
    ("volumes", "lab", "message"),
    [
        (("2 uL", 2e-9), {}, 'drops.1.volume = 2e-09 uL gives V_hat = 3.4e-11: did you mean 2e-09 m^3'),
        (("2 kg",), {}, "drops.0.volume: '2 kg' is not a volume"),
        ((2.0, -1.0), {}, "drops.1.volume = -1 uL: a drop's volume must be > 0"),
        ((2.0, 3.0), {"drop_volume": 15.0}, "drops: V_hat is given twice, by laboratory.drop_volume"),
        ((2.0,), {"drop_length": "8 mm"}, "drops: V_hat is given twice, by laboratory.drop_length"),
        ((2.0, 50.0), {}, "drops.1.x_plus: x_plus - V_hat = x_-(0)"),  # 50 uL: V_hat = 0.86 > x_+(0) = 0.75
        ((2.0, 40.0), {}, "drops.1.x_plus: its rear meniscus"),  # V_hat = 0.69: x_-(0) = 0.06, behind drop 0
        # millilitres for microlitres: a drop 34 channels long, named with the volume meant
        (("2 uL", "2 ml"), {}, ('drops.1.volume = 2000 uL gives V_hat = 34.5: a drop 34.5 times as long as '
                               'the channel, which holds at most 58.1 uL; did you mean 2 uL? give "2 uL"')),
        ((70.0,), {}, "drops.0.volume = 70 uL gives V_hat = 1.21: a drop 1.21 times as long"),  # no slip to guess
    ],
)
def test_a_bad_laboratory_train_is_refused_naming_the_drop(volumes, lab, message):
    assert refusal(lab_train(*volumes, **lab)).startswith(message)


# -- the model a train builds ---------------------------------------------------------------


def test_two_drops_build_a_train_and_one_listed_drop_the_single_drop_model():
    train = bf.build_model(bf.validate(TRAIN))
    assert train.is_train and train.drops == (DropAt(0.2, 0.45), DropAt(0.2, 0.75))
    one = bf.build_model(bf.validate(with_drops((0.3, 0.7))))
    assert not one.is_train and (one.volume, one.x_plus0) == (0.3, 0.7)


def test_the_same_keys_reach_a_train_in_every_setter():
    data = apply_overrides(copy.deepcopy(TRAIN), ["drops.1.volume=0.1"])
    assert bf.validate(data).drops[1] == DropAt(0.1, 0.75)
    keywords = with_overrides(copy.deepcopy(TRAIN), None, {"drops__0__x_plus": 0.4})  # bf.run's spelling
    assert bf.validate(keywords).drops[0] == DropAt(0.2, 0.4)


def test_one_drop_written_as_a_train_runs_as_the_drop_scene():
    """[[drops]] with one table builds the single-drop model: every number of the summary
    and every recorded array agree with the [drop] run's to 1e-10 (they are the same
    computation; only the wall time differs)."""
    as_drop = bf.run({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}})
    as_train = bf.run(with_drops((0.3, 0.7)))
    one, other = as_drop.summary(), as_train.summary()
    assert set(one) == set(other)

    def numbers(value, where):
        if isinstance(value, dict):
            for key, item in value.items():
                yield from numbers(item, f"{where}.{key}")
        elif isinstance(value, list):
            for k, item in enumerate(value):
                yield from numbers(item, f"{where}.{k}")
        else:
            yield where, value

    theirs = dict(numbers(other, "summary"))
    compared = 0
    for where, value in numbers(one, "summary"):
        if where == "summary.wall_s":
            continue
        if isinstance(value, float):
            assert theirs[where] == pytest.approx(value, rel=0, abs=1e-10), where
            compared += 1
        else:
            assert theirs[where] == value, where
    assert compared >= 12  # t, x_-, x_+, t_07, drift, gap and its place and time, errors, the drop, its event
    for name, array in as_drop.arrays().items():
        np.testing.assert_allclose(getattr(as_train, name), array, rtol=0, atol=1e-10, err_msg=name)
    assert as_train.transitions == as_drop.transitions
