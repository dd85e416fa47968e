"""``bendoframe plot RESULT``: one figure of a run (paths, speed, channel snapshots).

The output is checked before a scene is run (:func:`~bendoframe.results.atomic_file.check_output`:
writable, not RESULT itself). Ctrl-C or SIGTERM while a scene runs draws nothing and exits
130 (143); the figure is written whole or not at all.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bendoframe.cli import interrupts
from bendoframe.cli.result_source import (
    SCENE_SUFFIXES,
    add_source,
    add_walls,
    load_or_run,
    without_profiles,
)
from bendoframe.extras import needs
from bendoframe.host.manager import Plugins
from bendoframe.interfaces.status import Status
from bendoframe.results.arguments import SNAPSHOTS
from bendoframe.results.atomic_file import check_output


def register(subparsers) -> None:
    p = subparsers.add_parser("plot", help="draw a run: meniscus paths, drop speed, channel snapshots")
    add_source(p)
    p.add_argument("-o", "--output", help="image file, .png, .svg or .pdf (default: RESULT.png)")
    p.add_argument("--snapshots", type=int, default=4, help="channel snapshots evenly spaced in time (default 4)")
    add_walls(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    with needs("bendoframe plot", "plots"):  # matplotlib loads only for this command
        from bendoframe.results.plots.run_figure import FORMATS, draw
    out = Path(args.output or Path(args.result).with_suffix(".png").name)
    if out.suffix.lower() not in FORMATS:
        print(f"bendoframe: --output: a plot is {', '.join(FORMATS)} (got {out.name!r})", file=sys.stderr)
        return 2
    if (problem := SNAPSHOTS.refusal(args.snapshots, "--snapshots")) is not None:
        print(f"bendoframe: {problem}", file=sys.stderr)
        return 2
    check_output(out, "--output", reads=(args.result,))  # before a scene is run, not after
    result = load_or_run(args, plugins)
    ran = Path(args.result).suffix.lower() in SCENE_SUFFIXES
    if ran and result.status == Status.INTERRUPTED:  # a scene run cut short: no figure of half a run
        return interrupts.report(f"the run stopped at t = {result.t[-1]:.6g}; nothing was drawn")
    if without_profiles(result, "draw"):
        return 2
    try:
        draw(result, out, snapshots=args.snapshots, walls=args.walls)
    except OSError as exc:
        print(f"bendoframe: cannot write {out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(out)
    return 0
