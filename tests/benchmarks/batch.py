"""Many runs at once against one at a time, on the targets of docs/performance.md ("Many runs at once").

    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/batch.py map --rounds 3 [--effect inclination]
    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/batch.py params --rounds 3
    python tests/benchmarks/batch.py fig4 --work /tmp/fig4
    python tests/benchmarks/batch.py sweep --cases 10000 --work /tmp/sweep
    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/batch.py bdf --rounds 3
    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/batch.py fit [--jobs 2]
    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/batch.py posterior [--jobs 2]

``map``: the first 64 cases of fig. 4's map (x_+(0) = 0.7, nu in -10..10 without 0, V_hat in
0.1..0.55, the default setting, no wall profiles, as a sweep runs them), run one at a time
(``run_scenes(batch=1)``) and together (``batch=64``) in turn in this process, on one core: the
CPU time of each (medians over the rounds), their ratio, the largest difference of t_0.7 and
of the step counts between the two, and where a batched pass spends its time (cProfile);
``--effect`` runs them with a batched effect (``EFFECTS``: a tilt, evaporation, or the line force).
``params``: the same comparison on a sweep over a plugin's parameter, one layout: 16 cases of
the map's wetting half, each tilted at the four angles of ``ANGLES``.
``fig4`` and ``sweep``: the wall time of ``bendoframe figure fig4`` and of ``bendoframe sweep``
over a grid of the map, ``-j 2``, with ``--batch 64`` and ``--batch 1``, each from an empty
work directory. ``bdf``: batches of 2, 6, 10 and 64 runs at a fit's setting (the BDF at
degree 8, rtol 1e-6, no spatial estimate: ``FAST_NUMERICS``) over a grid of nu in 3..7 and
V_hat in 0.2..0.4, alone and together, one core. ``fit`` and ``posterior``: the fit benchmark's two-parameter fit (nu and V_hat
of its 50-point track, tests/benchmarks/test_fit_benchmarks.py) with its runs in batches, and
a two-parameter posterior (nu and t0) with 32 walkers, its chain as long as emcee's
autocorrelation criterion asks (50 tau), each with ``--jobs`` workers (wall time, and CPU time
of this process and the workers).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import math
import pstats
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from bench_report import emit, head

import bendoframe as bf
from bendoframe.scenes.runner import run_scenes
from bendoframe.studies.figures.fig4 import FULL, X

#: The effects of ``map --effect`` at each nu: a tilt (Bo = 0.5, beta = 10 degrees), evaporation
#: (E = 0.05), the meniscus line force (lambda = 0.03, with the sign of nu as tan(theta) has).
EFFECTS = {"inclination": lambda nu: {"name": "inclination", "bond": 0.5, "angle": 10.0},
           "evaporation": lambda nu: {"name": "evaporation", "rate": 0.05},
           "line-force": lambda nu: {"name": "line-force", "ratio": math.copysign(0.03, nu)}}


def map_scenes(count: int, effect: str | None = None) -> list[bf.Scene]:
    """The first ``count`` cases of fig. 4's map, at the default setting (with ``EFFECTS[effect]``)."""
    pairs = [(nu, V) for nu in FULL["nus"] for V in FULL["volumes"]][:count]
    return [bf.validate({"drop": {"volume": V, "x_plus": X},
                         "physics": {"bendability": nu, "effects": [EFFECTS[effect](nu)] if effect else []},
                         "run": {"t_end": 1000.0, "profiles": 0}}) for nu, V in pairs]


def _cpu(scenes: list[bf.Scene], batch: int) -> tuple[float, list[bf.Result]]:
    start = time.process_time()
    results = run_scenes(scenes, batch=batch)
    return time.process_time() - start, results


def _profile(scenes: list[bf.Scene], batch: int, lines: int = 16) -> str:
    profiler = cProfile.Profile()
    profiler.runcall(run_scenes, scenes, batch=batch)
    out = io.StringIO()
    pstats.Stats(profiler, stream=out).sort_stats("tottime").print_stats(lines)
    return "\n".join(line for line in out.getvalue().splitlines() if line.strip())


#: ``params``: the tilt angles (Bo = 0.5) of the sweep over a plugin parameter.
ANGLES = (0.0, 10.0, 20.0, 30.0)


def params_scenes(count: int) -> list[bf.Scene]:
    """``count`` cases of the map's wetting half (nu = 1, 2, ...), each at every angle of ``ANGLES``."""
    pairs = [(nu, V) for nu in FULL["nus"] if nu > 0 for V in FULL["volumes"]]
    return [bf.validate({"drop": {"volume": V, "x_plus": X},
                         "physics": {"bendability": nu, "effects": [{"name": "inclination", "bond": 0.5, "angle": a}]},
                         "run": {"t_end": 1000.0, "profiles": 0}})
            for nu, V in pairs for a in ANGLES][:count]


def bench_params(args) -> list[str]:
    lines = _alone_and_together(params_scenes(args.cases), args.rounds)
    return [f"{args.cases} tilted cases of the map's wetting half at the angles {ANGLES} (one layout), " + lines[0],
            *lines[1:]]


def bench_map(args) -> list[str]:
    lines = _alone_and_together(map_scenes(args.cases, args.effect), args.rounds)
    effect = f" with {EFFECTS[args.effect](1.0)}" if args.effect else ""
    lines[3] += " (target 10)"
    return [f"{args.cases} cases of the paper's map{effect}, " + lines[0], *lines[1:]]


def _alone_and_together(scenes: list[bf.Scene], rounds: int) -> list[str]:
    """CPU time of ``scenes`` one at a time and in one batch, in turn ``rounds`` times."""
    cases = len(scenes)
    run_scenes(scenes[:4], batch=4)  # imports and each degree's maps built once, untimed
    alone, together = [], []
    for _ in range(rounds):
        cpu, single = _cpu(scenes, 1)
        alone.append(cpu)
        cpu, batched = _cpu(scenes, cases)
        together.append(cpu)
    t1 = np.array([np.nan if r.t_X(X) is None else r.t_X(X) for r in single])
    t2 = np.array([np.nan if r.t_X(X) is None else r.t_X(X) for r in batched])
    same = sum(a.status == b.status and a.stats == b.stats for a, b in zip(single, batched))
    a, b = statistics.median(alone), statistics.median(together)
    steps = sum(r.stats["steps"] for r in batched)
    return [
        (f"{steps} accepted steps in all; CPU s per round: "
        f"one at a time {', '.join(f'{v:.3f}' for v in alone)}; batch {', '.join(f'{v:.3f}' for v in together)}"),
        f"one at a time: {a:.3f} s CPU ({a / cases * 1e3:.2f} ms per case)",
        f"batch of {cases}: {b:.3f} s CPU ({b / cases * 1e3:.2f} ms per case, {b / steps * 1e6:.0f} us per case-step)",
        f"throughput ratio {a / b:.2f}",
        (f"same status and work counts: {same} of {cases}; largest relative t_0.7 difference "
        f"{np.nanmax(np.abs(t2 - t1) / t1):.1e}"),
        "", "where a batched pass spends its time (cProfile, own time):", _profile(scenes, cases),
    ]


def bench_bdf(args) -> list[str]:
    from bendoframe.studies.fit.model_track import FAST_NUMERICS

    lines = []
    for size in (2, 6, 10, 64):
        side = int(np.ceil(size**0.5))
        pairs = [(nu, V) for nu in np.linspace(3.0, 7.0, side) for V in np.linspace(0.2, 0.4, side)][:size]
        scenes = [bf.validate({"drop": {"volume": float(V), "x_plus": 0.6}, "physics": {"bendability": float(nu)},
                               "numerics": FAST_NUMERICS, "run": {"t_end": 1000.0, "profiles": 0}})
                  for nu, V in pairs]
        run_scenes(scenes[:1], batch=1)  # the degree's maps built once, untimed
        alone, together = [], []
        for _ in range(args.rounds):
            cpu, single = _cpu(scenes, 1)
            alone.append(cpu)
            cpu, batched = _cpu(scenes, size)
            together.append(cpu)
        a, b = statistics.median(alone), statistics.median(together)
        same = sum(x.status == y.status and x.stats == y.stats for x, y in zip(single, batched))
        t1 = np.array([r.t_X(0.7) for r in single])
        t2 = np.array([r.t_X(0.7) for r in batched])
        lines.append(f"BDF batch of {size}: alone {a:.3f} s CPU, together {b:.3f} s: {a / b:.2f} times; "
                     f"same status and work counts {same} of {size}, largest relative t_0.7 difference "
                     f"{np.max(np.abs(t2 - t1) / t1):.1e}")
    return lines


def _wall(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - start


def bench_cli(args, what: str) -> list[str]:
    lines = []
    for batch in (64, 1):
        work = Path(args.work) / f"batch{batch}"
        shutil.rmtree(work, ignore_errors=True)
        work.mkdir(parents=True)
        if what == "fig4":
            command = [sys.executable, "-m", "bendoframe", "figure", "fig4", "-o", str(work), "-j", "2",
                       "--batch", str(batch), "--no-progress"]
        else:
            side = round(args.cases ** 0.5)
            nus = [float(v) for v in np.linspace(-10, 10, side + 1) if abs(v) > 1e-9][:side]
            volumes = [float(v) for v in np.round(np.linspace(0.1, 0.55, side), 4)]
            (work / "sweep.toml").write_text(
                "[sweep]\nt_X = [0.7]\n[base.drop]\nvolume = 0.3\nx_plus = 0.7\n[base.physics]\nbendability = 5.0\n"
                "[base.run]\nprofiles = 0\nt_end = 1000.0\n[axes]\n"
                f'"physics.bendability" = {json.dumps(nus)}\n"drop.volume" = {json.dumps(volumes)}\n')
            command = [sys.executable, "-m", "bendoframe", "sweep", str(work / "sweep.toml"), "-o", str(work / "out"),
                       "-j", "2", "--batch", str(batch), "--no-progress"]
        lines.append(f"{what} --batch {batch}: {_wall(command):.1f} s wall ({' '.join(command[3:])})")
    return lines


def _fit_model(free):
    sys.path.insert(0, str(Path(__file__).parent))
    from test_fit_benchmarks import PLUGINS, _start, _track  # the fit benchmark's track and starts

    from bendoframe.studies.fit import make_model
    start = _start(physics={"bendability": 4.0}, drop={"volume": 0.25, "x_plus": 0.6}) if "drop.volume" in \
        [f[0] for f in free] else _start(physics={"bendability": 4.0})
    return make_model(_track(), start, free, PLUGINS)


def bench_fit(args) -> list[str]:
    from bendoframe.studies.fit import fit_track
    from bendoframe.studies.fit.workers import Workers

    walls, cpus = [], []
    for _ in range(args.rounds):
        model = _fit_model([("physics.bendability", 1.0, 20.0), ("drop.volume", 0.1, 0.55)])
        model.forget()
        start, cpu = time.perf_counter(), time.process_time()
        with Workers(args.jobs) as workers:
            fitted = fit_track(model, workers)
            cpus.append(time.process_time() - cpu + workers.worker_cpu_s)
        walls.append(time.perf_counter() - start)
    return [(f"two-parameter fit (nu, V_hat), jobs {args.jobs}: {statistics.median(walls):.1f} s wall (rounds "
             f"{', '.join(f'{w:.1f}' for w in walls)}), {statistics.median(cpus):.1f} s CPU with the workers'; "
             f"nu = {fitted.best.x[0]:.5f}, V = {fitted.best.x[1]:.5f} (target < 5 s)")]


def bench_posterior(args) -> list[str]:
    from bendoframe.studies.fit import fit_track
    from bendoframe.studies.fit.posterior import sample_fit
    from bendoframe.studies.fit.workers import Workers

    model = _fit_model([("physics.bendability", 1.0, 20.0), ("t0", -0.5, 0.5)])
    model.forget()
    with Workers(args.jobs) as workers:
        fitted = fit_track(model, workers)
        post = sample_fit(fitted, workers, walkers=32)
    from bendoframe.studies.fit.report import posterior_lines

    tau = ", ".join(f"{t:.1f}" for t in post.autocorrelation_time)
    return [(f"posterior (nu, t0), 32 walkers, jobs {args.jobs}: {post.wall_s:.1f} s wall, {post.cpu_s:.1f} s CPU "
             f"with the workers'; {post.steps} steps ({post.burn} burn-in), {post.evaluations} evaluations; "
             f"autocorrelation times {tau} steps; long enough by emcee's criterion: {post.long_enough} "
             "(target < 60 s)"), *posterior_lines(post.as_dict())]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", choices=("map", "params", "fig4", "sweep", "bdf", "fit", "posterior"))
    p.add_argument("--cases", type=int, default=None)
    p.add_argument("--effect", choices=sorted(EFFECTS), default=None, help="map: with this effect (EFFECTS)")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--jobs", type=int, default=2, help="fit and posterior: workers (default: the two cores)")
    p.add_argument("--work", default="/tmp/bendoframe-batch-benchmark")
    p.add_argument("--out", default=None, help="append the report to this file")
    args = p.parse_args(argv)
    args.cases = args.cases or (64 if args.what in ("map", "params") else 10_000)
    body = {"map": bench_map, "params": bench_params, "bdf": bench_bdf, "fit": bench_fit,
            "posterior": bench_posterior}.get(args.what)
    lines = body(args) if body else bench_cli(args, args.what)
    emit(head("batch.py", argv) + lines, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
