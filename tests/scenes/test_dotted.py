"""The one dotted-key setter: ``--set``, the Python API, sweep axes and fit parameters."""

from __future__ import annotations

import pytest

import bendoframe as bf
from bendoframe.api import with_overrides
from bendoframe.scenes.dotted import get_dotted, set_dotted
from bendoframe.scenes.scene_io import apply_overrides

BASE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0,
        "effects": ["evaporation", {"name": "inclination", "bond": 0.5, "angle": 10.0}]}}


def fresh(effects: bool = True) -> dict:
    listed = list(BASE["physics"]["effects"]) if effects else []
    return {"drop": dict(BASE["drop"]), "physics": {**BASE["physics"], "effects": listed}}


def test_a_missing_table_is_created_and_a_plugin_name_becomes_its_table():
    data = fresh(effects=False)
    set_dotted(data, "numerics.discretiser.degree", 12)
    assert data["numerics"] == {"discretiser": {"degree": 12}}
    assert bf.validate(data).numerics.discretiser.create().resolution == 12  # the default scheme's
    data["numerics"]["discretiser"] = "finite-volume"
    set_dotted(data, "numerics.discretiser.cells", 40)
    assert data["numerics"]["discretiser"] == {"name": "finite-volume", "cells": 40}


def test_a_list_entry_is_named_by_its_place_or_its_plugin():
    data = fresh()
    set_dotted(data, "physics.effects.inclination.angle", 20.0)
    set_dotted(data, "physics.effects.0.rate", 0.01)
    assert data["physics"]["effects"] == [{"name": "evaporation", "rate": 0.01},
                                          {"name": "inclination", "bond": 0.5, "angle": 20.0}]
    assert get_dotted(data, "physics.effects.1.bond") == 0.5


@pytest.mark.parametrize("key, named", [
    ("drop.volume.x", "drop.volume.x"),            # through a value
    ("physics.effects.7.rate", "physics.effects.7.rate"),  # past the end of a list
    ("physics.effects.nothing.rate", "nothing"),
    ("drop..volume", "drop..volume"),
])
def test_a_key_the_scene_cannot_hold_is_a_scene_error_naming_it(key, named):
    with pytest.raises(bf.SceneError, match=named.replace(".", r"\.")):
        set_dotted(fresh(), key, 1.0)


def test_get_needs_the_key_to_exist():
    with pytest.raises(bf.SceneError, match="no 'numerics'"):
        get_dotted(fresh(), "numerics.rtol")


def test_every_entry_point_uses_it():
    """--set (TOML text), the API (Python values) and sweeps (axes) write the same scene."""
    by_cli = apply_overrides(fresh(False), ["numerics.discretiser.degree=10", "drop.volume=0.2"])
    by_api = with_overrides(fresh(False), {"numerics.discretiser.degree": 10}, {"drop__volume": 0.2})
    assert by_cli == by_api
    assert bf.validate(by_cli).numerics.discretiser.create().resolution == 10
