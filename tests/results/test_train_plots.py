"""Drawing a train: every drop in the paths, the snapshots and the frames, its merges and
departures marked; a single drop's figure as it was."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.collections import PolyCollection

import bendoframe as bf
from bendoframe.cli import main
from bendoframe.results import drop_paths
from bendoframe.results.plots.animation import frame_times, frames
from bendoframe.results.plots.run_figure import draw
from bendoframe.results.plots.train_marks import drop_colour, event_note
from bendoframe.results.plots.units import axes_for

PIL = pytest.importorskip("PIL.Image")


@pytest.fixture(scope="module")
def merging() -> bf.Result:
    return bf.run("example:two_drops")


def dotted_verticals(ax) -> list[float]:
    """The x of each vertical dotted line in ``ax`` (the event markers)."""
    return [line.get_xdata()[0] for line in ax.lines
            if line.get_linestyle() == ":" and len(set(line.get_xdata())) == 1]


def test_the_figure_draws_every_drop_and_marks_each_event(merging):
    fig = draw(merging)
    paths, speed, *snapshots = fig.axes
    labels = [line.get_label() for line in paths.lines]
    assert "drop 0" in labels and "drop 1" in labels
    events = drop_paths.events(merging)
    for ax in (paths, speed):
        assert dotted_verticals(ax) == pytest.approx([e["t"] for e in events], abs=0)
        assert [t.get_text() for t in ax.texts if t.get_text() in ("0+1", "0 out")] == ["0+1", "0 out"]
    # drop 1's path ends at the merge; drop 0's goes on to the end as the merged drop's
    (front_1,) = [line for line in paths.lines if line.get_label() == "drop 1"]
    (front_0,) = [line for line in paths.lines if line.get_label() == "drop 0"]
    assert front_1.get_xdata()[-1] == events[0]["t"] and front_0.get_xdata()[-1] == merging.t[-1]
    # the first snapshot holds both drops, each in its colour; the last, at the end, one
    first, last = (
        [c for c in ax.collections if isinstance(c, PolyCollection)] for ax in (snapshots[0], snapshots[-1]))
    assert len(first) == 2 and len(last) == 1
    assert [tuple(np.round(c.get_facecolor()[0][:3], 3)) for c in first] == [
        tuple(np.round(rgb(drop_colour(k)), 3)) for k in (0, 1)]


def rgb(name: str) -> tuple[float, float, float]:
    from matplotlib.colors import to_rgb

    return to_rgb(name)


def test_a_single_drops_figure_has_no_event_marks():
    one = bf.run({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}})
    paths, speed, *_ = draw(one).axes
    assert [line.get_label() for line in paths.lines] == [r"$x_+$", r"$x_-$"]
    assert dotted_verticals(paths) == [] and dotted_verticals(speed) == []


def test_plot_and_animate_write_a_train(merging, tmp_path):
    saved = merging.save(tmp_path / "two.npz")
    png, gif = tmp_path / "two.png", tmp_path / "two.gif"
    assert main(["plot", str(saved), "-o", str(png)]) == 0
    image = np.asarray(PIL.open(png).convert("RGB"), dtype=float)
    # drop 1 in the snapshots: its colour at the channel's alpha of 0.55 over white
    shaded = 255.0 - 0.55 * (255.0 - 255.0 * np.array(rgb(drop_colour(1))))
    assert np.mean(np.all(np.abs(image - shaded) < 3, axis=-1)) > 0.01  # a few per cent of the figure
    assert main(["animate", str(saved), "-o", str(gif), "--fps", "10", "--duration", "1"]) == 0
    assert PIL.open(gif).n_frames == 10
    assert main(["plot", "example:two_drops", "-o", str(tmp_path / "run.png")]) == 0  # a scene run first


def test_a_frame_after_a_merge_notes_it(merging):
    """The same frames with the event log emptied differ only by the note: nowhere before the
    merge, and after it only in the note's corner (the right of the frame's top)."""
    times = frame_times(merging, fps=10, duration=5)
    merge = drop_paths.events(merging)[0]["t"]
    k = int(np.searchsorted(times, merge))  # the first frame after the merge
    picked = times[[k - 1, k]]
    noted = list(frames(merging, picked))
    silent = list(frames(dataclasses.replace(merging, transitions=[]), picked))
    assert np.array_equal(noted[0], silent[0])
    changed = np.any(noted[1] != silent[1], axis=-1)
    rows, cols = np.nonzero(changed)
    height, width = changed.shape
    assert rows.size and rows.max() < 0.25 * height and cols.min() > 0.5 * width


def test_the_note_says_what_happened_and_when():
    events = [{"t": 0.485, "kind": "merged", "drops": [0, 1]}, {"t": 0.539, "kind": "left", "drops": [0], "end": 1}]
    units = axes_for(bf.Result(**{name: np.zeros((1, 1)) if name.startswith("drop_") else np.zeros(1)
                                  for name in bf.Result.names()}))
    assert event_note(events, 0.49, 0.1, units) == r"drops 0 and 1 merge at t = 0.485 $\tau_c$"
    assert event_note(events, 0.539, 0.1, units) == (r"drops 0 and 1 merge at t = 0.485 $\tau_c$; "
                                                      r"drop 0 leaves by x = 1 at t = 0.539 $\tau_c$")
    assert event_note(events, 0.6, 0.05, units) == "" and event_note(events, 0.4, 0.1, units) == ""
