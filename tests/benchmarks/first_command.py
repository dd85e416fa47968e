"""Time README's first command, ``bendoframe run example:reference``, as a user runs it.

    python tests/benchmarks/first_command.py --repeats 11 --record tests/benchmarks/results/first_command.json
    python tests/benchmarks/first_command.py --repeats 11 --against /path/to/other/venv/bin/python

Each repeat starts a fresh interpreter (``python -m bendoframe run ...``, output to a
temporary file) and takes its wall time, start-up included; with ``--against`` the two
interpreters (two installs, e.g. the commit before and after a change) run alternately, so
that a slow spell of a shared machine slows both alike. Bytecode is written and kept
(``PYTHONDONTWRITEBYTECODE`` unset), as in an installed package; the first run of each is a
warm-up and not counted. Reports the median and the quartiles of the wall time and the
median CPU time, with the repeats and the machine's load average before and after (on a
shared machine the load decides much of the time: compare two installs with ``--against``,
not two reports taken at different loads). ``--record FILE`` also writes the report of the
first interpreter as JSON: README's sentence on the first command quotes that file, and
tests/house/test_readme.py checks that it does.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCENE = Path(__file__).resolve().parents[2] / "bendoframe" / "examples" / "reference.toml"


def once(python: str, out: Path) -> tuple[float, float]:
    """Wall and CPU seconds (user and system) of one first command in a fresh interpreter."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([python, "-m", "bendoframe", "run", str(SCENE), "-o", str(out)], env=env,
                   check=True, capture_output=True, cwd=out.parent)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=11)
    p.add_argument("--python", default=sys.executable, help="the interpreter whose install is timed")
    p.add_argument("--against", help="a second interpreter, run alternately")
    p.add_argument("--record", type=Path, help="write the first interpreter's report to this JSON file")
    args = p.parse_args(argv)
    pythons = [args.python] + ([args.against] if args.against else [])
    times: dict[str, list[tuple[float, float]]] = {python: [] for python in pythons}
    load_before = os.getloadavg()
    print(f"{args.repeats} repeats (after a warm-up) of each of {len(pythons)} interpreter(s); {_load(load_before)}")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "reference.npz"
        for python in pythons:
            once(python, out)  # warm-up: bytecode written, files cached
        for _ in range(args.repeats):
            for python in pythons:
                times[python].append(once(python, out))
    load_after = os.getloadavg()
    reports = {}
    for python, runs in times.items():
        walls = [wall for wall, _ in runs]
        q1, median, q3 = statistics.quantiles(walls, n=4) if len(walls) > 1 else walls * 3
        cpu = statistics.median(c for _, c in runs)
        reports[python] = {"median_s": round(median, 2), "quartiles_s": [round(q1, 2), round(q3, 2)],
                           "cpu_median_s": round(cpu, 2), "repeats": len(walls)}
        print(f"{python}: median {median:.2f} s (quartiles {q1:.2f}-{q3:.2f} s, {len(walls)} runs; "
              f"CPU {cpu:.2f} s)")
    print(f"after: {_load(load_after)}")
    if args.record:
        record = {**reports[args.python], "load_before": [round(x, 2) for x in load_before],
                  "load_after": [round(x, 2) for x in load_after], "cores": os.cpu_count(),
                  "python": platform.python_version(), "date": time.strftime("%Y-%m-%d")}
        args.record.write_text(json.dumps(record, indent=1) + "\n")
    return 0


def _load(load: tuple[float, float, float]) -> str:
    """The load average over 1, 5 and 15 minutes, and the cores it is shared by."""
    one, five, fifteen = load
    return f"load average {one:.2f}, {five:.2f}, {fifteen:.2f} on {os.cpu_count()} cores"


if __name__ == "__main__":
    sys.exit(main())
