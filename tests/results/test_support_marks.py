"""The support drawn where it holds the strip, read from the support's own conditions (as the
run recorded them): a clamp at x = 0 on the paper's strip, one at each end when doubly
clamped, a pin where the strip is pinned, nothing at a free end."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import load_plugins
from bendoframe.interfaces import DEFLECTION, MOMENT, SHEAR, SLOPE, EndConditions
from bendoframe.results.plots.animation import frame_figure
from bendoframe.results.plots.run_figure import draw

FAST = {"discretiser": {"name": "spectral-pressure", "degree": 8}}
PAPER = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "numerics": FAST}


def frame(result: bf.Result):
    fig, show = frame_figure(result, window=0.0)
    show(0.5 * float(result.t[-1]))
    return fig.axes[0]


def mark_places(ax, gid: str) -> list[tuple[float, float]]:
    """(x, y) of each mark ``gid`` ("clamp": a block's centre; "pin": the marker), sorted."""
    if gid == "clamp":
        places = [(p.get_x() + 0.5 * p.get_width(), p.get_y() + 0.5 * p.get_height())
                  for p in ax.patches if p.get_gid() == "clamp"]
    else:
        places = [(line.get_xdata()[0], line.get_ydata()[0]) for line in ax.lines if line.get_gid() == "pin"]
    return sorted((round(float(x), 6), round(float(y), 6)) for x, y in places)


@pytest.mark.parametrize(("rows", "kind"), [
    ((DEFLECTION, SLOPE), "clamped"), ((DEFLECTION, MOMENT), "pinned"), ((SLOPE, SHEAR), "sliding"),
    ((MOMENT, SHEAR), "free"), ((DEFLECTION + SLOPE, DEFLECTION - SLOPE), "clamped"),
])
def test_an_end_is_named_by_what_its_conditions_fix(rows, kind):
    assert EndConditions(np.array(rows)).kind == kind


def test_the_paper_strip_is_clamped_at_x_0_on_both_strips_in_every_view():
    run = bf.run(PAPER)
    assert run.ends == ("clamped", "free")
    ax = frame(run)
    clamps = mark_places(ax, "clamp")
    assert [x for x, _ in clamps] == [-0.02, -0.02]  # beyond x = 0, where the strips are held
    assert [y for _, y in clamps] == [-1.0, 1.0]  # at h0(0) = 1: a clamped end does not move
    assert ax.get_xlim()[0] < -0.03 and ax.get_xlim()[1] == 1.0  # room for the clamp, none at the free end
    assert mark_places(ax, "pin") == []
    for snapshot in draw(run).axes[2:]:
        assert mark_places(snapshot, "clamp") == clamps


def test_a_doubly_clamped_strip_has_a_clamp_at_each_end():
    run = bf.run(PAPER, channel__support="clamped-clamped", run__t_end=2.0)
    assert run.ends == ("clamped", "clamped")
    clamps = mark_places(frame(run), "clamp")  # the deflection view: one strip, at w = 0
    assert clamps == [(-0.02, 0.0), (1.02, 0.0)]


def test_a_pinned_end_is_drawn_as_a_pin():
    plugins = load_plugins((str(SUPPORT_PLUGINS / "pinned_free.py"),))
    run = bf.run_scene(bf.validate({**PAPER, "channel": {"support": "pinned-clamped"}, "run": {"t_end": 0.2},
                                    "drop": {"volume": 0.2, "x_plus": 0.45}}, plugins))
    assert run.ends == ("pinned", "clamped")
    ax = frame(run)
    pins, clamps = mark_places(ax, "pin"), mark_places(ax, "clamp")
    assert pins and {x for x, _ in pins} == {0.0}  # on the strip's end: a pin holds it there
    assert clamps and {x for x, _ in clamps} == {1.02}


def test_a_result_file_keeps_the_ends_and_an_older_one_draws_none(tmp_path):
    run = bf.run(PAPER, channel__support="clamped-clamped", run__t_end=0.5)
    assert bf.Result.load(run.save(tmp_path / "cc.npz")).ends == ("clamped", "clamped")
    older = dataclasses.replace(run, ends=None)
    ax = frame(older)
    assert mark_places(ax, "clamp") == [] and ax.get_xlim() == (0.0, 1.0)
