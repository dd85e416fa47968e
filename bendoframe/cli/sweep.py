"""``bendoframe sweep SWEEP``: run a scene over the axes of a sweep file, resumably."""

from __future__ import annotations

import argparse
import sys

from bendoframe.host.manager import Plugins


def register(subparsers) -> None:
    p = subparsers.add_parser("sweep", help="run a parameter sweep (resumes where it stopped)")
    p.add_argument("sweep", help="sweep file (.toml, .json, .yaml): [sweep], [axes], base scene")
    p.add_argument(
        "-o", "--output", help="record directory (default: sweep.output, else SWEEP's stem)"
    )
    p.add_argument(
        "-j",
        "--jobs",
        type=int,
        default=None,
        help="local worker processes (default: all CPUs; 1 runs in this process)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on a Dask cluster, e.g. tcp://10.0.0.1:8786 (needs the sweep extra)",
    )
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a field of the base scene, after sweep.set (repeatable)",
    )
    p.add_argument(
        "--retry-failed", action="store_true", help="run again the cases recorded as failed"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    from bendoframe.studies.sweep import (  # pandas, pyarrow: only for this command
        SweepError,
        load_sweep,
        run_sweep,
    )

    if args.jobs is not None and args.jobs < 1:
        print(f"bendoframe: --jobs must be >= 1 (got {args.jobs})", file=sys.stderr)
        return 2
    try:
        spec = load_sweep(args.sweep, args.output)
    except SweepError as exc:
        print(f"bendoframe: invalid sweep:\n{exc}", file=sys.stderr)
        return 2
    spec = spec.model_copy(update={"set": [*spec.set, *args.overrides]})
    try:
        outcome = run_sweep(
            spec,
            jobs=args.jobs,
            scheduler=args.scheduler,
            plugin_modules=tuple(args.plugin),
            retry_failed=args.retry_failed,
            progress=not args.no_progress,
        )
    except SweepError as exc:
        print(f"bendoframe: invalid sweep:\n{exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            f"bendoframe: interrupted; the finished cases are in {spec.output}, "
            "and the same command resumes",
            file=sys.stderr,
        )
        return 130  # the shell's code for a SIGINT
    print(outcome)
    return 0
