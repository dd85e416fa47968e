"""The command line: summaries, JSON, overrides, and exit status 2 without a traceback."""

import contextlib
import io
import json
import subprocess
import sys

import pytest
from paths import EXAMPLES, SUPPORT_PLUGINS

QUICK = ["--set", "numerics.discretiser.degree=8", "--set", "numerics.rtol=1e-6", "--set", "numerics.atol=1e-9"]  # spectral, 4 digits


def bendoframe(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "bendoframe.cli", *args], cwd=cwd, capture_output=True, text=True, timeout=300,
        check=False,  # the tests read the exit status themselves
    )


def test_run_json_summary_and_result_file(tmp_path):
    out = bendoframe("run", str(EXAMPLES / "reference.toml"), *QUICK, "--json", "-o", "ref.npz", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    for key in ("status", "t", "x_minus", "x_plus", "t_07", "volume_drift", "min_gap", "wall_s"):
        assert key in summary
    assert summary["status"] == "reached_x1"
    assert summary["x_plus"] == pytest.approx(1.0, abs=1e-9)  # located by the reached_x1 event
    assert summary["t_07"] == pytest.approx(summary["t"])  # started at x_+ = 0.7: measured from t = 0
    assert (tmp_path / "ref.npz").is_file()
    assert not list(tmp_path.glob(".*.tmp"))  # the atomic write left no temporary behind


def test_set_overrides_a_field(tmp_path):
    out = bendoframe("run", str(EXAMPLES / "reference.toml"), *QUICK, "--set", "run.t_end=0.05",
                     "--json", "--no-save", cwd=tmp_path)
    assert json.loads(out.stdout)["status"] == "t_end"
    assert list(tmp_path.iterdir()) == []


def test_text_summary_for_laboratory_scene(tmp_path):
    out = bendoframe("run", str(EXAMPLES / "slips_prewetting.toml"), *QUICK, "--no-save", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "tau_c" in out.stdout and " s)" in out.stdout


@pytest.mark.parametrize(
    "override, field",
    [("drop.volume=-1", "drop.volume"), ("channel.support=nope", "channel.support"),
     ("numerics.discretiser.degree=2", "numerics.discretiser.degree"), ("bogus.key=1", "bogus")],
)
def test_bad_scene_exits_2_without_traceback(tmp_path, override, field):
    out = bendoframe("run", str(EXAMPLES / "reference.toml"), "--set", override, cwd=tmp_path)
    assert out.returncode == 2
    assert field in out.stderr
    assert "Traceback" not in out.stderr


def test_missing_scene_file_exits_2(tmp_path):
    out = bendoframe("run", "nowhere.toml", cwd=tmp_path)
    assert (out.returncode, out.stderr) == (2, "bendoframe: nowhere.toml: no such file\n")


@pytest.mark.parametrize(
    ("argv", "said"),
    [
        # a result file that is not there is not "an invalid scene"
        (["plot", "nowhere.npz"], "nowhere.npz: no such file"),
        (["animate", "nowhere.npz"], "nowhere.npz: no such file"),
        (["plot", "nowhere.json"], "nowhere.json: no such file"),  # a scene to run first, not there either
        (["sweep", "nowhere.toml"], "nowhere.toml: no such file"),
        (["convergence", "nowhere.toml"], "nowhere.toml: no such file"),
        (["plot", "."], ".: a directory, not a file"),  # was a traceback (an output named after "")
    ],
)
def test_an_input_that_is_not_there_is_said_to_be_missing(tmp_path, monkeypatch, argv, said):
    from bendoframe.cli import main

    monkeypatch.chdir(tmp_path)
    with contextlib.redirect_stderr(io.StringIO()) as err:
        status = main(argv)
    assert (status, err.getvalue()) == (2, f"bendoframe: {said}\n")


def test_a_file_that_is_not_a_result_is_said_to_be_so(tmp_path, monkeypatch):
    from bendoframe.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "r.npz").write_text("not a zip")
    with contextlib.redirect_stderr(io.StringIO()) as err:
        assert main(["plot", "r.npz"]) == 2
    assert err.getvalue() == "bendoframe: r.npz: not a bendoframe result file (not a zip archive)\n"


def test_plugins_lists_every_kind_with_its_distribution(tmp_path):
    out = bendoframe("plugins", cwd=tmp_path)
    assert out.returncode == 0
    for kind in ("support:", "wetting:", "geometry:", "discretiser:"):
        assert kind in out.stdout
    assert "clamped-free" in out.stdout and "(bendoframe 0.1.0)" in out.stdout


def test_plugin_from_the_test_tree_runs_from_the_cli(tmp_path):
    scene = tmp_path / "pinned.toml"
    scene.write_text('[channel]\nsupport = "pinned-clamped"\n[drop]\nvolume = 0.2\nx_plus = 0.45\n'
                     "[physics]\nbendability = 5.0\n[run]\nt_end = 0.5\n")
    plugin = str(SUPPORT_PLUGINS / "pinned_free.py")
    out = bendoframe("-p", plugin, "run", str(scene), *QUICK, "--json", "--no-save", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["status"] == "t_end"


def test_the_summary_says_when_the_gap_was_smallest_and_for_nu_below_0_the_widest(capsys):
    """A drop that does not wet pushes the strips apart: its smallest gap is the flat start's
    transient (t ~ 1e-7), said with its time, and the widest gap is the number to read."""
    from bendoframe.cli import main

    quick = ["--set", "numerics.discretiser.degree=8", "--set", "numerics.rtol=1e-6", "--set", "numerics.atol=1e-9"]
    assert main(["run", str(EXAMPLES / "reference.toml"), *quick, "--set", "physics.bendability=-5", "--no-save"]) == 0
    lines = {line[:13].strip(): line[14:] for line in capsys.readouterr().out.splitlines()}
    smallest, widest = lines["min gap"], lines["max gap"]
    t_min = float(smallest.rpartition("t = ")[2])
    assert 0.0 < t_min < 1e-3 and float(smallest.split()[0]) > 0.9999  # a transient below the flat gap
    assert widest.startswith("1.27") and "at x = 1, t = " in widest and "nu < 0 opens the strips" in widest
    assert main(["run", str(EXAMPLES / "reference.toml"), *quick, "--no-save", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    # wetting: the walls close, at the free end as the drop leaves; the keys of both are there
    assert summary["min_gap_t"] == pytest.approx(summary["t"]) and summary["min_gap_x"] == pytest.approx(1.0)
    assert summary["max_gap"] == pytest.approx(1.0, abs=1e-6) and {"max_gap_x", "max_gap_t"} <= set(summary)
    assert main(["run", str(EXAMPLES / "reference.toml"), *quick, "--no-save"]) == 0
    assert "max gap" not in capsys.readouterr().out
