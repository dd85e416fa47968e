"""What ``plot`` and ``animate`` draw: a result file, or a scene run first."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from bendoframe.cli.progress import FrontProgress
from bendoframe.host.manager import Plugins
from bendoframe.results.plots.wall_view import VIEWS
from bendoframe.results.result import Result
from bendoframe.results.result_file import ResultFileError
from bendoframe.scenes.runner import run_scene
from bendoframe.scenes.scene_io import load_scene
from bendoframe.solver.observers import Progress

__all__ = ["ResultFileError", "add_source", "add_walls", "load_or_run", "without_profiles"]

SCENE_SUFFIXES = (".toml", ".json", ".yaml", ".yml")


def add_source(p: argparse.ArgumentParser) -> None:
    """The positional RESULT (or scene) and ``--set`` for a scene."""
    p.add_argument("result", metavar="RESULT", help="a result file (.npz), or a scene (.toml, .json, .yaml) to run first")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field when RESULT is a scene (repeatable)")


def add_walls(p: argparse.ArgumentParser) -> None:
    """``--walls``: the strips as the channel's half-gap, as their deflection, or chosen by size."""
    p.add_argument("--walls", choices=VIEWS, default="auto",
                   help="draw the strips as the half-gap +-h (gap) or as the deflection w = h - h0 "
                        "(deflection); auto: the deflection where it is below 5%% of the gap (default)")


def load_or_run(args: argparse.Namespace, plugins: Plugins) -> Result:
    """The result in ``args.result``, or the result of running the scene there."""
    path = Path(args.result)
    if path.suffix.lower() in SCENE_SUFFIXES:
        scene = load_scene(path, args.overrides, plugins)
        progress = FrontProgress(scene.x_minus0, scene.x_plus0, scene.run.t_end)
        try:
            return run_scene(scene, watchers=[Progress(progress)] if progress is not None else [])
        finally:
            progress.close()
    if args.overrides:
        raise ResultFileError(f"--set applies to a scene, not to the result file {path.name}")
    return Result.load(path)  # ResultFileError (one line, exit 2) for anything but a result file


def without_profiles(result: Result, task: str) -> bool:
    """True, having said so on stderr, when ``result`` kept no wall profiles to ``task``."""
    if result.profile_t.size:
        return False
    print(f"bendoframe: this run kept no wall profiles (run.profiles = 0): nothing to {task}", file=sys.stderr)
    return True
