"""``bendoframe sweep SWEEP``: run a scene over the axes of a sweep file, resumably.

The record directory is checked writable before any case runs. A sweep whose every case
failed exits 1; one with some failed exits 0 and says how many.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bendoframe.cli import interrupts
from bendoframe.extras import needs
from bendoframe.host.manager import Plugins
from bendoframe.results.arguments import BATCH, JOBS
from bendoframe.results.atomic_file import check_output_files
from bendoframe.scenes.scene_io import one_line
from bendoframe.solver.settings import DEFAULT_BATCH

#: The consolidated table a sweep writes in its record directory.
TABLE = "results.parquet"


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
        "--batch",
        type=int,
        default=DEFAULT_BATCH,
        metavar="N",
        help=f"cases a worker (or a Dask task) runs together (default {DEFAULT_BATCH}; 1: one at a time)",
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


def _failed(table: Path) -> tuple[int, int]:
    """(cases that failed, cases) in a sweep's consolidated table, those run before included."""
    from bendoframe.studies.sweep import load_results
    from bendoframe.studies.sweep.record import ERROR, LOST

    statuses = load_results(table)["status"] if table.is_file() else []
    return sum(status in ("failed", ERROR, LOST) for status in statuses), len(statuses)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    with needs("bendoframe sweep", "sweep"):  # pandas, pyarrow, tqdm: only for this command
        from bendoframe.studies.sweep import SweepError, load_sweep, run_sweep
        from bendoframe.studies.sweep.record import ERROR

    if args.jobs is not None and (problem := JOBS.refusal(args.jobs, "--jobs")) is not None:
        print(f"bendoframe: {problem}", file=sys.stderr)
        return 2
    if (problem := BATCH.refusal(args.batch, "--batch")) is not None:
        print(f"bendoframe: {problem}", file=sys.stderr)
        return 2
    spec = None
    try:
        spec = load_sweep(args.sweep, args.output)
        spec = spec.model_copy(update={"set": [*spec.set, *args.overrides]})
        check_output_files(spec.output, [TABLE], "-o" if args.output else "sweep.output", reads=(args.sweep,))
        outcome = run_sweep(
            spec,
            jobs=args.jobs,
            scheduler=args.scheduler,
            plugin_modules=tuple(args.plugin),
            retry_failed=args.retry_failed,
            progress=not args.no_progress,
            batch=args.batch,
        )
    except SweepError as exc:
        print(f"bendoframe: invalid sweep: {one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        if spec is None:
            return interrupts.report("nothing was computed")
        return interrupts.report(
            f"the finished cases are in {spec.output} (results.parquet), and the same command resumes"
        )
    print(outcome)
    failed, cases = _failed(outcome.table)
    if cases and failed == cases:
        print(f"bendoframe: every one of the {cases} cases failed (see the message column of {outcome.table})",
              file=sys.stderr)
        return 1
    if failed:
        print(f"bendoframe: {failed} of {cases} cases failed (see the message column of {outcome.table})",
              file=sys.stderr)
    errors = outcome.statuses.get(ERROR, 0)
    if outcome.lost or errors:
        print(f"bendoframe: {outcome.lost} cases lost their worker and {errors} raised an internal "
              "error (see the message column); they are not kept as results: the same command "
              "runs them again", file=sys.stderr)
        return 1
    return 0
