"""``bendoframe animate RESULT -o run.gif``: the strips and the drop moving, titled with nu, V_hat and the clock.

The output is checked before a scene is run (writable, not RESULT itself); Ctrl-C or
SIGTERM while a scene runs draws nothing and exits 130 (143), and the animation is written
whole or not at all.
"""

from __future__ import annotations

import argparse
import math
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
from bendoframe.extras import needs, require
from bendoframe.host.manager import Plugins
from bendoframe.interfaces.status import Status
from bendoframe.results.atomic_file import check_output


def register(subparsers) -> None:
    p = subparsers.add_parser("animate", help="animate a run: both strips, the drop, a clock (GIF or MP4)")
    add_source(p)
    p.add_argument("-o", "--output", help="animation file, .gif or .mp4 (default: RESULT.gif)")
    p.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10)")
    p.add_argument("--duration", type=float, default=5.0, help="length of the animation in seconds (default 5)")
    add_walls(p)
    p.set_defaults(func=main)


def _check(args: argparse.Namespace, out: Path) -> str | None:
    if out.suffix.lower() not in (".gif", ".mp4"):
        return f"--output: an animation is .gif or .mp4 (got {out.name!r})"
    if not (math.isfinite(args.fps) and 0.1 <= args.fps <= 60.0):
        return f"--fps must lie in 0.1 <= fps <= 60 (got {args.fps:g})"
    if not (math.isfinite(args.duration) and 0.1 <= args.duration <= 600.0):
        return f"--duration must lie in 0.1 <= seconds <= 600 (got {args.duration:g})"
    if args.fps * args.duration > 5000:
        return f"--fps x --duration is {args.fps * args.duration:.0f} frames; at most 5000"
    return None


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    out = Path(args.output or Path(args.result).with_suffix(".gif").name)
    problem = _check(args, out)
    if problem:
        print(f"bendoframe: {problem}", file=sys.stderr)
        return 2
    if out.suffix.lower() == ".mp4":  # said before a scene is run, not after
        require("bendoframe animate to an MP4", "imageio_ffmpeg", extra="video", instead="or write a .gif")
    with needs("bendoframe animate", "plots"):  # matplotlib loads only for this command
        from bendoframe.results.plots.animation import animate

    check_output(out, "--output", reads=(args.result,))  # before a scene is run, not after
    result = load_or_run(args, plugins)
    ran = Path(args.result).suffix.lower() in SCENE_SUFFIXES
    if ran and result.status == Status.INTERRUPTED:  # a scene run cut short: no animation of half a run
        return interrupts.report(f"the run stopped at t = {result.t[-1]:.6g}; nothing was drawn")
    if without_profiles(result, "animate"):
        return 2
    try:
        with needs("bendoframe animate", "plots"):  # pillow writes the GIF
            animate(result, out, fps=args.fps, duration=args.duration, walls=args.walls)
    except OSError as exc:
        print(f"bendoframe: cannot write {out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(out)
    return 0
