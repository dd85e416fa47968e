"""Run code in a fresh interpreter where some installed packages cannot be imported, as if
they had not been installed.

The test environment has every extra. To see what a smaller install sees, a child process
starts with ``sys.modules[name] = None`` for each hidden top-level package (the environment
variable :data:`VARIABLE`, names separated by commas): ``import name`` and ``import name.sub``
then raise ``ModuleNotFoundError`` with ``exc.name`` the package, and
``importlib.util.find_spec(name)`` is ``None``, as for a package that is not there. A fresh
interpreter, because in the test process the package may already be imported, and modules
holding it would not notice.

:func:`run_checks` runs a list of checks in one such child (each a command line or a piece
of Python, see :func:`_check`) and returns what each did; :data:`PRELUDE` is the hiding
itself, for other children (:mod:`test_docs_extras`).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

VARIABLE = "BENDOFRAME_TEST_HIDDEN"

#: The first lines of a child: hide the packages the environment variable names.
PRELUDE = f"""
import os as _os, sys as _sys
for _name in filter(None, _os.environ.get({VARIABLE!r}, "").split(",")):
    _sys.modules[_name] = None  # `import _name` raises ModuleNotFoundError, as if not installed
"""


def hidden_env(hidden: set[str] | list[str]) -> dict[str, str]:
    """The environment of a child that hides ``hidden`` (top-level import names)."""
    return {**os.environ, VARIABLE: ",".join(sorted(hidden)), "MPLBACKEND": "Agg",
            "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


def run_checks(hidden: set[str] | list[str], checks: list[dict], cwd: Path, timeout: float = 240.0) -> list[dict]:
    """Run ``checks`` one after another in a child hiding ``hidden``; what each did.

    A check is ``{"cli": [args]}``, run as ``bendoframe ARGS`` (``bendoframe.cli.main``),
    giving ``{"status", "stderr"}``; or ``{"python": code}``, run with ``exec``, giving
    ``{"raised"}`` (the exception's class name or ``None``), ``{"message"}``,
    ``{"chained"}`` (whether a traceback would show another exception with it) and
    ``{"traceback"}`` (as Python would print it).
    """
    done = subprocess.run([sys.executable, "-c", PRELUDE + _CHILD, json.dumps(checks)], cwd=cwd,
                          env=hidden_env(hidden), capture_output=True, text=True, timeout=timeout, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


_CHILD = """
import contextlib, io, json, traceback

def _check(check):
    if "cli" in check:
        from bendoframe.cli import main

        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            status = main(check["cli"])
        return {"status": status, "stderr": err.getvalue()}
    try:
        exec(check["python"], {"__name__": "__check__"})
    except Exception as exc:
        shown = exc.__cause__ is not None or (exc.__context__ is not None and not exc.__suppress_context__)
        return {"raised": type(exc).__name__, "message": str(exc), "chained": shown,
                "traceback": "".join(traceback.format_exception(exc))}
    return {"raised": None}

print(json.dumps([_check(c) for c in json.loads(_sys.argv[1])]))
"""
