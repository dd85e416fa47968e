"""Faults: signals, kill -9, a full disk, a read-only directory, corrupt sweep parts.

Through the real program in a fresh interpreter (:func:`cli_process.start_cli`). What
must hold: nothing computed is lost (an interrupted run saves its path with status
``interrupted``; a sweep's finished cases survive any kill and appear in the table), no
reader ever sees a half-written file, and every case of a sweep ends exactly once.
Mounting a small tmpfs needs root: those tests skip where ``mount`` is not permitted.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cli_process import exec_cli, start_cli
from paths import EXAMPLES

import bendoframe as bf
from bendoframe.studies.sweep import load_results, load_sweep, run_sweep
from bendoframe.studies.sweep.lock import DirectoryLock

#: A run that takes minutes (finite volume, 200 cells at rtol 1e-10) - it is always interrupted.
LONG = ["--set", "numerics.discretiser.name=finite-volume", "--set", "numerics.discretiser.cells=200", "--set", "numerics.rtol=1e-10", "--set", "numerics.atol=1e-13"]
QUICK = ["--set", "numerics.discretiser.name=finite-volume", "--set", "numerics.discretiser.cells=16", "--set", "numerics.rtol=1e-5", "--set", "numerics.atol=1e-8"]


def wait_for(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"gave up waiting for {what} after {timeout} s")
        time.sleep(0.05)


def started_stepping(process: subprocess.Popen, seconds: float = 60.0) -> None:
    """Wait until the child is past its imports (its CPU time grows while it steps)."""
    stat = Path(f"/proc/{process.pid}/stat")

    def cpu() -> float:
        fields = stat.read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    wait_for(lambda: process.poll() is not None or cpu() > 6.0, seconds, "the run to start stepping")


def children(pid: int) -> set[int]:
    """Every live descendant of ``pid`` (from /proc)."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError, IndexError):
                parents[int(entry.name)] = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


# -- a run --------------------------------------------------------------------------------------


@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130),
                                            pytest.param(signal.SIGTERM, 143, marks=pytest.mark.slow)])
def test_an_interrupted_run_saves_its_path_as_interrupted(tmp_path, signum, status):
    run = start_cli(["run", str(EXAMPLES / "reference.toml"), *LONG, "-o", "r.npz"], tmp_path)
    started_stepping(run)
    run.send_signal(signum)
    _, err = run.communicate(timeout=60)
    assert run.returncode == status, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err and "r.npz" in lines[0] and "interrupted" in lines[0]
    result = bf.Result.load(tmp_path / "r.npz")
    assert result.status == bf.Status.INTERRUPTED and len(result.t) > 1
    assert np.all(np.diff(result.t) > 0)  # a path, in time order, up to the last accepted step
    assert not list(tmp_path.glob(".*.tmp"))


@pytest.mark.slow  # a fresh interpreter per step: tens of seconds
def test_kill_9_during_a_run_leaves_the_old_result_and_the_next_write_cleans_up(tmp_path):
    scene = str(EXAMPLES / "reference.toml")
    assert exec_cli(["run", scene, *QUICK, "-o", "r.npz"], tmp_path).status == 0
    old = (tmp_path / "r.npz").read_bytes()
    stale = tmp_path / ".r.npz.999999999.abcd.tmp"  # a temporary from a process that is gone
    stale.write_bytes(b"half a file")
    run = start_cli(["run", scene, *LONG, "-o", "r.npz"], tmp_path)
    started_stepping(run)
    run.kill()
    run.communicate(timeout=30)
    assert (tmp_path / "r.npz").read_bytes() == old  # the reader sees the old result, whole
    assert exec_cli(["run", scene, *QUICK, "-o", "r.npz"], tmp_path).status == 0
    assert not stale.exists() and bf.Result.load(tmp_path / "r.npz").status == bf.Status.REACHED_X1


def test_a_closed_pipe_ends_quietly(tmp_path):
    shell = subprocess.run(
        f"{os.sys.executable} -m bendoframe.cli run {EXAMPLES / 'reference.toml'} "
        f"{' '.join(QUICK)} --no-save | head -1; exit ${{PIPESTATUS[0]}}",
        shell=True, executable="/bin/bash", cwd=tmp_path, capture_output=True, text=True, timeout=120,
        check=False)
    assert shell.returncode in (0, 141), shell.stderr  # 0: the summary fit in the pipe's buffer
    assert shell.stderr == "" and shell.stdout.startswith("status")


# -- a full disk and a read-only directory ------------------------------------------------------


@contextlib.contextmanager
def tmpfs(directory: Path, size: str = "64k", readonly: bool = False):
    directory.mkdir()
    mount = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(directory)],
                           capture_output=True, text=True, check=False)
    if mount.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mount.stderr.strip()}")
    try:
        if readonly:
            subprocess.run(["mount", "-o", "remount,ro", str(directory)], check=True)
        yield directory
    finally:
        subprocess.run(["umount", "-l", str(directory)], check=False)


def test_a_full_disk_saves_the_result_to_a_fallback_and_says_where(tmp_path):
    with tmpfs(tmp_path / "small") as small:
        (small / "filler").write_bytes(b"\0" * (60 << 10))  # 4 KiB left: a result needs more
        out = exec_cli(["run", str(EXAMPLES / "reference.toml"), *QUICK, "-o", str(small / "r.npz")],
                       tmp_path)
        assert not (small / "r.npz").exists() and not list(small.glob(".*.tmp"))
    assert out.status == 1 and "Traceback" not in out.stderr
    lines = [line for line in out.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "No space left" in lines[0] and "saved to" in lines[0]
    fallback = Path(lines[0].rsplit("saved to ", 1)[1].removesuffix(" instead"))
    assert bf.Result.load(fallback).status == bf.Status.REACHED_X1  # nothing computed is lost


def test_a_read_only_directory_is_refused_before_the_run(tmp_path):
    with tmpfs(tmp_path / "ro", readonly=True) as ro:
        out = exec_cli(["run", str(EXAMPLES / "reference.toml"), *LONG, "-o", str(ro / "r.npz")],
                       tmp_path, timeout=60)
    assert out.status == 2 and "Read-only" in out.stderr and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


# -- a sweep ------------------------------------------------------------------------------------


def sweep_file(directory: Path, volumes=(0.2, 0.25, 0.3, 0.35), degree: int = 16) -> Path:
    (directory / "base.toml").write_text(
        f"[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n[numerics]\n"
        f"discretiser = {{ name = \"spectral-pressure\", degree = {degree} }}\n"
        "rtol = 1e-5\natol = 1e-8\n")
    path = directory / "w.toml"
    path.write_text(f'[sweep]\nbase = "base.toml"\noutput = "out"\n[axes]\n"drop.volume" = {list(volumes)}\n')
    return path


def slow_sweep_file(directory: Path) -> Path:
    """Finite volume at 16 and 250 cells for V = 0.25, 0.3: the two 16-cell cases end in a
    second, the two at 250 cells take ~10 s each (inside the scheme's round-off floor, so
    they run): long enough to be interrupted while they run."""
    path = sweep_file(directory, volumes=(0.25, 0.3))
    base = directory / "base.toml"
    base.write_text(base.read_text().replace('name = "spectral-pressure", degree', 'name = "finite-volume", cells'))
    path.write_text(path.read_text().replace(
        '"drop.volume" = [0.25, 0.3]', '"drop.volume" = [0.25, 0.3]\n"numerics.discretiser.cells" = [16, 250]'))
    return path


def parts(directory: Path) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted((directory / "parts").glob("*.json"))]


def test_a_corrupt_part_is_set_aside_and_its_case_run_again(tmp_path, monkeypatch):
    # in this process (the store is the same code whichever process runs it): four
    # interpreter starts would cost more than the cases
    monkeypatch.chdir(tmp_path)
    sweep_file(tmp_path)
    first = run_sweep(load_sweep("w.toml"), jobs=1, progress=False)
    assert first.ran == 4
    files = sorted((tmp_path / "out" / "parts").glob("*.json"))
    files[0].write_text("")  # empty
    files[1].write_text(files[1].read_text()[:40])  # truncated
    files[2].write_text("{}")  # valid JSON, not a record
    again = run_sweep(load_sweep("w.toml"), jobs=1, progress=False)
    assert (again.ran, again.skipped) == (3, 1)
    invalid = tmp_path / "out" / "parts" / "invalid"
    assert len(list(invalid.glob("*.json"))) == 3  # kept for inspection, each with why it was set aside
    assert len(list(invalid.glob("*.why"))) == 3 and len(again.set_aside) == 3
    table = load_results(tmp_path / "out")
    assert sorted(table["drop.volume"]) == [0.2, 0.25, 0.3, 0.35]  # each case exactly once
    assert set(table["status"]) == {"reached_x1"}
    assert run_sweep(load_sweep("w.toml"), jobs=1, progress=False, retry_failed=True).ran == 0


@pytest.mark.parametrize("signum, status", [pytest.param(signal.SIGINT, 130, marks=pytest.mark.slow),
                                            (signal.SIGTERM, 143)])
def test_an_interrupted_sweep_writes_its_table_stops_its_workers_and_resumes(tmp_path, signum, status):
    # three quick cases and one that runs for minutes: the interrupt comes while it runs
    slow_sweep_file(tmp_path)
    sweep = start_cli(["sweep", "w.toml", "-j", "2", "--no-progress"], tmp_path)
    wait_for(lambda: len(list((tmp_path / "out" / "parts").glob("*.json"))) >= 2 if (tmp_path / "out" / "parts").exists()
             else False, 120, "the quick cases")
    workers = children(sweep.pid)
    assert workers
    sweep.send_signal(signum)
    _, err = sweep.communicate(timeout=60)
    assert sweep.returncode == status, err
    assert "Traceback" not in err and "leaked" not in err, err
    assert len([line for line in err.splitlines() if line.strip()]) == 1
    wait_for(lambda: not any(alive(p) for p in workers), 30, "the workers to exit")
    table = load_results(tmp_path / "out")
    assert len(table) == len(parts(tmp_path / "out")) >= 2  # the table holds every finished part


@pytest.mark.slow  # a fresh interpreter per step: tens of seconds
def test_kill_9_of_a_sweep_leaves_finished_parts_and_its_workers_exit(tmp_path):
    slow_sweep_file(tmp_path)
    sweep = start_cli(["sweep", "w.toml", "-j", "2", "--no-progress"], tmp_path)
    wait_for(lambda: (tmp_path / "out" / "parts").exists()
             and len(list((tmp_path / "out" / "parts").glob("*.json"))) >= 2, 120, "the quick cases")
    workers = children(sweep.pid)
    sweep.kill()
    sweep.communicate(timeout=30)
    wait_for(lambda: not any(alive(p) for p in workers), 30, "the orphaned workers to exit")
    finished = parts(tmp_path / "out")
    assert len(finished) >= 2 and {r["status"] for r in finished} == {"reached_x1"}
    with DirectoryLock(tmp_path / "out"):  # the lock went with the process (flock): never stale
        pass


def test_a_second_sweep_into_a_busy_directory_is_refused(tmp_path):
    sweep_file(tmp_path)
    with DirectoryLock(tmp_path / "out"):
        out = exec_cli(["sweep", "w.toml", "--no-progress"], tmp_path)
    assert out.status == 2 and "another sweep" in out.stderr and str(os.getpid()) in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


@pytest.mark.slow  # a fresh interpreter per step: tens of seconds
def test_a_directory_holding_a_different_sweep_is_refused(tmp_path):
    sweep_file(tmp_path, volumes=(0.2,))
    assert exec_cli(["sweep", "w.toml", "--no-progress"], tmp_path).status == 0
    (tmp_path / "w.toml").write_text((tmp_path / "w.toml").read_text().replace('"drop.volume"', '"drop.x_plus"'))
    out = exec_cli(["sweep", "w.toml", "--no-progress"], tmp_path)
    assert out.status == 2 and "holds another sweep" in out.stderr


@pytest.mark.slow  # a fresh interpreter per step: tens of seconds
def test_a_script_without_the_main_guard_poisons_nothing(tmp_path):
    sweep_file(tmp_path, volumes=(0.2, 0.3))
    script = tmp_path / "script.py"
    script.write_text("from bendoframe.studies.sweep import load_sweep, run_sweep\n"
                      "print(run_sweep(load_sweep('w.toml'), jobs=2, progress=False).statuses)\n")
    bad = subprocess.run([os.sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                         timeout=180, check=False)
    assert "'lost': 2" in bad.stdout, bad.stdout + bad.stderr[-3000:]
    assert parts(tmp_path / "out") == []  # a broken pool is not a result: nothing cached
    script.write_text("from bendoframe.studies.sweep import load_sweep, run_sweep\n"
                      "if __name__ == '__main__':\n"
                      "    print(run_sweep(load_sweep('w.toml'), jobs=2, progress=False).statuses)\n")
    good = subprocess.run([os.sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                          timeout=180, check=False)
    assert "'reached_x1': 2" in good.stdout, good.stderr[-3000:]


def test_ctrl_c_while_the_command_loads_is_one_line_and_130(tmp_path):
    """Ctrl-C before anything ran (while the command's modules load, the first fraction of
    a second): one line and status 130, not the interpreter's traceback. The interrupt is
    raised by an import hook at the first of them, so the test does not depend on timing."""
    code = ("import sys\n"
            "class Interrupt:\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            "        if name == 'bendoframe.cli.main':\n"
            "            raise KeyboardInterrupt\n"
            "sys.meta_path.insert(0, Interrupt())\n"
            "import bendoframe.cli\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=60,
                          check=False)
    assert done.returncode == 130
    assert done.stderr.strip().splitlines() == ["bendoframe: interrupted while starting; nothing was run"]


@pytest.mark.parametrize("command", [["sweep", "sw.toml", "-o", "out", "-j", "1", "--no-progress"],
                                     ["convergence", "s.toml", "--quick", "--out", "c", "--no-progress"]])
def test_a_file_size_limit_while_writing_is_one_line_and_exit_1(command, tmp_path):
    """A write the machine refuses (here ``ulimit -f`` of 16 kB: EFBIG, as a full disk gives
    ENOSPC) is one line naming the cause, exit 1, not a traceback; what was written stays."""
    import resource

    # the sweep's cases stop early; a convergence study needs its runs to reach t_0.7 (a study
    # whose every setting gave no value writes nothing, so no write could fail)
    t_end = "t_end = 0.05" if command[0] == "sweep" else "t_end = 1000.0"
    (tmp_path / "s.toml").write_text((EXAMPLES / "reference.toml").read_text().replace("t_end = 1000.0", t_end))
    (tmp_path / "sw.toml").write_text('[sweep]\nbase = "s.toml"\n[axes]\n"physics.bendability" = [2.0, 5.0]\n')

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (16_000, 16_000))

    done = subprocess.run([sys.executable, "-m", "bendoframe.cli", *command], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120, preexec_fn=limit, check=False)
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "File too large" in lines[0], done.stderr
