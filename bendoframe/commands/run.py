"""``bendoframe run SCENE``: run one scene, print a summary, write the result."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..plugin_manager import Plugins
from ..progress import FrontProgress
from ..runner import run_scene
from ..scene_io import load_scene


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="run a scene file and write its result")
    p.add_argument("scene", help="scene file (.toml, .json, .yaml)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field, e.g. --set drop.volume=0.1 (repeatable)")
    p.add_argument("-o", "--output", help="result file (default: run.output, else SCENE.npz here)")
    p.add_argument("--no-save", action="store_true", help="do not write a result file")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.set_defaults(func=main)


def _text(summary: dict, saved: Path | None) -> str:
    def num(v, fmt=".6g"):
        return "undefined" if v is None else format(v, fmt)

    lines = [
        f"status        {summary['status']}" + (f"  ({summary['message']})" if summary["message"] else ""),
        f"t             {num(summary['t'])}" + (f"  ({num(summary['t_s'])} s)" if "t_s" in summary else ""),
        f"t_0.7         {num(summary['t_07'])}" + (f"  ({num(summary['t_07_s'])} s)" if "t_07_s" in summary else ""),
        f"x_-, x_+      {num(summary['x_minus'])}, {num(summary['x_plus'])}",
        f"volume drift  {num(summary['volume_drift'], '.2e')}",
        f"min gap       {num(summary['min_gap'])} at x = {num(summary['min_gap_x'])}",
        f"wall time     {num(summary['wall_s'], '.3f')} s ({summary['steps']} steps)",
    ]
    if "bendability" in summary:
        lines.insert(1, f"nu, V_hat     {num(summary['bendability'])}, {num(summary['relative_volume'])}")
        lines.insert(2, f"tau_c         {num(summary['capillary_time_s'])} s")
    if saved is not None:
        lines.append(f"result        {saved}")
    return "\n".join(lines)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    scene = load_scene(args.scene, args.overrides, plugins)
    # a bar on a terminal for runs over a second; none with --json or into a pipe
    progress = None if args.json else FrontProgress(scene.drop.x_plus, scene.run.t_end)
    try:
        result = run_scene(scene, plugins, on_front=progress)
    finally:
        if progress is not None:
            progress.close()
    saved = None
    if not args.no_save:
        saved = result.save(args.output or scene.run.output or Path(args.scene).with_suffix(".npz").name)
    summary = result.summary()
    if args.json:
        print(json.dumps({**summary, "result": str(saved) if saved else None}))
    else:
        print(_text(summary, saved))
    return 0 if result.status.value != "failed" else 1
