"""Running one case: a fresh directory, the command in a fresh interpreter (its own
session, so a signal reaches its workers as Ctrl-C would), bounded in time, memory and
(optionally) file size, on a full disk when asked, then its verdict."""

from __future__ import annotations

import os
import resource
import shutil
import signal
import subprocess
import time
from pathlib import Path

from hostile_cases.case import Case
from hostile_cases.checks import Before, Observed, classify

#: Address space of a child (python + numpy + scipy + matplotlib): a bomb fails with
#: MemoryError instead of taking the machine.
MEMORY = 3 << 30
#: The user's environment, one BLAS thread per child; warnings stay on (a numpy warning is a
#: line on stderr the user sees, so it counts against the one line a refusal may print).
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
       "MPLBACKEND": "Agg"}


def _limits(fsize: int | None):
    def preexec() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
        signal.signal(signal.SIGINT, signal.SIG_DFL)  # Python then installs its own handler
    return preexec


def launch(case: Case, argv: list[str], workdir: Path, python: str,
           sig: tuple[int, float] | None) -> Observed:
    """Run ``argv`` (``bendoframe`` arguments, or ``python`` ones) and wait for it."""
    head = [python] if case.python else [python, "-m", "bendoframe.cli"]
    start = time.perf_counter()
    proc = subprocess.Popen([*head, *argv], cwd=workdir, env=ENV, stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, errors="replace",
                            start_new_session=True, preexec_fn=_limits(case.fsize))  # noqa: PLW1509
    if sig is not None:
        try:
            proc.wait(timeout=sig[1])
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, sig[0])
    try:
        out, err = proc.communicate(timeout=case.timeout)
        status: int | None = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        status = None
    _reap(proc.pid)
    return Observed(status, out, err, time.perf_counter() - start)


def _reap(pgid: int) -> None:
    """Kill what the case left running in its session (a worker whose parent died)."""
    try:
        os.killpg(pgid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _mount(path: Path) -> bool:
    path.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(path)],
                          capture_output=True, check=False)
    return done.returncode == 0


def run_case(case: Case, root: Path, python: str) -> dict:
    """Run ``case`` in a fresh directory under ``root``; its record for the report."""
    workdir = root / case.name.replace("/", "__")
    workdir.mkdir(parents=True)
    mounted = None
    try:
        for name, content in case.files.items():
            target = workdir / name
            target.parent.mkdir(parents=True, exist_ok=True)
            (target.write_bytes if isinstance(content, bytes) else target.write_text)(content)
        if case.tmpfs is not None:
            if not _mount(workdir / case.tmpfs):
                return _record(case, "skipped", "cannot mount a tmpfs (not root?)", None)
            mounted = workdir / case.tmpfs
            (mounted / "filler").write_bytes(b"\0" * 60_000)
        if case.setup is not None:
            case.setup(workdir)
        before = Before.take(case, workdir)
        obs = launch(case, case.argv, workdir, python, case.signal)
        if case.then is not None and obs.status is not None:
            obs = launch(case, case.then, workdir, python, None)
        verdict, detail = classify(case, obs, workdir, before)
        return _record(case, verdict, detail, obs)
    finally:
        if mounted is not None:
            subprocess.run(["umount", "-l", str(mounted)], capture_output=True, check=False)
        shutil.rmtree(workdir, ignore_errors=True)


def _record(case: Case, verdict: str, detail: str, obs: Observed | None) -> dict:
    lines = [line for line in (obs.stderr if obs else "").splitlines() if line.strip()]
    return {"name": case.name, "family": case.family, "command": case.command,
            "expect": list(case.expect), "verdict": verdict, "detail": detail,
            "exit": obs.status if obs else None, "wall_s": round(obs.wall_s, 3) if obs else 0.0,
            "stderr_last": lines[-1][:300] if lines else "", "command_line": case.command_line()}
