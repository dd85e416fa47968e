"""Reading a train's run back: its events, each drop's path and t_X, the channel with every
drop in it, the summary's drops and events, and the file that keeps them."""

from __future__ import annotations

import json

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import load_plugins
from bendoframe.results import drop_paths

#: Two drops on the paper's strip that meet (t = 0.485) and leave as one (t = 0.539).
MERGING = {"drops": [{"volume": 0.2, "x_plus": 0.45}, {"volume": 0.2, "x_plus": 0.75}],
           "physics": {"bendability": 5.0}}
#: Two drops that leave one by one: the front one at t = 0.43, the rear one at t = 10.1.
FRONT_FIRST = [(0.1, 0.5), (0.1, 0.9)]
#: rtol 1e-8: the mirror check below compares two runs to 1e-7
TIGHT = {"rtol": 1e-8, "atol": 1e-11}
PLUGINS = load_plugins((str(SUPPORT_PLUGINS / "end_supports.py"),))


def train(drops, support="clamped-free") -> bf.Result:
    return bf.run({"drops": [{"volume": v, "x_plus": x} for v, x in drops], "physics": {"bendability": 5.0},
                   "channel": {"support": support}, "numerics": TIGHT}, plugins=PLUGINS)


@pytest.fixture(scope="module")
def merging() -> bf.Result:
    return bf.run(MERGING)


@pytest.fixture(scope="module")
def front_first() -> bf.Result:
    return train(FRONT_FIRST)


@pytest.fixture(scope="module")
def mirrored() -> bf.Result:
    """``front_first`` mirrored, x -> 1 - x, on the mirrored strip (free at x = 0, clamped at 1)."""
    return train([(v, 1.0 - x + v) for v, x in reversed(FRONT_FIRST)], support="free-clamped")


def row_at(result: bf.Result, t: float) -> int:
    """The recorded state at time ``t`` (the last one there)."""
    return int(np.searchsorted(result.t, t, side="right")) - 1


# -- events ------------------------------------------------------------------------------


def test_the_events_are_the_merge_and_the_departure_that_ended_the_run(merging):
    events = drop_paths.events(merging)
    assert [(e["kind"], e["drops"]) for e in events] == [("merged", [0, 1]), ("left", [0])]
    merged, left = events
    assert merged["t"] == pytest.approx(0.485, abs=1e-3) and left["t"] == merging.t[-1]
    assert left["end"] == 1 and merging.status is bf.Status.REACHED_X1
    # read from the paths, not the log: at the merge the dry gap between them has closed
    k = row_at(merging, merged["t"])
    assert merging.drop_x_minus[k, 1] - merging.drop_x_plus[k, 0] == pytest.approx(0.0, abs=1e-9)  # event location
    assert np.isnan(merging.drop_x_plus[k + 1, 1]) and np.isfinite(merging.drop_x_plus[k + 1, 0])
    assert merging.x_plus[-1] == pytest.approx(1.0, abs=1e-9)


def test_every_departure_is_an_event_with_its_end(front_first, mirrored):
    assert [(e["drops"], e["end"]) for e in drop_paths.events(front_first)] == [([1], 1), ([0], 1)]
    assert [(e["drops"], e["end"]) for e in drop_paths.events(mirrored)] == [([0], 0), ([1], 0)]


def test_a_single_drop_has_its_departure_as_its_one_event():
    one = bf.run({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}})
    assert drop_paths.events(one) == [{"t": float(one.t[-1]), "kind": "left", "drops": [0], "end": 1}]
    assert one.t_X(0.7, drop=0) == one.t_X(0.7)


# -- t_X of each drop -----------------------------------------------------------------------


def test_each_drops_t_X_is_its_mirror_images(front_first, mirrored):
    """x -> 1 - x with the supports swapped is the same motion: drop i of one train is drop
    1 - i of the other and leaves by the other end, after the same time. The two runs take
    their own steps at rtol 1e-8 (measured apart by 6e-10 and 2e-9): 1e-7 relative."""
    for X, drop in ((0.95, 1), (0.7, 0), (0.8, 0)):
        here, there = front_first.t_X(X, drop=drop), mirrored.t_X(X, drop=1 - drop)
        assert here is not None and there == pytest.approx(here, rel=1e-7), (X, drop)
    assert front_first.t_X(0.7) == front_first.t_X(0.7, drop=0)  # the drop that ended the run


def test_t_X_of_a_drop_is_a_crossing_of_its_own_path(front_first):
    """The front drop's way out from 0.95 starts where its own recorded x_+ crosses 0.95 and
    ends at its departure (the event), not at the run's end."""
    t_from, t_end = front_first.way_out(0.95, drop=1)
    assert t_end == drop_paths.events(front_first)[0]["t"] < front_first.t[-1]
    k = row_at(front_first, t_from)
    column = front_first.drop_x_plus[:, 1]
    assert column[k] < 0.95 <= column[k + 1]
    # it started at 0.9 beyond 0.7, so it never set out from 0.7
    assert front_first.t_X(0.7, drop=1) is None


def test_a_merged_drops_path_goes_on_as_the_merged_drops_only_for_the_lower_index(merging):
    merge, leave = (e["t"] for e in drop_paths.events(merging))
    k = row_at(merging, merge)
    # drop 0's own front was short of 0.7 at the merge and drop 1's beyond it: the merged
    # front, drop 1's, sets out from 0.7 at the merge
    assert merging.drop_x_plus[k, 0] < 0.7 < merging.drop_x_plus[k, 1]
    assert merging.t_X(0.7, drop=0) == pytest.approx(leave - merge, abs=1e-15)
    assert merging.t_X(0.7, drop=1) is None  # merged into drop 0: it never left
    path = drop_paths.drop_path(merging, 0)
    assert np.count_nonzero(np.diff(path.t) == 0) == 1  # the merge, recorded twice
    assert np.nanmax(path.x_plus) == pytest.approx(1.0, abs=1e-9)


# -- the channel with every drop ------------------------------------------------------------


def test_the_wall_holds_every_drop_on_its_own_interval(merging):
    start = merging.wall(0.0)
    np.testing.assert_allclose(start.drops, [(0, 0.25, 0.45), (1, 0.55, 0.75)], rtol=0, atol=1e-15)
    assert (start.x_minus, start.x_plus) == pytest.approx((0.25, 0.75), abs=1e-15)
    x = start.x
    assert np.array_equal(start.wetted, ((x >= 0.25) & (x <= 0.45)) | ((x >= 0.55) & (x <= 0.75)))
    merge = drop_paths.events(merging)[0]["t"]
    k = row_at(merging, merge) - 3
    before = merging.wall(float(merging.t[k]))  # at a recorded state: that state exactly
    assert before.drops == ((0, merging.drop_x_minus[k, 0], merging.drop_x_plus[k, 0]),
                            (1, merging.drop_x_minus[k, 1], merging.drop_x_plus[k, 1]))
    at = merging.wall(merge)
    k = row_at(merging, merge)
    assert at.drops == ((0, merging.drop_x_minus[k, 0], merging.drop_x_plus[k, 1]),)  # one drop, both spans


def test_each_drop_holds_its_volume_under_the_wall(merging):
    """V_hat = the integral of h over the drop (h in units of H0): at each kept profile, each
    drop's interval under the profile holds that drop's volume (0.2; 0.4 once merged), to the
    linear interpolation of h between the 201 profile points, h'' dx^2 / 8 ~ 1e-5 (measured
    2.4e-6 at worst): 1e-4."""
    for t in merging.profile_t:
        wall = merging.wall(float(t))
        for drop, lo, hi in wall.drops:
            x = np.linspace(lo, hi, 2001)
            held = np.trapezoid(np.interp(x, wall.x, wall.h), x)
            assert held == pytest.approx(merging.drop_volume[row_at(merging, t), drop], rel=1e-4), (t, drop)


# -- summary and file ---------------------------------------------------------------------


def test_the_summary_lists_the_drops_at_the_end_and_the_events(merging, front_first):
    summary = json.loads(json.dumps(merging.summary()))  # as run --json prints it
    (drop,) = summary["drops"]
    assert drop["index"] == 0 and drop["x_plus"] == pytest.approx(1.0, abs=1e-9)
    assert drop["volume"] == pytest.approx(0.4, rel=1e-12)  # the two drops' liquid, held to round-off
    merged, left = summary["events"]
    assert merged == {"t": merged["t"], "kind": "merged", "drops": [0, 1]}
    assert left["kind"] == "left" and left["end"] == 1 and left["t_07"] == merging.t_X(0.7, drop=0)
    events = front_first.summary()["events"]
    assert [e["t_07"] for e in events] == [None, front_first.t_X(0.7, drop=0)]
    assert front_first.summary()["volume_drift"] < 1e-12  # a departure is no drift (measured 7e-16)


def test_a_train_reads_back_from_its_file(merging, tmp_path):
    loaded = bf.Result.load(merging.save(tmp_path / "train.npz"))
    for name in ("drop_x_minus", "drop_x_plus", "drop_dx_minus", "drop_dx_plus", "drop_volume"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(merging, name))
    assert loaded.transitions == merging.transitions
    assert loaded.summary()["events"] == merging.summary()["events"]
    assert loaded.t_X(0.7, drop=0) == merging.t_X(0.7, drop=0)
    t = 0.5 * float(merging.t[-1])
    assert loaded.wall(t).drops == merging.wall(t).drops


def test_a_single_drop_file_written_before_trains_reads_as_one_drop(tmp_path):
    one = bf.run({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}})
    data = dict(np.load(one.save(tmp_path / "new.npz")))
    for name in ("drop_x_minus", "drop_x_plus", "drop_dx_minus", "drop_dx_plus", "drop_volume"):
        del data[name]
    meta = json.loads(str(data["meta"]))
    meta.pop("transitions")
    meta["summary"] = {k: v for k, v in meta["summary"].items() if k not in ("drops", "events")}
    data["meta"] = np.array(json.dumps(meta))
    np.savez(tmp_path / "old.npz", **data)
    old = bf.Result.load(tmp_path / "old.npz")
    np.testing.assert_array_equal(old.drop_x_plus[:, 0], one.x_plus)
    assert old.summary()["events"] == one.summary()["events"]
    assert old.summary()["drops"] == one.summary()["drops"]
    assert old.t_X(0.7, drop=0) == one.t_X(0.7)


def test_a_drop_the_scene_did_not_have_is_an_error(merging):
    with pytest.raises(ValueError, match="drop 2: the scene had drops 0 to 1"):
        merging.t_X(0.7, drop=2)


#: MERGING converged (degree 48, rtol 1e-11; rtol 1e-10 agrees to 1e-12): t_0.7 of the merged
#: drop, which sets out from the merge (its front jumps across 0.7 there) and leaves at the end.
MERGING_T07 = 0.0534219386


def test_a_way_that_sets_out_at_a_merge_carries_both_event_times_errors(merging):
    """t_0.7 measured from a merge is a difference of two event times whose errors do not cancel
    (the merge 1.8e-7 early, the end 1.0e-6 late): its estimate bounds the error where the way
    alone (5.5e-7) does not."""
    way = merging.way_out(0.7)
    assert any(e["kind"] == "merged" and e["t"] == way[0] for e in merging.events())
    error = abs(merging.t_X(0.7) - MERGING_T07)
    assert error > 1e-6  # measured 1.2e-6: the case the way alone misses
    assert error <= merging.t_X_error(0.7)
