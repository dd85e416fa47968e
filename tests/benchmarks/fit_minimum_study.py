"""Evidence that a fit's reported best fit is its minimum, over held-out synthetic tracks.

    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/fit_minimum_study.py --count 50 --jobs 2

Draws the tracks of tests/fit_minimum.py (a converged reference run, not the fit's
setting; nu over [-8, 8], V_hat in [0.1, 0.4], x_+(0) in [0.5, 0.7], offsets, noise
0.001-0.005), fits each with nu and t0 free from two starts, and writes
tests/benchmarks/results/fit_minimum.json (every fit's values, errors, lowest profile
point, restarts and model setting) and fit_minimum.md (the table docs/fitting.md shows).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/: the shared study

from fit_minimum import study, summary, table

RESULTS = Path(__file__).resolve().parent / "results"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=50)
    parser.add_argument("--seed", type=int, default=2027)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=RESULTS / "fit_minimum")
    args = parser.parse_args()
    t0 = time.time()
    result = study(args.seed, args.count, args.jobs)
    result["wall_s"] = time.time() - t0
    result["load_average"] = Path("/proc/loadavg").read_text().split()[:3]
    args.out.with_suffix(".json").write_text(json.dumps(result, indent=1))
    args.out.with_suffix(".md").write_text(table(result))
    print(summary(result), f"wall {result['wall_s']:.0f} s", sep="\n")


if __name__ == "__main__":
    main()
