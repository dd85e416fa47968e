"""Count the machine instructions of the reference run in two or more installs: a measure
of the code that the machine's speed does not move.

    python tests/benchmarks/instructions.py --pythons /venv/old/bin/python /venv/new/bin/python \\
        --settings 8:1e-6:BDF 8:1.5e-4:Radau --jobs 2

Timings on this shared machine drift by up to 2x between days and 1.5x within minutes
(tests/benchmarks/installs.py interleaves installs to compare them at all). valgrind's callgrind
counts the instructions a process executes instead: repeatable to ~0.5 % run to run. Each
install runs the scene (``spectral-pressure`` at degree N and rtol, atol = 1e-3 rtol, the
given ``numerics.method``) once untimed, then ``--repeats`` more times in a second process;
the difference of the two counts over ``--repeats`` is one run's instructions, start-up and
imports excluded. Needs ``valgrind`` on the PATH; each count takes a minute or two.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

_PROBE = """
import sys
import bendoframe as bf
cells, rtol, repeats, method = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
numerics = {"discretiser": {"name": "spectral-pressure", "degree": cells}, "rtol": rtol, "atol": rtol * 1e-3, "method": method}
def scene():
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                        "numerics": numerics, "run": {"t_end": 100.0}})
for _ in range(1 + repeats):
    bf.run_scene(scene())
"""


def counted(python: str, cells: int, rtol: float, method: str, repeats: int) -> int:
    """Instructions of one process (callgrind's ``Collected`` total)."""
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", python, "-c",
                          _PROBE, str(cells), str(rtol), str(repeats), method],
                         capture_output=True, text=True, check=True, cwd="/")
    return int(re.search(r"Collected : (\d+)", out.stderr).group(1))


def per_run(python: str, setting: tuple[int, float, str], repeats: int) -> float:
    return (counted(python, *setting, repeats) - counted(python, *setting, 0)) / repeats


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pythons", nargs="+", required=True, help="each install's interpreter")
    p.add_argument("--settings", nargs="+", default=["8:1e-6:BDF", "8:1.5e-4:Radau"], metavar="N:RTOL:METHOD")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--jobs", type=int, default=2, help="counts run side by side (they do not disturb each other)")
    args = p.parse_args(argv)
    settings = [(int(n), float(r), m) for n, r, m in (item.split(":") for item in args.settings)]
    pairs = [(python, s) for s in settings for python in args.pythons]
    with ThreadPoolExecutor(args.jobs) as pool:
        counts = list(pool.map(lambda pair: per_run(*pair, args.repeats), pairs))
    print(f"# {' '.join(sys.argv)}")
    print("N      rtol  method  M instructions a run  install")
    for (python, (cells, rtol, method)), count in zip(pairs, counts):
        print(f"{cells:<3} {rtol:8.2g}  {method:<7} {count / 1e6:10.1f}            {python}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
