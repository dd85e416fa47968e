"""Every file bendoframe writes gets the mode a plain ``open`` gives, ``0o666 & ~umask``, not the
private ``0o600`` of the temporary it is written through: results, plots, animations, sweep
tables and records, convergence tables."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest
from paths import EXAMPLES

import bendoframe as bf
from bendoframe.results.plots.animation import animate
from bendoframe.studies.convergence import study

FAST = {"discretiser": {"name": "spectral-pressure", "degree": 8}}
PAPER = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "numerics": FAST}


@pytest.fixture(scope="module")
def result() -> bf.Result:
    return bf.run(PAPER, run__profiles=4)


@pytest.fixture(params=[0o002, 0o027], ids=["umask-002", "umask-027"])
def umask(request):
    """A umask other than the usual 022 for the test, the old one restored after it."""
    old = os.umask(request.param)
    yield request.param
    os.umask(old)


def modes(directory: Path) -> dict[str, int]:
    """The permission bits of every file under ``directory``, by its path there."""
    return {str(p.relative_to(directory)): stat.S_IMODE(os.stat(p).st_mode)
            for p in directory.rglob("*") if p.is_file()}


def test_results_plots_and_animations_have_the_umasks_mode(result, umask, tmp_path):
    result.save(tmp_path / "run.npz")
    result.plot(tmp_path / "run.png")
    animate(result, tmp_path / "run.gif", fps=2, duration=1)
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        pass
    else:
        animate(result, tmp_path / "run.mp4", fps=2, duration=1)
    found = modes(tmp_path)
    assert {"run.npz", "run.png", "run.gif"} <= set(found)
    assert found == dict.fromkeys(found, 0o666 & ~umask)


def test_sweep_and_convergence_tables_have_the_umasks_mode(umask, tmp_path):
    pytest.importorskip("pyarrow")
    bf.sweep({**PAPER, "run": {"profiles": 0, "t_end": 0.05}}, {"physics.bendability": [4.0, 5.0]},
             output=tmp_path / "sweep")
    table = study(bf.load_scene(EXAMPLES / "reference_finite_volume.toml"), resolutions=[10], rtols=[1e-4],
                  budget_s=1e-9, progress=False)  # nothing runs: a table of one timed-out setting
    table.to_csv(tmp_path / "convergence" / "c.csv")
    table.to_json(tmp_path / "convergence" / "c.json")
    found = modes(tmp_path)
    assert any(name.endswith(".parquet") for name in found) and "convergence/c.json" in found
    assert found == dict.fromkeys(found, 0o666 & ~umask)
