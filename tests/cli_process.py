"""Running the ``bendoframe`` command line in a child process, bounded in time and memory.

Two ways, both real processes with their own exit status, stdout and stderr:

* :func:`fork_cli` forks this (test) process and calls :func:`bendoframe.cli.main` in the
  child: the imports and the plugin scan are already done, so a case costs milliseconds
  instead of the seconds a fresh interpreter needs; most hostile-input cases use it.
* :func:`exec_cli` starts ``python -m bendoframe.cli`` afresh, for what needs a whole
  program (signals, pipes, the interpreter's shutdown).

In both the child's address space is capped with ``resource.setrlimit(RLIMIT_AS)`` (a
bomb fails with MemoryError instead of taking the machine) and a child still running at
the timeout is killed and reported as ``timed_out``.
"""

from __future__ import annotations

import io
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Address space a child may add to what it starts with (bytes).
MEMORY_HEADROOM = 1 << 30
#: Address space of a fresh interpreter child (python + numpy + scipy + OpenBLAS buffers).
EXEC_MEMORY = 3 << 30
#: Environment of a fresh child: one BLAS thread (less address space, no oversubscription).
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@dataclass
class Outcome:
    status: int | None  # None: killed at the timeout
    stdout: str
    stderr: str
    wall_s: float

    @property
    def timed_out(self) -> bool:
        return self.status is None

    @property
    def lines(self) -> list[str]:
        """The non-empty lines of stderr."""
        return [line for line in self.stderr.splitlines() if line.strip()]


def _vm_size() -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmSize:"):
            return int(line.split()[1]) * 1024
    return 0


def fork_cli(argv: list[str], cwd: Path, timeout: float = 30.0, headroom: int = MEMORY_HEADROOM) -> Outcome:
    """``bendoframe ARGV`` in a forked child, in ``cwd``."""
    handles = [tempfile.mkstemp(prefix="bendoframe-cli-", suffix=f".{name}") for name in ("out", "err")]
    for fd, _ in handles:
        os.close(fd)
    out_path, err_path = (Path(name) for _, name in handles)
    start = time.perf_counter()
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        code = 99
        try:
            os.chdir(cwd)
            for fd, path, mode in ((1, out_path, os.O_WRONLY), (2, err_path, os.O_WRONLY)):
                target = os.open(path, mode | os.O_CREAT | os.O_TRUNC, 0o644)
                os.dup2(target, fd)
                os.close(target)
            null = os.open(os.devnull, os.O_RDONLY)
            os.dup2(null, 0)
            sys.stdout = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), line_buffering=True)
            sys.stderr = io.TextIOWrapper(io.FileIO(2, "w", closefd=False), line_buffering=True)
            signal.signal(signal.SIGINT, signal.default_int_handler)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            np.seterr(divide="warn", over="warn", invalid="warn", under="ignore")  # numpy's defaults
            limit = _vm_size() + headroom
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            from bendoframe.cli import main

            code = main(argv)
        except SystemExit as exc:  # argparse
            code = exc.code if isinstance(exc.code, int) else 2
        except BaseException:  # noqa: BLE001 - the child reports anything that escaped main, then dies
            import traceback

            traceback.print_exc()
            code = 98
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    deadline = start + timeout
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            code = os.waitstatus_to_exitcode(status)
            break
        if time.perf_counter() > deadline:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            code = None
            break
        time.sleep(0.01)
    outcome = Outcome(code, out_path.read_text(errors="replace"), err_path.read_text(errors="replace"),
                      time.perf_counter() - start)
    out_path.unlink()
    err_path.unlink()
    return outcome


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (EXEC_MEMORY, EXEC_MEMORY))


def exec_cli(argv: list[str], cwd: Path, timeout: float = 120.0, **popen) -> Outcome:
    """``python -m bendoframe.cli ARGV`` in a fresh interpreter, in ``cwd``."""
    start = time.perf_counter()
    try:
        done = subprocess.run([sys.executable, "-m", "bendoframe.cli", *argv], cwd=cwd, env=ENV,
                              capture_output=True, text=True, timeout=timeout, preexec_fn=_limit_memory,
                              check=False, **popen)
    except subprocess.TimeoutExpired as exc:
        return Outcome(None, str(exc.stdout or ""), str(exc.stderr or ""), time.perf_counter() - start)
    return Outcome(done.returncode, done.stdout, done.stderr, time.perf_counter() - start)


def start_cli(argv: list[str], cwd: Path, **popen) -> subprocess.Popen:
    """``python -m bendoframe.cli ARGV`` started, not waited for (for signals)."""
    return subprocess.Popen([sys.executable, "-m", "bendoframe.cli", *argv], cwd=cwd, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_limit_memory, **popen)  # noqa: PLW1509 - only setrlimit
