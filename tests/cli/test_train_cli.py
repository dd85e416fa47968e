"""A train through the command line: ``bendoframe run`` reports its drops and events, ``--set``
moves one drop, and what cannot run a train is refused with exit 2 and one line."""

from __future__ import annotations

import json

import pytest
from cli_process import fork_cli

import bendoframe as bf

TWO = "example:two_drops"


def run(tmp_path, *args):
    return fork_cli(["run", TWO, "--no-save", *args], tmp_path, timeout=120)


def test_run_json_gives_the_drops_at_the_end_and_the_events(tmp_path):
    out = run(tmp_path, "--json")
    assert out.status == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["status"] == "reached_x1"
    assert [d["index"] for d in summary["drops"]] == [0]
    assert set(summary["drops"][0]) == {"index", "x_minus", "x_plus", "volume"}
    merged, left = summary["events"]
    assert merged["kind"] == "merged" and merged["drops"] == [0, 1] and set(merged) == {"t", "kind", "drops"}
    assert left["kind"] == "left" and left["drops"] == [0] and left["end"] == 1
    assert set(left) == {"t", "kind", "drops", "end", "t_07"}
    assert left["t"] == summary["t"] and left["t_07"] == summary["t_07"]  # the drop that ended the run


def test_the_text_summary_lists_the_drops_and_the_events(tmp_path):
    out = run(tmp_path)
    assert out.status == 0, out.stderr
    lines = out.stdout.splitlines()
    assert any(line.startswith("drop 0 ") and "volume 0.4" in line for line in lines), out.stdout
    assert any(line.startswith("merged ") and "drops 0 and 1, as drop 0" in line for line in lines), out.stdout
    assert any(line.startswith("left ") and "drop 0 by x = 1; its t_0.7 " in line for line in lines), out.stdout


def test_set_moves_one_drop(tmp_path):
    """drop 1 starts at 0.9: it leaves first, alone, and drop 0 follows."""
    out = run(tmp_path, "--json", "--set", "drops.1.x_plus=0.9")
    assert out.status == 0, out.stderr
    events = json.loads(out.stdout)["events"]
    assert [(e["kind"], e["drops"], e["end"]) for e in events] == [("left", [1], 1), ("left", [0], 1)]
    assert events[0]["t_07"] is None and events[1]["t_07"] > 0  # drop 1 started beyond 0.7


def test_a_single_drop_summary_reads_as_it_did(tmp_path):
    """One drop: the same lines as before trains (no drop or event lines)."""
    out = fork_cli(["run", "example:reference_4_digits", "--no-save"], tmp_path, timeout=120)
    assert out.status == 0, out.stderr
    assert not any(line.startswith(("drop ", "merged ", "left ")) for line in out.stdout.splitlines())


@pytest.mark.parametrize(
    ("overrides", "words"),
    [
        (["numerics.discretiser=finite-volume"], ["numerics.discretiser", "'finite-volume'", "a train of 2"]),
        (['physics.effects=[{ name = "evaporation", rate = 0.01 }]'], ["numerics.discretiser", "physics.effects"]),
        (['physics.wetting={ name = "hysteresis", theta_advancing = 40, theta_receding = 20, theta_ref = 30 }'],
         ["numerics.discretiser", "physics.wetting"]),
        (["drops.1.x_plus=0.6"], ["drops.1.x_plus", "overlap"]),
        (["drops.0.x_plus=0.8"], ["drops.1.x_plus", "must lie beyond drops.0.x_plus"]),
    ],
)
def test_what_cannot_run_a_train_exits_2_with_one_line(tmp_path, overrides, words):
    out = run(tmp_path, *(arg for o in overrides for arg in ("--set", o)))
    assert out.status == 2, (out.stdout, out.stderr)
    assert len(out.lines) == 1 and "Traceback" not in out.stderr, out.stderr
    for word in words:
        assert word in out.stderr, out.stderr


def test_a_train_on_a_scheme_without_trains_is_refused_before_it_runs():
    scene = bf.load_scene(TWO, ["numerics.discretiser=finite-volume"])
    with pytest.raises(bf.SceneError, match="'finite-volume' runs one drop, not a train of 2"):
        bf.run_scene(scene)


def test_a_laboratory_train_reports_its_events_in_seconds_too(tmp_path):
    """Each drop's volume in microlitres; the events' times in tau_c and in seconds, tau_c =
    mu L^2 / (gamma H0) = 0.048 * 0.027^2 / (0.022 * 215e-6) s by hand."""
    lab = {"youngs_modulus": "63 GPa", "strip_thickness": "180 um", "wall_separation": "430 um",
           "length": "27 mm", "width": "5 mm", "viscosity": "48 mPa s", "surface_tension": "22 mN/m",
           "contact_angle": "0 deg"}
    (tmp_path / "lab.json").write_text(json.dumps({
        "laboratory": lab, "drops": [{"volume": "10 uL", "x_plus": 0.45}, {"volume": 10, "x_plus": 0.8}],
        "numerics": {"discretiser": {"degree": 12}}}))
    out = fork_cli(["run", "lab.json", "--no-save"], tmp_path, timeout=120)
    assert out.status == 0, out.stderr
    tau = 0.048 * 0.027**2 / (0.022 * 215e-6)
    (first, *_) = [line for line in out.stdout.splitlines() if line.startswith("left ")]
    t, seconds = (float(v) for v in first.split("t = ")[1].split(" s)")[0].split(" ("))
    assert seconds == pytest.approx(t * tau, rel=1e-5)  # both printed to six digits
    assert "drop 1 by x = 1" in first
