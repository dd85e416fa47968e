"""Installing a worked plugin package from ``docs/examples`` as a user would, for the tests.

pip builds the package offline (``--no-build-isolation`` uses the setuptools already here)
into a temporary target directory, never into this environment; subprocesses see it through
``PYTHONPATH``, so bendoframe must find it through its entry point alone.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path


def install(example: Path, root: Path) -> dict[str, str]:
    """The environment of a process that has ``example`` installed; its source is copied to
    ``root / "src"`` (``BENDOFRAME_EXAMPLE``: its tests and scenes run from there, never
    writing into the repository)."""
    source = root / "src"
    shutil.copytree(
        example, source, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "build")
    )
    target = root / "site"
    pip = [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(target)]
    # Offline first: the build backend already installed (setuptools with ``wheel``, which
    # the test extra provides); else let pip fetch it into an isolated build environment.
    offline = subprocess.run(
        [*pip, "--no-build-isolation", "--no-index", str(source)],
        capture_output=True,
        text=True,
        check=False,
    )
    if offline.returncode != 0:
        isolated = subprocess.run([*pip, str(source)], capture_output=True, text=True, check=False)
        assert isolated.returncode == 0, (
            f"pip could not build the example:\n{offline.stderr}\n{isolated.stderr}"
        )
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(target), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env["BENDOFRAME_EXAMPLE"] = str(source)
    return env


def run(args: list[str], env: dict[str, str], cwd: Path) -> subprocess.CompletedProcess:
    """``python ARGS`` in ``cwd`` with ``env``, its output captured (at most 300 s)."""
    return subprocess.run(
        [sys.executable, *args],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
