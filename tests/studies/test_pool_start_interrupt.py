"""Ctrl-C while a sweep's worker pool starts: one "interrupted" line, no child's traceback.

A terminal sends Ctrl-C to its whole process group: the sweep, its fork server (a second
or two importing what it preloads) and the workers being forked. The fork server is
started with SIGINT blocked, which it and every worker inherit, and the sweep holds the
interrupt until its workers are started (bendoframe.studies.sweep.local).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bendoframe.studies.sweep.local import pool_context


def _status(pid: int, key: str) -> str:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith(f"{key}:"):
            return line.split()[1]
    raise KeyError(key)


def _blocks_sigint(pid: int) -> bool:
    return bool(int(_status(pid, "SigBlk"), 16) & (1 << (signal.SIGINT - 1)))


def _fork_server_of(pid: int) -> int | None:
    """The fork server among the children of ``pid`` (its command line says so), if it is running."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            parent = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            command = (entry / "cmdline").read_bytes()
        except (OSError, IndexError):
            continue
        if parent == pid and b"forkserver" in command:
            return int(entry.name)
    return None


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads the signal masks in /proc")
def test_the_fork_server_blocks_sigint_and_this_process_does_not():
    from multiprocessing import forkserver

    pool_context()
    server = forkserver._forkserver._forkserver_pid
    deadline = time.monotonic() + 60
    while b"forkserver" not in Path(f"/proc/{server}/cmdline").read_bytes():  # exec'd: its own mask
        assert time.monotonic() < deadline
        time.sleep(0.01)
    assert _blocks_sigint(server)
    assert not _blocks_sigint(os.getpid())  # the mask is restored here: Ctrl-C still stops the sweep


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="finds the fork server in /proc")
def test_ctrl_c_while_the_pool_starts_says_interrupted_and_nothing_else(tmp_path):
    sweep = subprocess.Popen(
        [sys.executable, "-m", "bendoframe.cli", "sweep", "example:sweep_nu", "-j", "2", "-o", "out", "--no-progress"],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True,  # its own process group, to signal as a terminal does
    )
    deadline = time.monotonic() + 120
    while _fork_server_of(sweep.pid) is None and sweep.poll() is None:
        assert time.monotonic() < deadline, "the sweep started no fork server"
        time.sleep(0.005)
    time.sleep(0.3)  # inside the fork server's preload, or the workers' start: both took the signal
    os.killpg(sweep.pid, signal.SIGINT)
    _, err = sweep.communicate(timeout=120)
    assert sweep.returncode == 130, err
    assert "Traceback" not in err, err
    assert err.startswith("bendoframe: interrupted; the finished cases are in ") and err.count("\n") == 1, err
