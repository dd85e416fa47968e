"""Work-precision and cost-per-step plots of the reference run, from tests/benchmarks/run.py's JSON.

    python tests/benchmarks/run.py --json tests/benchmarks/results/reference.json
    python docs/figures/performance.py tests/benchmarks/results/reference.json [more.json ...]

writes ``docs/figures/performance.png``: significant digits of t_0.7 against CPU time
(one line per discretiser and resolution, one point per rtol; digits against
``tests/benchmarks/run.py``'s REFERENCE_T07, whatever reference a file was measured with), and
CPU time per step against the finite-volume cell count.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parents[1] / "tests" / "benchmarks"))
from run import REFERENCE_T07

from bendoframe.studies.convergence.richardson import significant_digits


def plot(measurements: dict, out: Path) -> None:
    runs = [dict(r, digits=significant_digits(abs(r["t07"] - REFERENCE_T07), REFERENCE_T07))
            for r in measurements["runs"] if r.get("t07") is not None]
    for r in runs:
        r.setdefault("discretiser", "finite-volume")  # files written before the option existed
    series = sorted({(r["discretiser"], r["cells"]) for r in runs})
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for name, n in series:
        rows = sorted((r for r in runs if (r["discretiser"], r["cells"]) == (name, n)), key=lambda r: -r["rtol"])
        label = f"spectral-pressure, N = {n}" if name == "spectral-pressure" else f"{name}, {n} cells"
        left.plot([r["cpu_s"] for r in rows], [r["digits"] for r in rows], "o-" if name != "finite-volume" else "s--",
                  label=label)
        for r in rows:
            left.annotate(f"{r['rtol']:.0e}", (r["cpu_s"], r["digits"]), fontsize=6, alpha=0.7)
    left.set_xscale("log")
    left.set_xlabel("CPU time per run [s]")
    left.set_ylabel("significant digits of $t_{0.7}$")
    left.set_title("work-precision (labels: rtol)")
    left.legend(fontsize=7)
    runs = [r for r in runs if r["discretiser"] == "finite-volume"]
    cells = sorted({r["cells"] for r in runs})
    for rtol in sorted({r["rtol"] for r in runs}):
        rows = sorted((r for r in runs if r["rtol"] == rtol), key=lambda r: r["cells"])
        right.plot([r["cells"] for r in rows], [r["cpu_per_step_ms"] for r in rows], "o-", label=f"rtol {rtol:.0e}")
    base = min(r["cpu_per_step_ms"] for r in runs if r["cells"] == cells[0])
    right.plot(cells, [base * n / cells[0] for n in cells], "k--", lw=0.8, label="linear in cells")
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlabel("cells")
    right.set_ylabel("CPU time per step [ms]")
    right.set_title("cost per step")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    sources = [Path(a) for a in sys.argv[1:]] or [HERE.parents[1] / "tests/benchmarks/results/reference.json"]
    runs = [run for source in sources for run in json.loads(source.read_text())["runs"]]
    plot({"runs": runs}, HERE / "performance.png")
