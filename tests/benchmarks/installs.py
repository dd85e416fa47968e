"""Time the reference run in two or more installs alternately: the code, not the machine.

    python tests/benchmarks/installs.py --pythons /venv/old/bin/python /venv/new/bin/python \\
        --settings 8:1e-6:BDF 12:1e-8:BDF 8:1e-3:Radau 16:1e-5:Radau --rounds 5 --repeats 9

This machine's speed drifts (and was 3-4 times slower in one month than in the one before),
so a timing is comparable only with another taken beside it. Each install (a virtual
environment holding one commit of bendoframe, e.g. ``pip install --no-deps -e`` of a git
worktree) runs every setting in its own interpreter; rounds interleave the installs and the
settings, so a slow spell falls on all alike. Each process runs the scene once untimed, then
``--repeats`` times, and reports the median CPU time of ``run_scene``; the table gives the
median of those over the rounds, with the steps and t_0.7 of each install.

The scene is the paper's reference (nu = 5, V_hat = 0.3, x_+(0) = 0.7) with
``spectral-pressure`` at degree N and the given rtol (atol = 1e-3 rtol), advanced by the
given ``numerics.method`` (left out: the install's default). An install that cannot run a
setting (an older commit without Radau for balance systems) shows a dash there.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

_PROBE = """
import json, statistics, sys, time
import bendoframe as bf
cells, rtol, repeats, method = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
numerics = {"discretiser": {"name": "spectral-pressure", "degree": cells}, "rtol": rtol, "atol": rtol * 1e-3}
if method:
    numerics["method"] = method
def scene():
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                        "numerics": numerics, "run": {"t_end": 100.0}})
bf.run_scene(scene())
cpus = []
for _ in range(repeats):
    s = scene()
    start = time.process_time()
    result = bf.run_scene(s)
    cpus.append(time.process_time() - start)
print(json.dumps({"cpu_s": statistics.median(cpus), "steps": result.stats["steps"], "t07": result.t_X(0.7)}))
"""


def measure(python: str, cells: int, rtol: float, method: str, repeats: int) -> dict | None:
    """One process's median, or ``None`` if the install refuses the setting."""
    out = subprocess.run([python, "-c", _PROBE, str(cells), str(rtol), str(repeats), method],
                         capture_output=True, text=True, check=False, cwd="/")
    if out.returncode != 0:
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pythons", nargs="+", required=True, help="each install's interpreter")
    p.add_argument("--settings", nargs="+", default=["8:1e-6:BDF", "12:1e-8:BDF", "8:1e-3:Radau", "16:1e-5:Radau"],
                   metavar="N:RTOL[:METHOD]")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--repeats", type=int, default=9)
    args = p.parse_args(argv)
    settings = [(int(n), float(r), (m or [""])[0]) for n, r, *m in (item.split(":") for item in args.settings)]
    runs: dict[tuple, list[dict]] = {(python, s): [] for python in args.pythons for s in settings}
    for _ in range(args.rounds):
        for setting in settings:
            for python in args.pythons:
                runs[(python, setting)].append(measure(python, *setting, args.repeats))
    print(f"# {' '.join(sys.argv)}")
    print("N      rtol  method  steps  t_0.7        CPU ms (median of rounds)  install")
    for setting in settings:
        for python in args.pythons:
            rows = [row for row in runs[(python, setting)] if row is not None]
            head = f"{setting[0]:<3} {setting[1]:8.2g}  {setting[2] or 'default':<7}"
            if not rows:
                print(f"{head} {'-':>5}  {'-':<11}  {'-':>8}                  {python}")
                continue
            cpu = statistics.median(row["cpu_s"] for row in rows) * 1e3
            print(f"{head} {rows[-1]['steps']:5d}  {rows[-1]['t07']:.9f}  {cpu:8.1f}                  {python}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
