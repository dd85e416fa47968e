"""The laboratory's modulus, surface tension, viscosity and drop volume are checked against
bench experiments on their own, as the lengths are (``test_lab_lengths``).

The viscosity enters neither nu nor V_hat: ``viscosity = 48`` (48 mPa s typed bare, read as
48 Pa s) gives a plausible channel and only a capillary time a thousand times too long, so it
is the range check alone that refuses it, naming the unit meant.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.scenes.lab_plausibility import _TYPICAL, QUANTITIES

#: The paper's channel in SI (bare numbers: no pint needed), with a drop volume in uL.
LAB = {"youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
       "width": 5e-3, "viscosity": 48e-3, "surface_tension": 22e-3, "contact_angle": 0.0, "drop_volume": 15.0}


def validate(**lab):
    return bf.validate({"laboratory": {**LAB, **lab}, "drop": {"x_plus": 0.7}})


def test_the_paper_s_channel_and_liquids_pass():
    """Its oils span 35.9 to 480 mPa s (the water-glycerol mix, V50 to V500), gamma 22 to 67 mN/m."""
    for mu, gamma in ((35.9e-3, 67e-3), (48e-3, 22e-3), (480e-3, 22e-3)):
        assert validate(viscosity=mu, surface_tension=gamma).laboratory.viscosity == mu


@pytest.mark.parametrize(("change", "words"), [
    ({"viscosity": 48.0}, ("laboratory.viscosity = 48 Pa s is outside the viscosities of bench liquids "
                           '(0.0001 .. 10 Pa s): did you mean 48 mPa s? give "48 mPa s"')),
    ({"viscosity": 1e-6}, ('laboratory.viscosity = 1e-06 Pa s is outside the viscosities of bench liquids '
                           '(0.0001 .. 10 Pa s): check its unit (a bare number is in Pa s; or give e.g. "48 mPa s")')),
    ({"surface_tension": 22.0}, 'did you mean 22 mN/m? give "22 mN/m"'),
    ({"surface_tension": 1e-4}, "laboratory.surface_tension = 0.0001 N/m is outside the surface tensions of liquids"),
    ({"youngs_modulus": 63.0}, 'did you mean 63 GPa? give "63 GPa"'),
])
def test_a_quantity_in_the_wrong_unit_is_named_with_the_unit_meant(change, words):
    with pytest.raises(bf.SceneError) as error:
        validate(**change)
    assert words in str(error.value) and "\n" not in str(error.value), error.value


#: (the drop volume is left out: it sets V_hat, refused on its own scales, e.g. the smallest drop
#: the tolerances resolve, with messages that name drop.volume)
@given(name=st.sampled_from(["youngs_modulus", "surface_tension", "viscosity"]),
       exponent=st.sampled_from([-9, -6, -3, 3, 6, 9]))
def test_each_quantity_scaled_as_a_unit_slip_is_refused_or_in_its_range(name, exponent):
    """Scaled by a power of ten a unit slip makes (m^3, GPa, mPa s ...): the scene validates
    only with the value still in its bench range; else one line naming the field (itself, or
    among those nu or V_hat is derived from when they leave their range first)."""
    value = LAB[name] * 10.0 ** exponent
    try:
        validate(**{name: value})
    except bf.SceneError as exc:
        assert "\n" not in str(exc) and "laboratory" in str(exc) and name in str(exc), exc
        return
    lo, hi = _TYPICAL[name]
    assert name in QUANTITIES and lo <= value <= hi, (name, value)
