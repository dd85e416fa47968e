"""The notebook API: ``bendoframe.scenes.runner`` and ``bendoframe.studies.sweep``, the README quickstart,
``--version``."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from paths import EXAMPLES, ROOT

import bendoframe as bf

FAST = {"numerics": {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6, "atol": 1e-9}}
SCENE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, **FAST}


def quickstart() -> str:
    """The python block under "Quickstart in Python" in README.md."""
    text = (ROOT / "README.md").read_text()
    section = text.split("## Quickstart in Python", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)


def test_the_readme_quickstart_runs_and_is_at_most_eight_lines(tmp_path, monkeypatch):
    code = quickstart()
    assert len(code.strip().splitlines()) <= 8
    (tmp_path / "examples").mkdir()
    shutil.copy(EXAMPLES / "reference_4_digits.toml", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102 - the README is ours, run as a user would
    result, table = namespace["result"], namespace["table"]
    assert result.status == bf.Status.REACHED_X1
    assert (tmp_path / "run.png").stat().st_size > 10_000
    assert list(table["nu"]) == [2.0, 5.0] and set(table["status"]) == {"reached_x1"}
    # the small-drop law t_X ~ 1/|nu| (eq. 7) orders the two: the stiffer channel is slower
    assert table["t_0.7"].iloc[0] > table["t_0.7"].iloc[1]


def test_run_takes_a_scene_a_path_or_a_mapping_with_either_kind_of_override(tmp_path):
    by_mapping = bf.run(SCENE, drop__volume=0.2)
    by_dict = bf.run(SCENE, {"drop.volume": 0.2})
    by_scene = bf.run(bf.validate({**SCENE, "drop": {"volume": 0.2, "x_plus": 0.7}}))
    path = tmp_path / "s.json"
    path.write_text(__import__("json").dumps(SCENE))
    by_path = bf.run(path, {"drop.volume": 0.3}, drop__volume=0.2)  # keywords win
    for other in (by_dict, by_scene, by_path):
        np.testing.assert_array_equal(other.x_plus, by_mapping.x_plus)  # the same run, bit for bit
    assert by_mapping.scene["drop"]["volume"] == 0.2
    assert SCENE["drop"]["volume"] == 0.3  # the caller's mapping is not changed


def test_run_refuses_a_bad_override_naming_the_field():
    with pytest.raises(bf.SceneError, match="drop.volume"):
        bf.run(SCENE, drop__volume=-1.0)
    with pytest.raises(bf.SceneError, match="drop.colour"):
        bf.run(SCENE, drop__colour="red")


def test_version():
    out = subprocess.run([sys.executable, "-m", "bendoframe.cli", "--version"], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0 and out.stdout.strip() == f"bendoframe {bf.__version__}"


def test_bendoframe_sweep_is_the_function_and_the_package():
    """``bendoframe.studies.sweep`` names the notebook function and the sweep package; importing
    the package rebinds the name, so the package forwards calls to the function."""
    import bendoframe.studies.sweep as package
    from bendoframe import api

    assert callable(bf.sweep) and package.SweepSpec is not None
    assert bf.sweep is package or bf.sweep is api.sweep
