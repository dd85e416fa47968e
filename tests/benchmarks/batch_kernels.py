"""The spectral-pressure evaluations on a case axis against the loop over single-case calls.

    python tests/benchmarks/batch_kernels.py --repeats 31 > tests/benchmarks/results/batch_kernels.txt

The states are those of real runs of the paper's map at the default setting (nu in
{-5, -1, 1, 5, 20}, V in {0.1, 0.3, 0.6}, x_+(0) in {0.5, 0.7}) at the degree most of their
steps take (12); a batch of B cases takes B of them, each with its own run's system. For B in
(1, 8, 64) each evaluation is timed as one ``cases_*`` call and as the loop of the single-case
calls it replaces (``balances`` of K = 3 stage states, ``balance_jacobian``, ``min_gap``,
``spatial_error``), the median over the repeats (time.perf_counter), each repeat on states
scaled by a new factor 1 + 1e-12 r so that no single-case cache answers. Printed: microseconds
per case for both and their ratio, and the whole set of one step of the integrator (three
Newton iterations' balances, one Jacobian, one narrowest gap and one estimate) per case.
BLAS is held to one thread, as while a run integrates.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import bendoframe as bf
from bendoframe.interfaces import Observer
from bendoframe.solver.blas_threads import one_blas_thread

DEGREE = 12  # the default's starting degree, where most of a default run's steps are taken
STAGES = 3
SIZES = (1, 8, 64)


class _States(Observer):
    name = "keep-states"

    def __init__(self) -> None:
        super().__init__()
        self.kept = []

    def accepted(self, step):
        if step.system.N == DEGREE and step.t > 0.0:
            self.kept.append((step.system, step.t, step.y.copy()))

    def value(self):
        return None


def paper_states() -> list:
    keep = _States()
    for nu in (-5.0, -1.0, 1.0, 5.0, 20.0):
        for volume in (0.1, 0.3, 0.6):
            for x_plus in (0.5, 0.7):
                if x_plus - volume >= 0.0:
                    scene = bf.validate({"drop": {"volume": volume, "x_plus": x_plus},
                                         "physics": {"bendability": nu}, "run": {"t_end": 1e4}})
                    bf.run_scene(scene, watchers=[keep])
    return keep.kept


def _median_us(call, repeats: int, rows: list) -> float:
    """Median microseconds of ``call(rows[r])`` over the repeats (the rows prepared beforehand)."""
    times = []
    for r in range(repeats):
        args = rows[r]
        start = time.perf_counter()
        call(*args)
        times.append(time.perf_counter() - start)
    return 1e6 * statistics.median(times)


def measure(states: list, B: int, repeats: int) -> dict[str, tuple[float, float]]:
    """name -> (batched, looped) microseconds per case."""
    picked = [states[(7 * b) % len(states)] for b in range(B)]  # a spread of nu, drops and times
    systems = [s for s, _, _ in picked]
    first = systems[0]
    t = np.array([tk for _, tk, _ in picked])
    y = np.array([yk for _, _, yk in picked])
    ts = t[:, None] + np.array([0.2, 0.6, 1.0]) * 1e-3
    ys = y[:, None, :] * (1.0 + 1e-4 * np.arange(1, STAGES + 1))[None, :, None]
    scaled = [1.0 + 1e-12 * (r + 1) for r in range(repeats)]
    runs = {
        "balances (K = 3)": (lambda ys_: first.cases_balances(systems, ts, ys_),
                             lambda ys_: [s.balances(tk, yk) for s, tk, yk in zip(systems, ts, ys_)],
                             [(ys * f,) for f in scaled]),
        "jacobian": (lambda y_: first.cases_jacobians(systems, t, y_),
                     lambda y_: [s.balance_jacobian(float(tk), yk) for s, tk, yk in zip(systems, t, y_)],
                     [(y * f,) for f in scaled]),
        "min_gap": (lambda y_: first.cases_min_gaps(systems, y_),
                    lambda y_: [s.min_gap(yk) for s, yk in zip(systems, y_)], [(y * f,) for f in scaled]),
        "spatial_error": (lambda y_: first.cases_spatial_errors(systems, t, y_),
                          lambda y_: [s.spatial_error(float(tk), yk) for s, tk, yk in zip(systems, t, y_)],
                          [(y * f,) for f in scaled]),
    }
    out = {}
    for name, (batched, looped, rows) in runs.items():
        batched(*rows[0])  # warm: the companion degree's maps are built once per process
        out[name] = (_median_us(batched, repeats, rows) / B, _median_us(looped, repeats, rows) / B)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=31)
    args = parser.parse_args()
    states = paper_states()
    print(f"# {len(states)} states of degree {DEGREE} from the paper's map; median of {args.repeats} repeats;")
    print("# microseconds per case (2 shared cores, under load: noisy)")
    print(f"{'evaluation':<18} {'B':>3} {'batched':>9} {'loop':>9} {'loop/batched':>12}")
    for B in SIZES:
        with one_blas_thread():  # as a run integrates (bendoframe.solver.blas_threads)
            times = measure(states, B, args.repeats)
        for name, (batched, looped) in times.items():
            print(f"{name:<18} {B:>3} {batched:>9.1f} {looped:>9.1f} {looped / batched:>12.1f}")
        step = [3.0 * times["balances (K = 3)"][i] + sum(times[k][i] for k in ("jacobian", "min_gap", "spatial_error"))
                for i in (0, 1)]
        print(f"{'one step':<18} {B:>3} {step[0]:>9.1f} {step[1]:>9.1f} {step[1] / step[0]:>12.1f}")


if __name__ == "__main__":
    main()
