"""``bendoframe run SCENE``: run one scene, print a summary, write the result.

The output path is checked before the run starts
(:func:`~bendoframe.results.atomic_file.check_result_output`: writable, not the scene, ``.npz``).
A scene's ``run.output`` is relative to the scene file's directory and must stay inside
it (a scene from elsewhere cannot write over your files); ``-o`` may name any path. If
saving still fails after the run (a full disk), the result is written to a fallback
file and the message says where. Ctrl-C or SIGTERM during the run keeps the path so far:
it is saved with status ``interrupted`` and the exit status is 130 (143).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from bendoframe.cli import interrupts
from bendoframe.cli.progress import FrontProgress
from bendoframe.host.manager import Plugins
from bendoframe.interfaces.status import Status
from bendoframe.results.atomic_file import OutputPathError, check_result_output
from bendoframe.results.result import Result
from bendoframe.scenes.input_limits import shorten
from bendoframe.scenes.runner import run_scene
from bendoframe.scenes.scene_io import load_scene
from bendoframe.solver.observers import Progress


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="run a scene file and write its result")
    p.add_argument("scene", help="scene file (.toml, .json, .yaml)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field, e.g. --set drop.volume=0.1 (repeatable)")
    p.add_argument("-o", "--output", help="result file (default: run.output, else SCENE.npz here)")
    p.add_argument("--no-save", action="store_true", help="do not write a result file")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.set_defaults(func=main)


def _num(v, fmt=".6g") -> str:
    return "undefined" if v is None else format(v, fmt)


def _estimated(value, error) -> str:
    """``value +- error``, the error where the run estimated one."""
    return _num(value) + ("" if value is None or error is None else f" +- {error:.1g}")


def _resolution(used: dict | None) -> list[str]:
    if not used:
        return []
    changes = f"{used['changes']} change" + ("s" if used["changes"] != 1 else "")
    span = str(used["first"]) if used["smallest"] == used["largest"] else \
        f"{used['smallest']} to {used['largest']} ({changes}, last {used['last']})"
    return [f"{used['name'] or 'resolution':<13} {span}"]


def _train(summary: dict) -> list[str]:
    """A train's drops on the strip at the end and its merges and departures, a line each."""
    num = _num
    lines = [f"{'drop ' + str(d['index']):<13} x_-, x_+ {num(d['x_minus'])}, {num(d['x_plus'])}; "
             f"volume {num(d['volume'])}" for d in summary["drops"]]
    tau = summary.get("capillary_time_s")  # a laboratory run's times in seconds too
    for event in summary["events"]:
        drops = event["drops"]
        when = f"t = {num(event['t'])}" + ("" if tau is None else f" ({num(event['t'] * tau)} s)")
        if event["kind"] == "merged":
            lines.append(f"{'merged':<13} {when}: drops {drops[0]} and {drops[1]}, as drop {drops[0]}")
        else:
            lines.append(f"{'left':<13} {when}: drop {drops[0]} by x = {event['end']}; "
                         f"its t_0.7 {num(event['t_07'])}")
    return lines


def _gaps(summary: dict, opens: bool) -> list[str]:
    """The smallest gap, where and when (a start-up transient shows as a tiny t); for strips
    that open (nu < 0, where the smallest gap is the undeformed one) the widest too."""
    num = _num

    def when(t: float) -> str:
        seconds = None if t is None or "capillary_time_s" not in summary else t * summary["capillary_time_s"]
        return f"t = {num(t)}" + ("" if seconds is None else f" ({num(seconds)} s)")

    smallest = _estimated(summary["min_gap"], summary["min_gap_error"])
    lines = [f"min gap       {smallest} at x = {num(summary['min_gap_x'])}, {when(summary['min_gap_t'])}"]
    if opens and summary.get("max_gap") is not None:
        lines.append(f"max gap       {num(summary['max_gap'])} at x = {num(summary['max_gap_x'])}, "
                     f"{when(summary['max_gap_t'])}  (of the kept profiles: nu < 0 opens the strips)")
    return lines


def _text(summary: dict, saved: Path | None, train: bool = False, opens: bool = False) -> str:
    """The summary as aligned lines; a train's (``train``) with its drops and events; for
    strips that open (``opens``: nu < 0) with the widest gap."""
    num = _num
    lines = [
        f"status        {summary['status']}  ({summary['message'] or Status(summary['status']).words()})",
        f"t             {num(summary['t'])}" + (f"  ({num(summary['t_s'])} s)" if "t_s" in summary else ""),
        f"t_0.7         {_estimated(summary['t_07'], summary['t_07_error'])}"
        + (f"  ({num(summary['t_07_s'])} s)" if "t_07_s" in summary else ""),
        f"x_-, x_+      {num(summary['x_minus'])}, {num(summary['x_plus'])}",
        *(_train(summary) if train else []),
        f"volume drift  {num(summary['volume_drift'], '.2e')}",
        *_gaps(summary, opens),
        *_resolution(summary.get("resolution")),
        f"wall time     {num(summary['wall_s'], '.3f')} s ({summary['steps']} steps)",
        *(f"warning       {w}" for w in summary.get("warnings", [])),
    ]
    if "bendability" in summary:
        lines.insert(1, f"nu, V_hat     {num(summary['bendability'])}, {num(summary['relative_volume'])}")
        lines.insert(2, f"tau_c         {num(summary['capillary_time_s'])} s")
    for name, value in summary.get("observers", {}).items():
        lines.append(f"{name:<13} {shorten(json.dumps(value), 120)}")
    if saved is not None:
        lines.append(f"result        {saved}")
    return "\n".join(lines)


def output_path(args: argparse.Namespace, scene_output: str | None) -> Path | None:
    """Where the result goes (checked writable), or ``None`` with ``--no-save``."""
    if args.no_save:
        return None
    reads = (args.scene,)  # the result must not overwrite the scene
    if args.output is not None:
        return check_result_output(args.output, "-o", reads)
    if scene_output is None:
        return check_result_output(Path(args.scene).with_suffix(".npz").name, "the result", reads)
    home = Path(args.scene).resolve().parent
    target = (home / scene_output).resolve()
    if not target.is_relative_to(home):
        raise OutputPathError(
            f"run.output {scene_output[:80]!r} leaves the scene's directory {home}; "
            "name a file inside it, or give -o on the command line")
    return check_result_output(target, "run.output", reads)


def save(result: Result, target: Path) -> tuple[Path | None, str]:
    """Save ``result`` at ``target``, else at a fallback file; the path and what went wrong."""
    try:
        return result.save(target), ""
    except OSError as exc:
        problem = f"cannot write {target}: {exc.strerror or exc}"
    stamp = f"{target.stem[:60]}.unsaved-{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}.npz"
    for directory in (Path.cwd(), Path(tempfile.gettempdir()), Path.home()):
        try:
            return result.save(directory / stamp), problem
        except OSError:
            continue
    return None, problem


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    scene = load_scene(args.scene, args.overrides, plugins)
    target = output_path(args, scene.run.output)
    # a bar on a terminal for runs over a second; none with --json or into a pipe
    progress = None if args.json else FrontProgress(scene.x_minus0, scene.x_plus0, scene.run.t_end)
    try:
        result = run_scene(scene, watchers=[Progress(progress)] if progress is not None else [])
    finally:
        if progress is not None:
            progress.close()
    saved, problem = save(result, target) if target is not None else (None, "")
    summary = result.summary()
    if args.json:
        print(json.dumps({**summary, "result": str(saved) if saved else None}))
    else:
        print(_text(summary, saved, train=len(scene.drops) > 1, opens=scene.bendability < 0))
    if result.status == Status.INTERRUPTED:
        kept = f"the path to t = {summary['t']:.6g} is saved in {saved}" if saved else "nothing was saved"
        return interrupts.report(f"{kept} (status interrupted)" + (f"; {problem}" if problem else ""))
    if problem:
        where = f"the result was saved to {saved} instead" if saved else "the result could not be saved anywhere"
        print(f"bendoframe: {problem}; {where}", file=sys.stderr)
        return 1
    return 0 if result.status != Status.FAILED else 1
