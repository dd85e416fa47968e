"""A train run through the controller: a drop that leaves while another stays ends nothing
and drifts nothing, and the drop left alone keeps its name through changes of degree."""

from __future__ import annotations

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import load_plugins

#: The front drop leaves by x = 1 at t = 0.43; the rear one follows at t = 10.1.
FRONT_FIRST = [(0.1, 0.5), (0.1, 0.9)]
#: A larger rear drop: left alone after the front one leaves (t = 0.44), it needs a finer
#: degree as it nears its own end (t = 7.5).
LEFT_ALONE = [(0.3, 0.4), (0.1, 0.9)]
PLUGINS = load_plugins((str(SUPPORT_PLUGINS / "end_supports.py"),))


def run(drops, support="clamped-free") -> bf.Result:
    return bf.run({"drops": [{"volume": v, "x_plus": x} for v, x in drops], "physics": {"bendability": 5.0},
                   "channel": {"support": support}}, plugins=PLUGINS)


def test_a_drop_that_leaves_takes_its_liquid_without_tripping_the_volume_guard():
    result = run(FRONT_FIRST)
    assert result.status is bf.Status.REACHED_X1, result.message
    left = [e for e in result.transitions if e["kind"] == "left"]
    assert [(e["drops"], e["end"]) for e in left] == [([1], 1)]
    after = result.t > left[0]["t"]
    # the drop that stays holds its own 0.1: the scheme holds every drop's volume to its
    # target, so only round-off is left (measured 1e-16)
    np.testing.assert_allclose(result.volume[after], 0.1, rtol=1e-12)
    assert np.all(np.isnan(result.drop_volume[after, 1]))


def test_the_drop_left_alone_keeps_its_label_through_changes_of_degree():
    """The mirrored train on the mirrored strip: the drop nearest x = 0 leaves first, by x = 0,
    and drop 1 goes on alone; its column is the one that goes on, whatever degree the run
    chooses for it after (the run raises its degree as the drop nears x = 0)."""
    result = run([(v, 1.0 - x + v) for v, x in reversed(LEFT_ALONE)], support="free-clamped")
    assert result.status is bf.Status.REACHED_X0, result.message
    (left,) = [e for e in result.transitions if e["kind"] == "left"]
    assert (left["drops"], left["end"]) == ([0], 0)
    after = result.t > left["t"]
    later = [e for e in result.transitions if e["kind"] == "resolution" and e["t"] >= left["t"]]
    assert later, "no change of degree after the departure: the test shows nothing"
    assert np.all(np.isnan(result.drop_x_plus[after, 0]))
    np.testing.assert_array_equal(result.drop_x_minus[after, 1], result.x_minus[after])
    assert result.drop_x_minus[-1, 1] == pytest.approx(0.0, abs=1e-9)  # located by the reached_x0 event
