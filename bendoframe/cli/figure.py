"""``bendoframe figure NAME``: compute one of the paper's figures; PNG, CSV and JSON out.

The files and the sweeps' directory are checked writable before any case runs; a figure
whose every case failed writes nothing and exits 1, one with some failed says how many.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bendoframe.cli import interrupts
from bendoframe.extras import needs
from bendoframe.host.manager import Plugins
from bendoframe.interfaces.discretiser import Discretiser
from bendoframe.results.arguments import BATCH, JOBS
from bendoframe.results.atomic_file import check_output_files
from bendoframe.solver.settings import DEFAULT_BATCH

NAMES = ("fig3", "fig4", "small-volume", "trapping", "train")


def register(subparsers) -> None:
    p = subparsers.add_parser("figure", help="make one of the paper's figures (PNG + data)")
    p.add_argument("name", choices=NAMES, help="fig3, fig4, small-volume (the supplement's), trapping (PRF 2021) or train "
                   "(drop trains)")
    p.add_argument(
        "-o", "--output", default="figures", help="output directory (default: ./figures)"
    )
    p.add_argument("--quick", action="store_true", help="a few cases at a coarse setting (seconds)")
    p.add_argument("--discretiser", help="the scheme (default: the scenes' default, spectral-pressure)")
    p.add_argument("--resolution", type=int,
                   help="the scheme's resolution (the degree of spectral-pressure, the cells of "
                        "finite-volume); default: the scheme's, or 8 with --quick")
    p.add_argument(
        "--rtol", type=float, help="relative tolerance (default: the scheme's, or 1e-6 with --quick)"
    )
    p.add_argument(
        "--max-wall",
        type=float,
        default=900.0,
        metavar="SECONDS",
        help="give up on a case after this long (default 900)",
    )
    p.add_argument(
        "--work",
        metavar="DIR",
        help="where the sweeps keep their records (default: OUTPUT/sweeps); reruns resume",
    )
    p.add_argument("--lab", metavar="CSV", help="fig3 only: overlay laboratory points from CSV "
                   "(SI rows of one channel also draw t_0.7 in seconds)")
    p.add_argument("-j", "--jobs", type=int, help="local worker processes (default: all CPUs)")
    p.add_argument("--batch", type=int, default=DEFAULT_BATCH, metavar="N",
                   help=f"cases a worker (or a Dask task) runs together (default {DEFAULT_BATCH}; 1: one at a time)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run the cases on a Dask cluster")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def _check(args: argparse.Namespace) -> str | None:
    """What is wrong with the options, in one line, or ``None``."""
    if args.rtol is not None and not 0.0 < args.rtol < 1.0:
        return f"--rtol must lie in 0 < rtol < 1 (got {args.rtol})"
    if args.jobs is not None and (problem := JOBS.refusal(args.jobs, "--jobs")) is not None:
        return problem
    if (problem := BATCH.refusal(args.batch, "--batch")) is not None:
        return problem
    if args.max_wall <= 0.0:
        return f"--max-wall must be > 0 (got {args.max_wall})"
    if args.lab is not None and args.name != "fig3":
        return f"--lab overlays laboratory points on fig3 only (not {args.name})"
    return None


def _check_resolution(resolution: int | None, scheme: type[Discretiser]) -> str | None:
    """Why ``--resolution`` does not suit the scheme the figure runs on, or ``None``."""
    if resolution is None:
        return None
    bounds = scheme.resolution_range()
    if bounds is None:
        return f"--resolution: {scheme.name} has no resolution to set"
    low, high = bounds
    if resolution < low or (high is not None and resolution > high):
        name = scheme.settings.resolution
        return (f"--resolution must lie in {low}..{high if high is not None else 'any'} for {scheme.name} "
                f"(its {name}; got {resolution})")
    return None


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    problem = _check(args)
    if problem:
        print(f"bendoframe: {problem}", file=sys.stderr)
        return 2
    with needs("bendoframe figure", "figures"):  # pandas, matplotlib: only for this command
        from bendoframe.studies.figures import FIGURES, Settings, scheme_of
        from bendoframe.studies.figures.common import EveryCaseFailed, failed_cases

    settings = Settings(
        quick=args.quick,
        resolution=args.resolution,
        rtol=args.rtol,
        discretiser=args.discretiser,
        jobs=args.jobs,
        batch=args.batch,
        scheduler=args.scheduler,
        progress=not args.no_progress,
        max_wall_s=args.max_wall,
        work_dir=args.work,
        plugin_modules=tuple(args.plugin),
    )
    problem = _check_resolution(args.resolution, scheme_of(args.name, settings))
    if problem:
        print(f"bendoframe: {problem}", file=sys.stderr)
        return 2
    options = {"lab": args.lab} if args.lab else {}
    reads = [args.lab] if args.lab else []
    check_output_files(args.output, [f"{args.name}.{suffix}" for suffix in ("png", "csv", "json")], "-o", reads)
    check_output_files(Path(args.work or Path(args.output) / "sweeps") / args.name, ["results.parquet"], "--work", reads)
    try:
        made = FIGURES[args.name](args.output, settings, **options)
    except ValueError as exc:  # a laboratory CSV that does not parse
        print(f"bendoframe: {exc}", file=sys.stderr)
        return 2
    except EveryCaseFailed as exc:
        print(f"bendoframe: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        work = args.work or Path(args.output) / "sweeps"
        return interrupts.report(f"the finished cases are kept in {work}; the same command resumes")
    failed = failed_cases(made.table)
    print(f"{made.name}: {len(made.table)} cases in {made.wall_s:.1f} s -> {made.png}, {made.data}"
          + (f" ({failed} of them failed: see the status and message columns)" if failed else ""))
    return 0
