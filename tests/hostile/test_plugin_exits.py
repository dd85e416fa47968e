"""A ``-p`` plugin module that ends the program while it is imported is a bug in that plugin:
its traceback, a last line naming the module, exit 1; never the module's own exit status.
A real Ctrl-C while a plugin imports still interrupts (130)."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_process import fork_cli, start_cli

import bendoframe.cli  # noqa: F401 - imported before the children fork, so each starts warm
from bendoframe.host.manager import default_plugins

default_plugins()

SCENE = "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n[run]\nt_end = 1e-4\n"


@pytest.mark.parametrize(("body", "words"), [
    ("import sys\nsys.exit(3)\n", "called sys.exit(3)"),
    ("import sys\nsys.exit(0)\n", "called sys.exit(0)"),
    ("raise SystemExit('bye')\n", "called sys.exit('bye')"),
    ("raise KeyboardInterrupt\n", "raised KeyboardInterrupt"),
])
def test_a_plugin_that_exits_at_import_is_a_bug_named_after_it(tmp_path: Path, body, words):
    (tmp_path / "s.toml").write_text(SCENE)
    (tmp_path / "quitter.py").write_text(body)
    out = fork_cli(["-p", "quitter.py", "run", "s.toml", "--no-save"], tmp_path)
    assert out.status == 1, (out.status, out.stderr)
    assert "Traceback" in out.stderr and "quitter.py" in out.lines[-1] and words in out.lines[-1], out.stderr
    assert "status" not in out.stdout  # nothing ran


def test_a_real_interrupt_while_a_plugin_imports_is_an_interrupt(tmp_path: Path):
    (tmp_path / "s.toml").write_text(SCENE)
    (tmp_path / "slow.py").write_text("import os, signal, time\nos.kill(os.getpid(), signal.SIGINT)\n"
                                      "time.sleep(5)\n")
    out = fork_cli(["-p", "slow.py", "run", "s.toml", "--no-save"], tmp_path)
    assert out.status == 130, out.stderr
    assert "Traceback" not in out.stderr


def test_an_interrupt_inside_exec_of_source_text_still_exits_130(tmp_path: Path):
    """Ctrl-C that lands in ``exec`` of source text (as dataclasses and namedtuples make their
    methods, while modules load) leaves CPython noting an unhandled KeyboardInterrupt even once
    it is handled, and ``python -m`` would then end the process by SIGINT (-2) instead of with
    the command's 130. The plugin here interrupts itself inside such an exec."""
    (tmp_path / "s.toml").write_text(SCENE)
    (tmp_path / "made.py").write_text('exec("import signal; signal.raise_signal(signal.SIGINT)")\n')
    proc = start_cli(["-p", "made.py", "run", "s.toml", "--no-save"], tmp_path)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, (proc.returncode, err)
    assert err.count("\n") == 1 and "interrupted" in err and "Traceback" not in err
