"""The redesign moved code, it did not change numbers: seven runs against values recorded before it.

The values in data/pre_redesign.json were computed by main at 24bbc7c (before the core moved
into layers) from the scenes stored beside them: the reference run in both schemes, a taper,
clamped/clamped, hysteresis, evaporation and point-force.
"""

import json
from pathlib import Path

import pytest

import bendoframe as bf

RECORDED = json.loads((Path(__file__).parent / "data" / "pre_redesign.json").read_text())["cases"]
#: Moving code changes no floating-point operation: only round-off in the order of summation
#: could differ, far below this.
RELATIVE = 1e-10


@pytest.mark.parametrize("name", sorted(RECORDED))
def test_same_numbers_as_before_the_redesign(name):
    before = RECORDED[name]
    summary = bf.run_scene(bf.validate(before["scene"])).summary()
    assert summary["status"] == before["status"]
    for key in ("t", "t_07", "x_minus", "x_plus"):
        if before[key] is None:
            assert summary[key] is None, key
        else:
            assert summary[key] == pytest.approx(before[key], rel=RELATIVE, abs=0.0), key
    # The drift is round-off (1e-16 .. 1e-10) or an evaporation budget (0.03): compared
    # absolutely, at the same level.
    assert summary["volume_drift"] == pytest.approx(before["volume_drift"], rel=0.0, abs=RELATIVE)
