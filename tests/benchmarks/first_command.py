"""Time README's first command, ``bendoframe run example:reference``, as a user runs it.

    python tests/benchmarks/first_command.py --repeats 9
    python tests/benchmarks/first_command.py --repeats 9 --against /path/to/other/venv/bin/python

Each repeat starts a fresh interpreter (``python -m bendoframe run ...``, output to a
temporary file) and takes its wall time, start-up included; with ``--against`` the two
interpreters (two installs, e.g. the commit before and after a change) run alternately, so
that a slow spell of a shared machine slows both alike. Bytecode is written and kept
(``PYTHONDONTWRITEBYTECODE`` unset), as in an installed package; the first run of each is a
warm-up and not counted. Reports the median and the quartiles, with the repeats and the
machine's load average before and after (on a shared machine the load decides much of the
time: compare two installs with ``--against``, not two reports taken at different loads).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCENE = Path(__file__).resolve().parents[2] / "bendoframe" / "examples" / "reference.toml"


def once(python: str, out: Path) -> float:
    """Wall seconds of one first command in a fresh interpreter."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    start = time.perf_counter()
    subprocess.run([python, "-m", "bendoframe", "run", str(SCENE), "-o", str(out)], env=env,
                   check=True, capture_output=True, cwd=out.parent)
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=9)
    p.add_argument("--python", default=sys.executable, help="the interpreter whose install is timed")
    p.add_argument("--against", help="a second interpreter, run alternately")
    args = p.parse_args(argv)
    pythons = [args.python] + ([args.against] if args.against else [])
    times: dict[str, list[float]] = {python: [] for python in pythons}
    print(f"{args.repeats} repeats (after a warm-up) of each of {len(pythons)} interpreter(s); {_load()}")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "reference.npz"
        for python in pythons:
            once(python, out)  # warm-up: bytecode written, files cached
        for _ in range(args.repeats):
            for python in pythons:
                times[python].append(once(python, out))
    for python, walls in times.items():
        q1, median, q3 = statistics.quantiles(walls, n=4) if len(walls) > 1 else walls * 3
        print(f"{python}: median {median:.2f} s (quartiles {q1:.2f}-{q3:.2f} s, {len(walls)} runs)")
    print(f"after: {_load()}")
    return 0


def _load() -> str:
    """The load average over 1, 5 and 15 minutes, and the cores it is shared by."""
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f}, {five:.2f}, {fifteen:.2f} on {os.cpu_count()} cores"


if __name__ == "__main__":
    sys.exit(main())
