"""The command line: summaries, JSON, overrides, and exit status 2 without a traceback."""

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
    assert out.returncode == 2 and "cannot read" in out.stderr and "Traceback" not in out.stderr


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
