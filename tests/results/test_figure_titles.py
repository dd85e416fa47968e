"""What the figures say on top: nu, V_hat, a laboratory run's scales and how the run ended in
the status's own words (the ones ``bendoframe run`` prints), each end named by its support."""

from __future__ import annotations

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.cli import main
from bendoframe.host.manager import load_plugins
from bendoframe.results.plots.animation import frame_figure
from bendoframe.results.plots.run_figure import draw
from bendoframe.results.plots.titles import ending
from bendoframe.results.plots.units import axes_for

FAST = {"discretiser": {"name": "spectral-pressure", "degree": 8}}
PAPER = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "numerics": FAST}
LAB = {"youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
       "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022, "contact_angle": 0.0, "drop_volume": 5.0}


def title(result: bf.Result) -> list[str]:
    return draw(result).get_suptitle().splitlines()


def test_every_status_has_its_words():
    for status in bf.Status:
        assert status.words() and "{" not in status.words()
    assert bf.Status.REACHED_X0.words("the free end x = 0", "the clamped end x = L") == (
        "the drop left by the free end x = 0")


def test_the_title_says_how_the_run_ended_not_its_token():
    run = bf.run(PAPER)
    first, second = title(run)
    assert first == r"$\nu = 5$, $\hat V = 0.3$"
    assert second == rf"the drop left by the free end x = L at t = {run.t[-1]:.3g} $\tau_c$"
    assert "reached_x1" not in draw(run).get_suptitle()
    touched = bf.run(PAPER, physics__bendability=40.0)
    assert touched.status is bf.Status.WALLS_TOUCH
    assert title(touched)[1].startswith("the walls touched at t = ")


def test_the_words_name_the_end_by_its_support():
    """The mirrored strip (free at x = 0, clamped at x = 1; the test tree's plugin) lets the
    drop out by x = 0."""
    plugins = load_plugins((str(SUPPORT_PLUGINS / "end_supports.py"),))
    mirror = bf.run_scene(bf.validate({**PAPER, "channel": {"support": "free-clamped"},
                                       "drop": {"volume": 0.3, "x_plus": 0.6}}, plugins))
    assert mirror.status is bf.Status.REACHED_X0 and mirror.ends == ("free", "clamped")
    assert title(mirror)[1].startswith("the drop left by the free end x = 0 at t = ")


def test_a_laboratory_title_gives_its_scales_and_seconds():
    lab = bf.run({"laboratory": LAB, "drop": {"x_plus": 0.7}})
    tau = lab.derived["capillary_time_s"]
    first, second = title(lab)
    assert first == (rf"$\nu = {lab.derived['bendability']:.3g}$, $\hat V = {lab.derived['relative_volume']:.3g}$; "
                     rf"L = 27 mm, $2H_0$ = 0.43 mm, drop 5 µL, $\tau_c$ = {tau:.3g} s")
    assert second == f"the drop left by the free end x = L = 27 mm at t = {lab.t[-1] * tau:.3g} s"


def test_a_failed_run_says_why_and_a_train_which_drop():
    failed = bf.run(PAPER, numerics__max_steps=5)
    assert failed.status is bf.Status.FAILED
    assert title(failed)[1].startswith("the run failed at t = ") and "numerics.max_steps" in title(failed)[1]
    train = bf.run("example:two_drops")
    assert title(train) == [r"$\nu = 5$, 2 drops, $\hat V$ = 0.2, 0.2",
                            rf"the last drop left by the free end x = L at t = {train.t[-1]:.3g} $\tau_c$"]


def test_every_frame_is_titled_with_nu_v_hat_and_its_time():
    run = bf.run(PAPER)
    fig, show = frame_figure(run, window=0.0)
    for t in (0.0, 0.5, float(run.t[-1])):
        show(t)
        assert fig.axes[0].get_title() == rf"$\nu = 5$, $\hat V = 0.3$    t = {t:.3g} $\tau_c$"


def test_the_run_summary_says_the_same_words_where_the_run_gave_no_message(tmp_path, capsys):
    scene = tmp_path / "s.json"
    scene.write_text(__import__("json").dumps({**PAPER, "run": {"t_end": 0.05}}))
    assert main(["run", str(scene), "--no-save"]) == 0
    status = capsys.readouterr().out.splitlines()[0]
    assert status == f"status        t_end  ({bf.Status.T_END.words()})"


@pytest.mark.parametrize("status", list(bf.Status))
def test_a_title_reads_for_every_status(status):
    zeros = {name: np.zeros((2, 1)) if name.startswith("drop_") else np.zeros(2) for name in bf.Result.names()}
    zeros["t"] = np.array([0.0, 1.0])
    result = bf.Result(**zeros, status=status, message="why", ends=("clamped", "free"),
                       scene={"physics": {"bendability": 5.0}, "drop": {"volume": 0.3}})
    said = ending(result, axes_for(result))
    assert said.startswith(status.words("the clamped end x = 0", "the free end x = L"))
    assert ("why" in said) == (status is bf.Status.FAILED)
