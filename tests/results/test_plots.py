"""Looking at a run: the wall at any time, ``bendoframe plot`` and ``animate``, the
profiles spread over the run, and the progress bar on a terminal only."""

from __future__ import annotations

import os
import pty
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.cli import main

PIL = pytest.importorskip("PIL.Image")

FAST = {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6, "atol": 1e-9}
SCENE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "numerics": FAST}


@pytest.fixture(scope="module")
def result() -> bf.Result:
    return bf.run(SCENE)


@pytest.fixture(scope="module")
def saved(result, tmp_path_factory) -> Path:
    return result.save(tmp_path_factory.mktemp("run") / "run.npz")


def not_blank(image) -> None:
    """At least 2 % of the pixels differ from the background, in more than two colours."""
    pixels = np.asarray(image.convert("RGB"), dtype=float)
    background = pixels[0, 0]
    drawn = np.any(np.abs(pixels - background) > 30, axis=-1)
    assert drawn.mean() > 0.02, drawn.mean()
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 2


# -- the wall at any time -----------------------------------------------------------------


def test_wall_at_the_start_is_the_flat_channel(result):
    # finite volumes start exactly flat: h(x, 0) = h0 = 1, the parallel channel at rest
    fv = bf.run(SCENE, numerics={"discretiser": {"name": "finite-volume", "cells": 16}, "rtol": 1e-5, "atol": 1e-8},
                run__t_end=1e-3)
    np.testing.assert_allclose(fv.wall(0.0).h, 1.0, rtol=0, atol=1e-14)  # round-off only
    # the spectral scheme starts as flat as a polynomial pressure allows (its
    # initial_state module): the misfit is its t = 0+ boundary layer, measured 1.3e-6
    wall = result.wall(0.0)
    np.testing.assert_allclose(wall.h, 1.0, rtol=0, atol=1e-5)
    assert (wall.x_minus, wall.x_plus) == pytest.approx((0.4, 0.7), abs=1e-15)


def test_wall_at_the_end_is_the_last_profile_and_holds_the_drop_volume(result):
    end = float(result.t[-1])
    wall = result.wall(end)
    np.testing.assert_array_equal(wall.h, result.profile_h[-1])
    assert wall.x_plus == result.x_plus[-1] == pytest.approx(1.0, abs=1e-12)  # reached_x1
    # independent check: the drop's volume (eq. S18 conserves it) from the drawn wall, by
    # the trapezoid rule on the 201-point grid: error ~ dx^2 |h''| / 12 ~ 1e-5, so 1e-3
    inside = np.linspace(wall.x_minus, wall.x_plus, 2001)
    volume = np.trapezoid(np.interp(inside, wall.x, wall.h), inside)
    assert volume == pytest.approx(0.3, rel=1e-3)


def test_wall_between_profiles_interpolates_and_refuses_times_outside_the_run(result):
    t0, t1 = result.profile_t[3], result.profile_t[4]
    mid = result.wall(0.5 * (t0 + t1)).h
    np.testing.assert_allclose(mid, 0.5 * (result.profile_h[3] + result.profile_h[4]), rtol=1e-12)
    with pytest.raises(ValueError, match="outside the run"):
        result.wall(float(result.t[-1]) * 1.01)


def test_profiles_are_spread_over_the_run_not_over_t_end():
    """t_end = 1000 but the drop leaves at t ~ 1: profiles = 5 used to give one, at t = 0."""
    run = bf.run(SCENE, run__profiles=5)
    assert run.status == bf.Status.REACHED_X1 and run.t[-1] < 2.0
    t = run.profile_t
    assert 3 <= t.size <= 6  # between half the budget and the budget, plus the final state
    assert t[0] == 0.0 and t[-1] == run.t[-1]
    assert np.max(np.diff(t)) <= 0.5 * t[-1]  # no gap over half the run


def test_profiles_are_even_when_the_steps_are_long():
    """Radau's steps span many slots late in a run: the slots it skips are filled from its
    interpolant, so the kept profiles are between half the budget and the budget, and the
    widest gap between them is two slot widths at most (at most 1/16 of the run at 32)."""
    run = bf.run(SCENE, numerics__method="Radau", numerics__rtol=1e-4, numerics__atol=1e-7)
    assert run.stats["steps"] < 40  # long steps: the case this is about
    t = run.profile_t
    assert 17 <= t.size <= 33
    assert np.max(np.diff(t)) <= run.t[-1] / 16


def test_wall_menisci_between_steps_follow_the_model_not_a_chord():
    """Between two recorded states the menisci follow the cubic of their recorded speeds
    (the model's, eq. S18): in the longest step of a Radau run (rtol 1e-5, h = 0.12) they
    agree with a BDF run at rtol 1e-10 (526 steps) to 1e-5 (measured 7e-7 and 2.5e-6, the
    interpolant's h^4 |x''''| / 384), where the chord between the two states is off by
    7e-5 and 2e-4; and the recorded back speed is the fine run's x_-(t) differenced (at the
    default degree 16: at degree 8 the pointwise speed q / h and the path's slope part by
    1e-2 late in the run; at degree 16 they agree to 8e-5, the difference's own error)."""
    coarse = bf.run(SCENE, numerics__method="Radau", numerics__rtol=1e-5, numerics__atol=1e-8, numerics__discretiser__degree=16)
    fine = bf.run(SCENE, numerics__method="BDF", numerics__rtol=1e-10, numerics__atol=1e-13, numerics__discretiser__degree=16)
    k = int(np.argmax(np.diff(coarse.t)))
    t = 0.5 * (coarse.t[k] + coarse.t[k + 1])
    for side in ("x_minus", "x_plus"):
        reference = np.interp(t, fine.t, getattr(fine, side))
        assert getattr(coarse.wall(t), side) == pytest.approx(reference, abs=1e-5), side
        chord = np.interp(t, coarse.t, getattr(coarse, side))
        assert abs(chord - reference) > 10 * abs(getattr(coarse.wall(t), side) - reference)
    late = slice(int(np.searchsorted(coarse.t, 0.1 * coarse.t[-1])), -1)  # past the start-up
    differenced = np.interp(coarse.t[late], fine.t, np.gradient(fine.x_minus, fine.t))
    assert np.max(np.abs(coarse.dx_minus[late] - differenced)) < 1e-3


def test_a_result_file_without_the_back_speed_reads_back_with_it_differenced(result, tmp_path):
    """Files written before dx_-/dt was recorded: the centred difference of x_-(t) on the
    steps, within its own error (~2 % late in a run at rtol 1e-6) of the recorded speed."""
    data = dict(np.load(result.save(tmp_path / "r.npz")))
    del data["dx_minus"]
    np.savez(tmp_path / "old.npz", **data)
    old = bf.Result.load(tmp_path / "old.npz")
    late = slice(int(np.searchsorted(result.t, 0.1 * result.t[-1])), -2)  # centred, past the start-up
    back = result.dx_minus[late]
    assert np.max(np.abs(old.dx_minus[late] - back)) < 3e-2 * np.max(np.abs(back))


def test_speeds_and_table(result):
    back, front = result.speeds()
    assert front.shape == back.shape == result.t.shape
    # the drop's length changes slowly: the mean of the two speeds is the front's speed
    # up to d(x_+ - x_-)/dt, checked by the change of length over the run
    table = result.to_dataframe()
    assert list(table.columns[:5]) == ["t", "x_minus", "x_plus", "dx_minus", "dx_plus"]
    length = table["x_plus"] - table["x_minus"]
    assert np.trapezoid(table["dx_plus"] - table["dx_minus"], table["t"]) == pytest.approx(
        length.iloc[-1] - length.iloc[0], abs=2e-3)  # integrated speeds give the paths


# -- bendoframe plot ----------------------------------------------------------------------


@pytest.mark.parametrize("suffix", [".png", ".pdf"])
def test_plot_writes_the_format_of_its_suffix(saved, tmp_path, suffix, capsys):
    out = tmp_path / f"run{suffix}"
    assert main(["plot", str(saved), "-o", str(out)]) == 0
    head = out.read_bytes()[:64]
    if suffix == ".png":
        not_blank(PIL.open(out))
    else:
        assert head.startswith(b"%PDF" if suffix == ".pdf" else b"<?xml")
    assert capsys.readouterr().out.strip() == str(out)


def test_plot_runs_a_scene_first(tmp_path):
    scene = tmp_path / "s.json"
    scene.write_text(__import__("json").dumps(SCENE))
    out = tmp_path / "s.svg"
    assert main(["plot", str(scene), "-o", str(out), "--set", "drop.volume=0.2"]) == 0
    assert out.read_bytes().startswith(b"<?xml") and b"<svg" in out.read_bytes()[:1000]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-o", "x.jpg"], "a plot is .png, .svg, .pdf"),
        (["--snapshots", "50"], "--snapshots must be a whole number in 2 <= --snapshots <= 12"),
    ],
)
def test_plot_refuses_bad_options_in_one_line(saved, tmp_path, args, message, capsys):
    assert main(["plot", str(saved), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_plot_refuses_a_file_that_is_not_a_result(tmp_path, capsys):
    bogus = tmp_path / "bogus.npz"
    bogus.write_bytes(b"not a zip")
    assert main(["plot", str(bogus)]) == 2
    assert "not a bendoframe result file" in capsys.readouterr().err


# -- bendoframe animate -------------------------------------------------------------------


def test_animate_gif_has_the_frames_and_duration_asked(saved, tmp_path):
    out = tmp_path / "run.gif"
    assert main(["animate", str(saved), "-o", str(out), "--fps", "10", "--duration", "1.5"]) == 0
    gif = PIL.open(out)
    assert gif.n_frames == 15  # fps x duration
    durations = []
    for k in range(gif.n_frames):
        gif.seek(k)
        durations.append(gif.info["duration"])
        if k in (0, gif.n_frames - 1):
            not_blank(gif)
    assert sum(durations) == 1500  # ms: 15 frames of 100 ms
    assert not list(tmp_path.glob(".*"))  # no temporary file left


def test_animate_mp4_has_the_frames_and_duration_asked(saved, tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "run.mp4"
    assert main(["animate", str(saved), "-o", str(out), "--fps", "8", "--duration", "1"]) == 0
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 8
    assert seconds == pytest.approx(1.0, abs=0.01)


def test_animate_refuses_a_format_it_cannot_write(saved, capsys):
    assert main(["animate", str(saved), "-o", "run.avi"]) == 2
    assert "an animation is .gif or .mp4" in capsys.readouterr().err


# -- the progress bar ---------------------------------------------------------------------


# A run long enough (~500 steps, ~0.4 s) for tqdm to redraw the bar after its first frame
# (it redraws at most every 0.1 s); at SCENE's setting the run can end before that.
PROGRESS_SCENE = {**SCENE, "numerics": {"rtol": 1e-9, "atol": 1e-12}}


def _run_cli(stderr_is_terminal: bool, tmp_path: Path) -> str:
    scene = tmp_path / "s.json"
    scene.write_text(__import__("json").dumps(PROGRESS_SCENE))
    # the bar waits a second before it draws (progress.DELAY_S); here it draws at once
    env = {**os.environ, "BENDOFRAME_PROGRESS_DELAY": "0"}
    command = [sys.executable, "-m", "bendoframe.cli", "run", str(scene), "--no-save"]
    if not stderr_is_terminal:
        done = subprocess.run(command, capture_output=True, env=env, timeout=120, check=False)
        assert done.returncode == 0
        return done.stderr.decode()
    master, slave = pty.openpty()
    import fcntl
    import termios

    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))  # an 80 x 24 terminal
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=slave, env=env)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    proc.communicate(timeout=120)
    os.close(master)
    assert proc.returncode == 0
    return b"".join(chunks).decode(errors="replace")


def test_progress_bar_on_a_terminal_and_not_in_a_pipe(tmp_path):
    on_terminal = _run_cli(True, tmp_path)
    assert "%|" in on_terminal and "x+ = " in on_terminal
    assert _run_cli(False, tmp_path) == ""


def test_a_result_read_from_file_draws_the_same_wall(result, saved):
    loaded = bf.Result.load(saved)
    t = 0.37 * float(result.t[-1])
    np.testing.assert_array_equal(loaded.wall(t).h, result.wall(t).h)


def test_a_laboratory_run_is_drawn_in_seconds_and_millimetres():
    from bendoframe.results.plots.run_figure import draw

    lab = {"youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
           "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022, "contact_angle": 0.0, "drop_volume": 15.0}
    run = bf.run({"laboratory": lab, "drop": {"x_plus": 0.7}, "numerics": FAST, "run": {"t_end": 0.05}})
    tau = run.derived["capillary_time_s"]
    table = run.to_dataframe()
    np.testing.assert_allclose(table["t_s"], table["t"] * tau, rtol=1e-15)
    np.testing.assert_allclose(table["x_plus_mm"], table["x_plus"] * 27.0, rtol=1e-15)
    fig = draw(run)
    assert fig.axes[0].get_xlabel() == "t (s)" and fig.axes[0].get_ylabel() == "x (mm)"
    assert fig.axes[2].get_ylabel() == r"$\pm h$ (mm)"


class _Echo:
    """A stand-in system whose 'profile' is the state itself, to watch what is kept."""

    @staticmethod
    def profile(y, x):
        return np.array(y, dtype=float)

    @staticmethod
    def profiles(states, x):
        return np.array(states, dtype=float)


@pytest.mark.parametrize("flush_every", [0, 97])  # 97: a state change now and then
def test_profile_record_keeps_between_half_and_all_of_its_budget_evenly(flush_every):
    from bendoframe.solver.profile_record import ProfileRecord

    budget, t_end = 16, 1000.0
    record = ProfileRecord(budget, np.empty(0), t_end)
    echo = _Echo()
    times = np.concatenate([[0.0], np.cumsum(np.full(5000, 1e-3))])  # 5000 steps to t = 5
    for k, t in enumerate(times):
        record.step(echo, t, [t])
        if flush_every and k % flush_every == 0:
            record.flush()
    record.finish(echo, times[-1], [times[-1]])
    kept = np.array(record.t)
    assert budget // 2 <= kept.size - 1 <= budget  # plus the final state
    assert kept[0] == 0.0 and kept[-1] == times[-1]
    np.testing.assert_array_equal(np.array(record.h)[:, 0], kept)  # each profile is its own state
    gaps = np.diff(kept[:-1])
    # evenly spaced: the slot width, to within one step (1e-3), over a run the end of which
    # was not known in advance (t_end = 1000 is 200 times the run)
    assert gaps.max() - gaps.min() <= 1e-3 + 1e-12
