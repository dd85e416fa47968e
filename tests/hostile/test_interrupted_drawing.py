"""Ctrl-C while ``plot SCENE`` or ``animate SCENE`` runs the scene draws nothing and exits 130.

The interrupt is delivered where Ctrl-C lands in a run, inside a step of the controller
(the child inherits a controller whose third step raises KeyboardInterrupt), so the run
ends ``interrupted`` with its path so far; a drawing of that path would look like a
finished run. A result file saved as interrupted (``run``, Ctrl-C) is still drawn: the
user asked for that file.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_process import exec_cli, fork_cli

import bendoframe.cli  # noqa: F401 - imported before the children fork, so each starts warm
from bendoframe.host.manager import default_plugins
from bendoframe.solver.controller import Controller

default_plugins()

SCENE = "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n"


@pytest.fixture
def interrupted_runs(monkeypatch):
    advance = Controller._advance
    calls = {"n": 0}

    def third_step_interrupted(self):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return advance(self)

    monkeypatch.setattr(Controller, "_advance", third_step_interrupted)


@pytest.mark.parametrize(("command", "suffix"), [("plot", ".png"), ("animate", ".gif")])
def test_an_interrupted_scene_run_draws_nothing_and_exits_130(tmp_path: Path, interrupted_runs, command, suffix):
    (tmp_path / "s.toml").write_text(SCENE)
    out = fork_cli([command, "s.toml", "-o", f"drawn{suffix}"], tmp_path, timeout=120.0)
    assert out.status == 130, out.stderr
    assert len(out.lines) == 1 and "interrupted" in out.stderr and "nothing was drawn" in out.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_a_result_saved_as_interrupted_is_still_drawn(tmp_path: Path, interrupted_runs):
    (tmp_path / "s.toml").write_text(SCENE)
    saved = fork_cli(["run", "s.toml", "-o", "r.npz"], tmp_path, timeout=120.0)
    assert saved.status == 130 and (tmp_path / "r.npz").is_file(), saved.stderr
    out = exec_cli(["plot", "r.npz", "-o", "r.png"], tmp_path)  # a fresh process: no stand-in
    assert out.status == 0, out.stderr
    assert (tmp_path / "r.png").is_file()
