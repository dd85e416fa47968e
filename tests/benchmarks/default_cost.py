"""The default setting's cost on the reference scene, beside another install's, alternately.

    python tests/benchmarks/default_cost.py --against /path/to/other/bin/python --rounds 7 --repeats 9

The reference scene (nu = 5, V_hat = 0.3, x_+(0) = 0.7) without ``[numerics]``: each
install's own default. Each round runs both installs in fresh interpreters, one after the
other (so a slow spell of the machine falls on both); each process runs the scene once
untimed, then ``--repeats`` times, and reports the median CPU time of ``run_scene``. Printed:
the median over the rounds for each install, its steps and t_0.7, and the ratio of this
install's to the other's.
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
repeats = int(sys.argv[1])
data = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "run": {"t_end": 100.0}}
bf.run_scene(bf.validate(data))
cpus = []
for _ in range(repeats):
    scene = bf.validate(data)
    start = time.process_time()
    result = bf.run_scene(scene)
    cpus.append(time.process_time() - start)
print(json.dumps({"cpu_s": statistics.median(cpus), "steps": result.stats["steps"], "t07": result.t_X(0.7)}))
"""


def measure(python: str, repeats: int) -> dict:
    out = subprocess.run([python, "-c", _PROBE, str(repeats)], capture_output=True, text=True, check=True, cwd="/")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--against", required=True, help="the other install's interpreter")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--repeats", type=int, default=9)
    args = p.parse_args(argv)
    pythons = [sys.executable, args.against]
    rows: dict[str, list[dict]] = {python: [] for python in pythons}
    for _ in range(args.rounds):
        for python in pythons:
            rows[python].append(measure(python, args.repeats))
    medians = {python: statistics.median(r["cpu_s"] for r in rows[python]) for python in pythons}
    print(f"# {' '.join(sys.argv)}")
    for python in pythons:
        last = rows[python][-1]
        print(f"{medians[python] * 1e3:8.1f} ms CPU  {last['steps']:4d} steps  t_0.7 = {last['t07']:.9f}  {python}")
    print(f"ratio {medians[sys.executable] / medians[args.against]:.3f} (this install / the other)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
