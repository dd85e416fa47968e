"""Every output a command writes is checked before it computes, and never is its own input.

Through a forked child (:func:`cli_process.fork_cli`), each case exits 2 with one line naming
the option and the path, writes nothing, and runs nothing: the child inherits this process's
stand-ins for the runners (``_never``), so a case that computed first would exit 1 with
"computed before its output was checked".
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path

import pytest
from cli_process import fork_cli

import bendoframe.cli  # imported before the children fork, so each starts warm
import bendoframe.cli.result_source
import bendoframe.cli.run
import bendoframe.studies.convergence
import bendoframe.studies.sweep
from bendoframe.host.manager import default_plugins

#: The module (``bendoframe.studies.fit`` re-exports its function of the same name).
FIT_TRACK = importlib.import_module("bendoframe.studies.fit.fit_track")
default_plugins()  # the plugin scan, once here rather than in every child

SCENE = "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n[run]\nt_end = 1e-4\n"
TRACK = "t,x_plus\n0.1,0.73\n0.2,0.74\n0.3,0.75\n"
SWEEP = '[sweep]\nbase = "s.toml"\n[axes]\n"physics.bendability" = [4.0, 5.0]\n'


def _never(*args, **kwargs):
    raise AssertionError("computed before its output was checked")


@pytest.fixture
def here(tmp_path: Path, monkeypatch) -> Path:
    (tmp_path / "s.toml").write_text(SCENE)
    (tmp_path / "track.csv").write_text(TRACK)
    (tmp_path / "w.toml").write_text(SWEEP)
    (tmp_path / "a_dir").mkdir()
    (tmp_path / "a_file").write_text("x")
    for module, name in ((bendoframe.cli.run, "run_scene"), (bendoframe.cli.result_source, "run_scene"),
                         (bendoframe.studies.convergence, "study"), (bendoframe.studies.sweep, "run_sweep"),
                         (FIT_TRACK, "make_model")):
        monkeypatch.setattr(module, name, _never)
    return tmp_path


def _files(cwd: Path) -> dict[Path, int]:
    """Every path under ``cwd`` with, for a file, its modification time (a directory's changes
    when the writability probe comes and goes)."""
    return {p: 0 if p.is_dir() else p.stat().st_mtime_ns for p in cwd.rglob("*")}


def refused(argv: list[str], cwd: Path, *words: str) -> None:
    before = _files(cwd)
    out = fork_cli(argv, cwd)
    assert out.status == 2, (argv, out.status, out.stderr[-1500:])
    assert len(out.lines) == 1 and "Traceback" not in out.stderr, out.stderr
    for word in words:
        assert word in out.stderr, (word, out.stderr)
    assert _files(cwd) == before, "a refused command wrote a file"


@pytest.mark.parametrize(("argv", "words"), [
    (["run", "s.toml", "-o", "s.toml"], ("-o 's.toml' is the input",)),
    (["run", "s.toml", "-o", "./a_dir/../s.toml"], ("is the input",)),
    (["run", "s.toml", "-o", "a_dir"], ("-o 'a_dir' is a directory",)),
    (["run", "s.toml", "-o", "a_file/x.npz"], ("a_file is not a directory",)),
    (["run", "s.toml", "-o", "other.toml"], ("-o 'other.toml': a result is written as .npz", "got '.toml'")),
    (["run", "s.toml", "-o", "r"], ("-o 'r': a result is written as .npz", "got no suffix")),
])
def test_run_outputs(here, argv, words):
    refused(argv, here, *words)


def test_a_good_output_goes_on_to_the_run(here):
    """The stand-in runner is reached (exit 1) once the output passes: the cases above are
    refused by the check, not by something later."""
    out = fork_cli(["plot", "s.toml", "-o", "a_dir/../s.png"], here)
    assert out.status == 1 and "computed before its output was checked" in out.stderr


def test_a_scene_whose_run_output_is_itself_is_refused(here):
    (here / "self.toml").write_text(SCENE + 'output = "self.toml"\n')
    refused(["run", "self.toml"], here, "run.output", "is the input")


def test_a_scene_whose_run_output_is_not_a_result_file_is_refused(here):
    (here / "other.toml").write_text(SCENE + 'output = "s.toml.bak"\n')
    refused(["run", "other.toml"], here, "run.output", "a result is written as .npz")


@pytest.mark.parametrize("command", ["plot", "animate"])
def test_drawing_outputs(here, command):
    suffix = ".png" if command == "plot" else ".gif"
    (here / f"drawn{suffix}").mkdir()
    refused([command, "s.toml", "-o", f"drawn{suffix}"], here, "--output", "is a directory")
    refused([command, "s.toml", "-o", f"a_file/x{suffix}"], here, "a_file is not a directory")
    (here / f"r{suffix}").write_text("not a result")  # RESULT named as its own output
    refused([command, f"r{suffix}", "-o", f"r{suffix}"], here, f"--output 'r{suffix}' is the input")


@pytest.mark.parametrize(("argv", "words"), [
    (["convergence", "s.toml", "--out", "a_file"], ("--out 'a_file' is not a directory",)),
    (["sweep", "w.toml", "-o", "a_file"], ("-o 'a_file' is not a directory",)),
    (["sweep", "w.toml", "-o", "a_file/deeper"], ("a_file is not a directory",)),
    (["figure", "small-volume", "--quick", "-o", "a_file"], ("-o 'a_file' is not a directory",)),
    (["figure", "small-volume", "--quick", "--work", "a_file"], ("--work",)),
    (["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--plot", "s.toml"], ("--plot 's.toml' is the input",)),
    (["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--plot", "track.csv"], ("is the input",)),
    (["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--plot", "a_dir"], ("is a directory",)),
    (["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--plot", "x.txt"],
     ("--plot 'x.txt': a figure is written as", ".png", ".pdf", ".svg", "got '.txt'")),
    (["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--plot", "fitted"], ("got no suffix",)),
    (["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--posterior", "--corner", "c.txt"],
     ("--corner 'c.txt': a figure is written as", ".png")),
])
def test_study_outputs(here, argv, words):
    refused(argv, here, *words)


def test_a_figure_of_a_format_matplotlib_writes_goes_on_to_the_fit(here):
    """The stand-in model is reached once ``--plot`` passes, in any case of the suffix: the
    suffix cases above are refused by the check, not by something later."""
    out = fork_cli(["fit", "s.toml", "track.csv", "--free", "physics.bendability", "--plot", "f.PDF"], here)
    assert out.status == 1 and "computed before its output was checked" in out.stderr, out.stderr[-800:]


def test_a_convergence_file_that_is_a_directory_is_refused(here):
    (here / "out" / "convergence.json").mkdir(parents=True)
    refused(["convergence", "s.toml", "--out", "out"], here, "convergence.json", "is a directory")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only directory")
def test_a_read_only_directory_is_refused(here):
    locked = here / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        refused(["run", "s.toml", "-o", "locked/r.npz"], here, "cannot create files in")
        refused(["convergence", "s.toml", "--out", "locked/c"], here, "cannot create files in")
    finally:
        locked.chmod(0o700)
