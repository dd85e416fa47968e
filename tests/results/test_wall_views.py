"""The strips drawn as the gap +-h or, where that hides them, as the deflection w = h - h0
from the undeformed half-gap the result keeps; chosen by size, or forced."""

from __future__ import annotations

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.cli import main
from bendoframe.results.plots.animation import frame_figure
from bendoframe.results.plots.run_figure import draw
from bendoframe.results.plots.units import axes_for
from bendoframe.results.plots.wall_view import SMALL, deflection_label, wall_view

FAST = {"discretiser": {"name": "spectral-pressure", "degree": 8}}
PAPER = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "numerics": FAST}
DEFLECTION = r"$w = h - h_0$ ($\times 10^{-3}$)"


@pytest.fixture(scope="module")
def doubly_clamped() -> bf.Result:
    """Clamped at both ends the strip bends by 0.7 % of the gap (the drop drifts to the centre)."""
    return bf.run(PAPER, channel__support="clamped-clamped", run__t_end=5.0)


@pytest.fixture(scope="module")
def paper() -> bf.Result:
    return bf.run(PAPER)


def strips(ax) -> list:
    """The solid strip lines of a snapshot or frame (not its dotted centre line)."""
    return [line for line in ax.lines if line.get_linestyle() == "-" and len(line.get_xdata()) > 2]


def test_a_small_deflection_is_drawn_as_w_on_its_own_scale(doubly_clamped):
    w = doubly_clamped.profile_h - doubly_clamped.profile_h0
    assert 1e-3 < np.max(np.abs(w)) < 1e-2  # 0.7 % of the gap: flat lines on the +-h scale
    fig = draw(doubly_clamped)
    first, *_, last = fig.axes[2:]
    assert first.get_ylabel() == DEFLECTION
    (strip,) = strips(last)  # one strip: w of the upper one (the lower is its mirror)
    np.testing.assert_allclose(strip.get_ydata(), w[-1] * 1e3, rtol=1e-12)
    low, high = last.get_ylim()
    assert low < 1e3 * w.min() and high > 0.0 and high - low < 12.0  # the deflection fills the panel


def test_the_view_is_chosen_by_the_largest_deflection_and_can_be_forced(paper, doubly_clamped):
    units = axes_for(paper)
    assert np.max(np.abs(paper.profile_h - paper.profile_h0)) > SMALL  # the paper's strip closes the gap
    assert wall_view(paper, units).kind == "gap"
    assert wall_view(doubly_clamped, units).kind == "deflection"
    gap = draw(doubly_clamped, walls="gap").axes[2]
    assert gap.get_ylabel() == r"$\pm h/H_0$" and len(strips(gap)) == 2
    forced = draw(paper, walls="deflection").axes
    (strip,) = strips(forced[-1])
    assert forced[2].get_ylabel() == r"$w = h - h_0$ ($\times 10^{-1}$)"  # |w| up to 0.75
    np.testing.assert_allclose(strip.get_ydata(), (paper.profile_h[-1] - 1.0) * 10.0, rtol=1e-12)
    with pytest.raises(ValueError, match="walls: one of auto, gap, deflection"):
        draw(paper, walls="both")


def test_a_frame_draws_the_deflection_too(doubly_clamped):
    fig, show = frame_figure(doubly_clamped, window=0.0)
    show(float(doubly_clamped.t[-1]))
    ax = fig.axes[0]
    assert ax.get_ylabel() == DEFLECTION
    (strip,) = strips(ax)
    np.testing.assert_allclose(strip.get_ydata(), 1e3 * (doubly_clamped.profile_h[-1] - doubly_clamped.profile_h0))
    fig, show = frame_figure(doubly_clamped, window=0.0, walls="gap")
    show(0.0)
    assert fig.axes[0].get_ylabel() == r"$\pm h/H_0$"


def test_the_deflection_is_from_the_geometrys_own_undeformed_gap():
    """A taper's h0 = 1 + alpha x is kept with the profiles, and read back from the file; a file
    written before it was kept takes the wall at t = 0, the undeformed channel."""
    taper = bf.run(PAPER, channel__geometry={"name": "linear-taper", "alpha": 0.1}, run__t_end=0.1)
    np.testing.assert_array_equal(taper.profile_h0, 1.0 + 0.1 * taper.profile_x)
    (strip,) = strips(draw(taper, walls="deflection").axes[-1])
    power = np.floor(np.log10(np.max(np.abs(taper.profile_h - taper.profile_h0))))
    np.testing.assert_allclose(strip.get_ydata(), (taper.profile_h[-1] - taper.profile_h0) / 10**power)


def test_a_result_file_keeps_h0_and_an_older_one_reads_it_from_the_first_wall(doubly_clamped, tmp_path):
    saved = doubly_clamped.save(tmp_path / "cc.npz")
    np.testing.assert_array_equal(bf.Result.load(saved).profile_h0, doubly_clamped.profile_h0)
    data = dict(np.load(saved))
    del data["profile_h0"]
    np.savez(tmp_path / "old.npz", **data)
    np.testing.assert_array_equal(bf.Result.load(tmp_path / "old.npz").profile_h0, doubly_clamped.profile_h[0])


def test_the_label_states_the_scale_and_a_laboratory_runs_unit():
    assert deflection_label(-3, "") == DEFLECTION
    assert deflection_label(-4, "mm") == r"$w = h - h_0$ ($\times 10^{-4}$ mm)"
    assert deflection_label(0, "") == r"$w = h - h_0$"


def test_plot_and_animate_take_walls(doubly_clamped, tmp_path, capsys):
    saved = doubly_clamped.save(tmp_path / "cc.npz")
    assert main(["plot", str(saved), "-o", str(tmp_path / "cc.png"), "--walls", "gap"]) == 0
    assert main(["animate", str(saved), "-o", str(tmp_path / "cc.gif"), "--walls", "deflection",
                 "--fps", "2", "--duration", "1"]) == 0
    with pytest.raises(SystemExit):
        main(["plot", str(saved), "--walls", "both"])
    assert "invalid choice: 'both'" in capsys.readouterr().err
