"""Every laboratory length is checked against bench channels, even when nu and V_hat look fine.

Two lengths in the wrong unit can cancel in nu: ``strip_thickness = 180`` and
``wall_separation = 430`` (micrometres typed bare) give nu ~ 1e-18, in range, and a channel
that cannot bend. Each length outside what bench channels use is refused naming it and the
unit meant; nu or V_hat out of range name the fields they are derived from.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.scenes.lab_plausibility import (
    _TYPICAL,
    LENGTHS,
    MAX_BENDABILITY,
    MIN_RELATIVE_VOLUME,
)

MANY = settings(max_examples=max(100, 4 * settings.default.max_examples))
#: The paper's channel in SI (bare numbers: no pint needed).
LAB = {"youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
       "width": 5e-3, "viscosity": 48e-3, "surface_tension": 22e-3, "contact_angle": 0.0, "drop_length": 8.1e-3}


def validate(**lab):
    return bf.validate({"laboratory": {**LAB, **lab}, "drop": {"x_plus": 0.7}})


@pytest.mark.parametrize(("change", "words"), [
    # both micrometres typed bare: nu = 1.5e-19, in range; each length names itself
    ({"strip_thickness": 180.0, "wall_separation": 430e-6},
     ('laboratory.strip_thickness = 180 m is outside the strip thicknesses of bench channels (1e-07 .. 0.01 m): '
      'did you mean 180 um? give "180 um"')),
    ({"width": 5.0}, ('laboratory.width = 5 m is outside the widths of bench channels (0.0001 .. 0.1 m): '
                      'did you mean 5 mm? give "5 mm"')),
    ({"strip_thickness": 0.18}, 'did you mean 0.18 mm? give "0.18 mm"'),  # 180 um in mm, typed bare
    ({"drop_length": 3e-6}, ("laboratory.drop_length = 3e-06 m is outside the drop lengths of bench channels"
                             " (1e-05 .. 1 m): check its unit")),
])
def test_a_length_in_the_wrong_unit_is_named_with_the_unit_meant(change, words):
    with pytest.raises(bf.SceneError) as error:
        validate(**change)
    assert words in str(error.value) and "\n" not in str(error.value), error.value


def test_nu_out_of_range_names_the_fields_it_comes_from():
    with pytest.raises(bf.SceneError, match=r"nu = L\^4 gamma cos\(theta\) / \(H0\^2 E b\^3 / 12\), from "
                                            r"laboratory.length, surface_tension, contact_angle"):
        validate(length=1e100)


def test_V_hat_out_of_range_names_the_fields_it_comes_from():
    lab = {k: v for k, v in LAB.items() if k != "drop_length"}
    with pytest.raises(bf.SceneError, match=r"V_hat = V / \(2 H0 w L\), from laboratory.drop_volume, wall_separation"):
        bf.validate({"laboratory": {**lab, "drop_volume": 15.0, "width": 2e-5}, "drop": {"x_plus": 0.7}})


@MANY
@given(exponents=st.fixed_dictionaries({name: st.sampled_from([0, 0, 0, -6, -3, -2, 3, 6]) for name in LENGTHS}))
def test_lengths_scaled_by_powers_of_ten_are_refused_or_all_in_range(exponents):
    """Each length scaled as a unit slip would (um, mm, cm for m, or back): the scene
    validates only with every length, nu and V_hat in range; else one line naming a field."""
    lab = {name: LAB[name] * 10.0 ** e for name, e in exponents.items()}
    try:
        scene = validate(**lab)
    except bf.SceneError as exc:
        assert "\n" not in str(exc) and "laboratory" in str(exc), exc
        return
    for name in LENGTHS:
        lo, hi = _TYPICAL[name]
        assert lo <= lab[name] <= hi, name
    assert abs(scene.bendability) <= MAX_BENDABILITY and MIN_RELATIVE_VOLUME <= scene.volume <= 1.0
    assert math.isfinite(scene.bendability)
