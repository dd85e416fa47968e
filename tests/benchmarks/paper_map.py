"""The paper's (nu, V_hat) map at the default setting: how every run ends, and its cost.

    python tests/benchmarks/paper_map.py [--jobs 2]

nu = +-0.05 and +-10/9 .. +-10 (20 values), V_hat = 0.05 .. 0.5 (10 values), from
x_+(0) = 0.6 and 0.7: 400 scenes without a [numerics] table, each run in a worker process.
Prints the count of each status, the wall and CPU time, and every `failed` run with its
message (there should be none: docs/stability.md).
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import bendoframe as bf


def one(case: tuple[float, float, float]) -> tuple:
    nu, volume, x_plus = case
    scene = bf.validate({"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu}})
    start = time.process_time()
    result = bf.run_scene(scene)
    return nu, volume, x_plus, result.status.value, result.message, result.stats["steps"], time.process_time() - start


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jobs", type=int, default=2)
    args = p.parse_args(argv)
    magnitudes = np.concatenate([[0.05], np.linspace(10 / 9, 10, 9)])
    cases = [(float(nu), float(v), x0) for x0 in (0.6, 0.7)
             for nu in np.concatenate([-magnitudes[::-1], magnitudes]) for v in np.linspace(0.05, 0.5, 10)]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        runs = list(pool.map(one, cases, chunksize=4))
    wall = time.perf_counter() - start
    print(f"# {' '.join(sys.argv)}")
    print(f"{len(runs)} runs: {dict(collections.Counter(r[3] for r in runs))}; wall {wall:.1f} s with "
          f"{args.jobs} workers, CPU {sum(r[6] for r in runs):.1f} s, {sum(r[5] for r in runs)} steps")
    for run in runs:
        if run[3] == "failed":
            print("failed:", run)
    return 0


if __name__ == "__main__":
    sys.exit(main())
