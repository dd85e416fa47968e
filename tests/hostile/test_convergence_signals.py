"""Ctrl-C or SIGTERM during ``bendoframe convergence``: the finished rows are kept and the
CSV, JSON and work-precision plot written, the rest marked not run, and the exit status
says which signal came (130, 143). The signal is sent by the process to itself as its
third run starts, so it lands inside the study whatever the load of the machine."""

from __future__ import annotations

import csv
import os
import signal
from pathlib import Path

import pytest
from cli_process import fork_cli
from paths import EXAMPLES

import bendoframe.cli  # noqa: F401 - imported before the children fork, so each starts warm
from bendoframe.host.manager import default_plugins
from bendoframe.studies.convergence import studies  # tqdm, matplotlib loaded before the fork
from bendoframe.studies.convergence.table import OK, SKIPPED

default_plugins()


@pytest.mark.parametrize(("signum", "status"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_in_a_study_keeps_the_finished_rows_with_its_own_status(tmp_path: Path, monkeypatch,
                                                                         signum, status):
    real = studies.run_scene
    calls = {"n": 0}

    def signalled_at_the_third(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 3:
            os.kill(os.getpid(), signum)  # delivered at once: raised here, as the third run starts
        return real(*args, **kwargs)

    monkeypatch.setattr(studies, "run_scene", signalled_at_the_third)  # the forked child inherits it
    out = fork_cli(["convergence", str(EXAMPLES / "reference.toml"), "--resolutions", "4,6,8,10",
                    "--rtol", "1e-6", "--no-progress", "--out", "c"], tmp_path)
    assert out.status == status, (out.status, out.stderr)
    assert "Traceback" not in out.stderr and "stopped early" in out.lines[-1], out.stderr
    with open(tmp_path / "c" / "convergence.csv", newline="") as fh:
        records = list(csv.DictReader(fh))
    assert [r["status"] for r in records] == [OK, OK, SKIPPED, SKIPPED]
    assert (tmp_path / "c" / "work_precision.png").is_file() and (tmp_path / "c" / "convergence.json").is_file()
