"""The error and cost of the fit's and the posterior chain's settings, on eight scenes.

    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/sampling_setting.py [--out FILE]

For each of eight scenes over nu in [-8, 8], V_hat in [0.1, 0.4] and x_+(0) in [0.5, 0.7]
the converged reference (``model_setting.REFERENCE``: accuracy 1e-10, the degree by error
control) gives x_+ at 40 times spread over the run to the free end; each setting gives x_+ at
the same times the way a fit reads it (the cubic Hermite interpolant of its recorded path,
``model_track``). Reported per setting: the largest |x_+ - x_ref| over the scenes and times
(in L), and the CPU time per run of the eight scenes run one at a time and as one batch, the
medians of ``--rounds`` rounds. The settings: the fit's ladder (:data:`.model_setting.LADDER`,
BDF) and the chain's (:data:`.sampling_setting.SAMPLING_LADDER`, Radau).
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

import numpy as np
from bench_report import emit, head

import bendoframe as bf
from bendoframe.scenes.runner import run_scenes
from bendoframe.studies.fit.model_setting import LADDER, REFERENCE
from bendoframe.studies.fit.model_track import _hermite_path
from bendoframe.studies.fit.sampling_setting import SAMPLING_LADDER

#: (nu, V_hat, x_+(0)): the ranges' corners and middles, a wetting and a non-wetting half.
SCENES = ((-8.0, 0.1, 0.5), (-4.0, 0.4, 0.7), (-1.0, 0.2, 0.6), (1.0, 0.3, 0.55),
          (2.0, 0.15, 0.65), (4.0, 0.35, 0.5), (6.0, 0.25, 0.7), (8.0, 0.1, 0.6))
TIMES = 40


def _scene(nu: float, volume: float, x_plus: float, numerics: dict) -> bf.Scene:
    num = {k: copy.deepcopy(v) for k, v in numerics.items() if v is not None}
    return bf.validate({"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu},
                        "numerics": num, "run": {"profiles": 0, "t_end": 1e4}})


def _cpu(scenes: list[bf.Scene], batch: int) -> tuple[float, list[bf.Result]]:
    start = time.process_time()
    results = run_scenes(scenes, batch=batch)
    return (time.process_time() - start) / len(scenes), results


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--out", default=None, help="append the report to this file")
    args = p.parse_args(argv)
    references = [bf.run(_scene(*case, REFERENCE)) for case in SCENES]
    times = [np.linspace(0.0, ref.t[-1], TIMES) for ref in references]
    wanted = [_hermite_path(ref, t) for ref, t in zip(references, times)]
    lines = [*head("sampling_setting.py", argv),
             f"references: {', '.join(r.status.value for r in references)}",
             f"{'setting':<58} {'error (L)':>10} {'steps':>6} {'alone ms':>9} {'batch ms':>9}"]
    for name, settings in (("fit", LADDER), ("chain", SAMPLING_LADDER)):
        for level, setting in enumerate(settings):
            scenes = [_scene(*case, setting) for case in SCENES]
            alone = statistics.median(_cpu(scenes, 1)[0] for _ in range(args.rounds))
            rounds = [_cpu(scenes, len(scenes)) for _ in range(args.rounds)]
            batched, results = statistics.median(c for c, _ in rounds), rounds[0][1]
            error = max(float(np.max(np.abs(_hermite_path(r, t) - w))) for r, t, w in zip(results, times, wanted))
            steps = statistics.median(r.stats["steps"] for r in results) if "steps" in results[0].stats else \
                statistics.median(r.t.size - 1 for r in results)
            disc = setting["discretiser"]
            label = f"{name} {level}: degree {disc['degree']}, {setting['method']} rtol {setting['rtol']:g}"
            lines.append(f"{label:<58} {error:10.2e} {steps:6.0f} {1e3 * alone:9.1f} {1e3 * batched:9.1f}")
    emit(lines, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
