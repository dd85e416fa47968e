"""Files the cases mutate, made once per harness run by the program itself: a result of
the cheap scene, a track sampled from it, and a finished sweep of it."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from hostile_cases.scenes import CHEAP_TOML, SWEEP_TOML


@dataclass
class Fixtures:
    """Where the shared files are: ``root/r.npz``, ``root/track.csv``, ``root/sweep/``."""

    root: Path
    python: str

    @property
    def result(self) -> bytes:
        return (self.root / "r.npz").read_bytes()

    @property
    def track(self) -> str:
        return (self.root / "track.csv").read_text()

    def copy_sweep(self, workdir: Path) -> None:
        """A finished sweep's records as ``workdir/sw`` (for ``sweep sw.toml -o sw``)."""
        shutil.copytree(self.root / "sweep", workdir / "sw")


def make(root: Path, python: str) -> Fixtures:
    """Run the cheap scene and its sweep in ``root`` and sample its track."""
    root.mkdir(parents=True, exist_ok=True)
    (root / "s.toml").write_text(CHEAP_TOML)
    (root / "sw.toml").write_text(SWEEP_TOML)
    cli = [python, "-m", "bendoframe.cli"]
    subprocess.run([*cli, "run", "s.toml", "-o", "r.npz"], cwd=root, check=True, capture_output=True)
    subprocess.run([*cli, "sweep", "sw.toml", "-o", "sweep", "-j", "1", "--no-progress"], cwd=root,
                   check=True, capture_output=True)
    code = ("import numpy as np; z = np.load('r.npz'); t, x = z['t'], z['x_plus']; "
            "i = np.unique(np.linspace(0, len(t) - 1, 12).astype(int)); "
            "open('track.csv', 'w').write('t,x_plus\\n' + ''.join(f'{float(t[k])!r},{float(x[k])!r}\\n' for k in i))")
    subprocess.run([python, "-c", code], cwd=root, check=True, capture_output=True)
    return Fixtures(root, python)
