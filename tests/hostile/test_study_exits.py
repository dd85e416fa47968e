"""A study whose every case failed exits 1, says so and writes nothing of its own; one
where some failed exits 0 and says how many.

The cases fail for a reason that costs nothing: a wall-clock limit far below one step
(``run.max_wall_s = 1e-9`` or ``figure --max-wall 1e-6``), which ends each run ``failed``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cli_process import fork_cli

import bendoframe as bf
import bendoframe.cli  # imported before the children fork, so each starts warm
import bendoframe.studies.convergence
import bendoframe.studies.figures
import bendoframe.studies.sweep.runner  # pandas, pyarrow, tqdm loaded before the fork
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit.model_track import fit_mapping
from bendoframe.studies.fit.synthetic import synthetic_track, write_track

default_plugins()

SCENE = "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n[run]\nprofiles = 0\n"
#: Each study's timeout: seconds of work on a loaded machine (measured: about 1 s alone).
TIMEOUT = 120.0


@pytest.fixture
def here(tmp_path: Path) -> Path:
    (tmp_path / "s.toml").write_text(SCENE)
    return tmp_path


def test_a_sweep_whose_every_case_failed_exits_1(here):
    (here / "w.toml").write_text('[sweep]\nbase = "s.toml"\nset = ["run.max_wall_s=1e-9"]\n'
                                 '[axes]\n"physics.bendability" = [4.0, 5.0]\n')
    out = fork_cli(["sweep", "w.toml", "-j", "1", "--no-progress"], here, timeout=TIMEOUT)
    assert out.status == 1, out.stderr
    assert "every one of the 2 cases failed" in out.stderr
    again = fork_cli(["sweep", "w.toml", "-j", "1", "--no-progress"], here, timeout=TIMEOUT)
    assert again.status == 1, "a rerun that finds only failed records fails too"


def test_a_sweep_with_some_cases_failed_exits_0_and_counts_them(here):
    (here / "w.toml").write_text('[sweep]\nbase = "s.toml"\nset = ["run.t_end=0.01"]\n'
                                 '[axes]\n"run.max_wall_s" = [1e-9, 100.0]\n')
    out = fork_cli(["sweep", "w.toml", "-j", "1", "--no-progress"], here, timeout=TIMEOUT)
    assert out.status == 0, out.stderr
    assert "1 of 2 cases failed" in out.stderr


def test_a_figure_whose_every_case_failed_writes_nothing_and_exits_1(here):
    out = fork_cli(["figure", "small-volume", "--quick", "--max-wall", "1e-6", "-o", "fig", "-j", "1",
                    "--no-progress"], here, timeout=TIMEOUT)
    assert out.status == 1, out.stderr
    assert "every one of the 4 cases failed" in out.stderr and "nothing was written" in out.stderr
    assert not [p for p in (here / "fig").iterdir() if p.is_file()]  # the sweep's records stay


def test_a_convergence_study_whose_every_setting_failed_writes_nothing_and_exits_1(here):
    out = fork_cli(["convergence", "s.toml", "--resolutions", "6,8", "--rtol", "1e-6", "--set",
                    "run.max_wall_s=1e-9", "--out", "conv", "--no-progress"], here, timeout=TIMEOUT)
    assert out.status == 1, out.stderr
    assert "every one of the 2 settings gave no value" in out.stderr
    assert not (here / "conv").exists() or not any((here / "conv").iterdir())


def test_a_fit_whose_every_start_failed_exits_1(here):
    raw = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
    track = synthetic_track(fit_mapping(raw, bf.validate(raw)), np.linspace(0.1, 0.9, 10), t0=0.0,
                            noise=0.002, rng=np.random.default_rng(1), name="track")
    write_track(track, here / "track.csv")
    out = fork_cli(["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20", "--set",
                    "run.max_wall_s=1e-9", "--no-profile", "-j", "1", "--plot", "fit.png"], here, timeout=TIMEOUT)
    assert out.status == 1, out.stderr[-2000:]
    assert "2 of the 2 starts on track track" in out.stderr and "every start ended on a failed run" in out.stderr
    assert not (here / "fit.png").exists()
