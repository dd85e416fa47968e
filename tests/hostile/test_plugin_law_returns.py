"""A ``-p`` wetting law that misbehaves during a run: the outcome names the law, never the
scheme that called it. A NaN pressure is the law's numerical failure at the state it was
given (status ``failed``, the law and the state in the message); a string, or a
``sys.exit``, is a bug in the law (its traceback, a last line naming it, exit 1)."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_process import fork_cli
from hostile_cases.plugin_modules import LAW as PLUGIN_LAW

import bendoframe.cli  # noqa: F401 - imported before the children fork, so each starts warm
from bendoframe.host.manager import default_plugins

default_plugins()

SCENE = "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n[run]\nt_end = 1e-3\n"
LAW = PLUGIN_LAW.replace("{name}", "odd-law")  # the harness's law module, named here


def _run(tmp_path: Path, body: str):
    (tmp_path / "s.toml").write_text(SCENE)
    (tmp_path / "law.py").write_text(LAW.format(body=body))
    return fork_cli(["-p", "law.py", "run", "s.toml", "-o", "r.npz", "--set", 'physics.wetting="odd-law"'], tmp_path)


@pytest.mark.parametrize(("body", "when"), [
    ("return float('nan')", "t = 0.0"),  # at the initial state, before the first step
    ("return float('nan') if state.t > 0 else -state.bendability / state.h", "t = "),  # inside a step
])
def test_a_nan_pressure_fails_the_run_naming_the_law_and_the_state(tmp_path: Path, body, when):
    out = _run(tmp_path, body)
    assert out.status == 1 and "Traceback" not in out.stderr, out.stderr
    status = next(line for line in out.stdout.splitlines() if line.startswith("status"))
    assert "failed" in status and "wetting law 'odd-law'" in status and when in status, status
    assert "h_x = " in status  # the state it was given
    assert (tmp_path / "r.npz").is_file()  # the path so far is kept


@pytest.mark.parametrize(("body", "words"), [
    ("return 'x'", "PluginReturnError: wetting law 'odd-law' returned 'x' (str)"),
    ("raise SystemExit(0)", "PluginExitError: sys.exit(0) was called during the command"),
])
def test_a_law_that_returns_a_string_or_exits_is_a_bug_named_after_it(tmp_path: Path, body, words):
    out = _run(tmp_path, body)
    assert out.status == 1, (out.status, out.stderr)
    last = out.lines[-1]
    assert "Traceback" in out.stderr and "wetting plugin 'odd-law'" in last and words in last, out.stderr
    assert "spectral-pressure" not in last
