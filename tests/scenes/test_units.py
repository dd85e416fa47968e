"""Laboratory quantities with units: exact conversions, dimension checks, strictness, and
the refusal of channels no experiment has, with a hint at the unit that was meant."""

from __future__ import annotations

import math
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.scenes import units

# The supplement's SLIPS / pre-wetting channel, as numbers in each field's own unit...
SI = {
    "youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
    "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022, "contact_angle": 0.0, "drop_volume": 15.0,
}
# ...and as a researcher writes it down.
WITH_UNITS = {
    "youngs_modulus": "63 GPa", "strip_thickness": "180 um", "wall_separation": "430 um", "length": "27 mm",
    "width": "5 mm", "viscosity": "48 mPa s", "surface_tension": "22 mN/m", "contact_angle": "0 deg",
    "drop_volume": "15 uL",
}


def lab_scene(**changes):
    return bf.validate({"laboratory": {**WITH_UNITS, **changes}, "drop": {"x_plus": 0.7}})


@pytest.mark.parametrize("field", sorted(WITH_UNITS))
def test_each_string_converts_exactly_to_the_bare_number(field):
    # exact: the decimal text has fewer than 15 significant digits, and the conversion's
    # binary round-off (180 um -> 1.7999999999999998e-4) is rounded away (bendoframe.scenes.units)
    assert lab_scene().laboratory.model_dump()[field] == SI[field]


def test_27_mm_is_0_027_m_and_the_groups_match_the_bare_numbers():
    assert units.to_unit("27 mm", "m", "a length") == 0.027
    with_units = lab_scene()
    bare = bf.validate({"laboratory": SI, "drop": {"x_plus": 0.7}})
    assert with_units.bendability == bare.bendability  # the same floats in, the same nu out
    assert with_units.volume == bare.volume
    # and the paper's number for this channel (docs/scenes.md): nu = 8.27, V_hat = 0.258
    assert with_units.bendability == pytest.approx(8.26, abs=0.01)
    assert with_units.volume == pytest.approx(0.258, abs=1e-3)


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [
        ("length", "27 kg", "laboratory.length: '27 kg' is not a length"),
        ("youngs_modulus", "63 m", "laboratory.youngs_modulus: '63 m' is not a pressure"),
        ("viscosity", "48 mN/m", "laboratory.viscosity: '48 mN/m' is not a viscosity"),
        ("drop_volume", "15 mm", "laboratory.drop_volume: '15 mm' is not a volume"),
        ("contact_angle", "3 s", "laboratory.contact_angle: '3 s' is not an angle"),
    ],
)
def test_wrong_dimensions_are_refused_naming_the_field(field, value, expected):
    with pytest.raises(bf.SceneError, match=expected):
        lab_scene(**{field: value})


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [
        ("youngs_modulus", "63e9", "has no unit"),  # a number in a string is not a quantity
        ("contact_angle", False, "not bool"),
        ("length", True, "not bool"),
        ("width", [5e-3], "not list"),
        ("length", "1e400 m", "must be finite"),
        ("length", "abc", "not a number followed by a unit"),
        ("length", "2" * 100, "at most 64 characters"),
    ],
)
def test_laboratory_is_strict(field, value, expected):
    with pytest.raises(bf.SceneError, match=f"laboratory.{field}: .*{expected}"):
        lab_scene(**{field: value})


def test_a_huge_length_is_a_clear_error_not_an_overflow():
    with pytest.raises(bf.SceneError, match=r"nu = inf is outside any experiment.*laboratory.length"):
        lab_scene(length=1e100)


@pytest.mark.parametrize(
    ("field", "value", "hint"),
    [
        # metres typed for millimetres: nu = 8.3e12 (and walls_touch at t = 4e-9 if run)
        ("length", 27.0, 'laboratory.length = 27 m gives nu = 8.3e\\+12: did you mean 27 mm\\? give "27 mm"'),
        ("youngs_modulus", 63.0, 'did you mean 63 GPa\\? give "63 GPa"'),
        ("drop_volume", 15e-9, 'laboratory.drop_volume = 1.5e-08 uL gives V_hat = 2.6e-10: did you mean 1.5e-08 m\\^3'),
        ("surface_tension", 22.0, 'no liquid has more than 1 N/m; did you mean 22 mN/m'),
    ],
)
def test_implausible_channels_are_refused_with_a_unit_hint(field, value, hint):
    with pytest.raises(bf.SceneError, match=hint):
        lab_scene(**{field: value})


@pytest.mark.parametrize(
    ("field", "value", "start", "end"),
    [
        # mL typed for uL: V_hat = 34 would end the run in "x_-(0) = -33.8 must be >= 0"
        ("drop_volume", "2 ml", ("laboratory.drop_volume = 2000 uL gives V_hat = 34.5: a drop 34.5 times as long "
                                "as the channel, which holds at most 58.1 uL"), '; did you mean 2 uL? give "2 uL"'),
        ("drop_volume", "20 mL", "laboratory.drop_volume = 20000 uL gives V_hat = 345:", 'did you mean 20 uL? give "20 uL"'),
        ("drop_volume", 15000, "laboratory.drop_volume = 15000 uL gives", "did you mean 15 uL? give \"15 uL\""),  # bare nL
        # a little long is not a unit slip: no guess, the channel's capacity instead
        ("drop_volume", "70 uL", ("laboratory.drop_volume = 70 uL gives V_hat = 1.21: a drop 1.21 times as long as "
                                 "the channel, which holds at most 58.1 uL"), " (V_hat <= 1)"),
        ("drop_length", 8.1, "laboratory.drop_length = 8.1 m gives V_hat = 300:", 'did you mean 8.1 mm? give "8.1 mm"'),
    ],
)
def test_a_drop_longer_than_the_channel_names_its_field_and_the_unit_meant(field, value, start, end):
    lab = {k: v for k, v in WITH_UNITS.items() if k != "drop_volume"} | {field: value}
    with pytest.raises(bf.SceneError) as err:
        bf.validate({"laboratory": lab, "drop": {"x_plus": 0.7}})
    message = str(err.value)
    assert message.startswith(start) and message.endswith(end) and "\n" not in message, message


def test_a_measured_drop_length_or_V_hat_replaces_the_volume():
    no_volume = {k: v for k, v in WITH_UNITS.items() if k != "drop_volume"}
    by_length = bf.validate({"laboratory": {**no_volume, "drop_length": "8.1 mm"}, "drop": {"x_plus": 0.7}})
    assert by_length.volume == pytest.approx(8.1 / 27.0, rel=1e-15)
    by_V_hat = bf.validate({"laboratory": no_volume, "drop": {"x_plus": 0.7, "volume": 0.32}})
    assert by_V_hat.volume == 0.32
    with pytest.raises(bf.SceneError, match="give one of them"):
        bf.validate({"laboratory": no_volume, "drop": {"x_plus": 0.7}})
    with pytest.raises(bf.SceneError, match="not both"):
        lab_scene(drop_length="8 mm")


def test_a_string_without_pint_says_which_extra_to_install_once(monkeypatch):
    units.registry.cache_clear()
    monkeypatch.setitem(sys.modules, "pint", None)  # import pint now raises ImportError
    try:
        # the first field with a unit stops validation: the hint is said once, not per field
        with pytest.raises(bf.OptionalDependencyError) as raised:
            lab_scene()
        assert str(raised.value) == (
            "laboratory.youngs_modulus = '63 GPa' needs pint: pip install 'bendoframe[units]' "
            "(or give bare numbers: SI, the drop volume in uL, the contact angle in degrees)")
        # bare numbers need no pint
        assert bf.validate({"laboratory": SI, "drop": {"x_plus": 0.7}}).bendability > 0
    finally:
        units.registry.cache_clear()


@given(st.text(max_size=30))
def test_any_text_is_a_quantity_or_a_value_error(text):
    try:
        value = units.to_unit(text, "m", "a length")
    except ValueError:
        return
    assert math.isfinite(value)


def test_the_run_summary_gives_the_groups_and_seconds(tmp_path, capsys):
    from bendoframe.cli import main

    scene = tmp_path / "lab.json"
    scene.write_text(__import__("json").dumps({
        "laboratory": WITH_UNITS, "drop": {"x_plus": 0.7}, "run": {"t_end": 0.05},
        "numerics": {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6, "atol": 1e-9},
    }))
    assert main(["run", str(scene), "--no-save"]) == 0
    out = capsys.readouterr().out
    assert "nu, V_hat     8.26084, 0.258398" in out
    assert "tau_c         7.39789 s" in out  # mu L^2 / (gamma H0) = 0.048 * 0.027^2 / (0.022 * 215e-6)
    assert "t             0.05  (0.369894 s)" in out
