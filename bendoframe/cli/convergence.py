"""``bendoframe convergence SCENE``: refine the scheme's resolution and the tolerance, measure
error and cost.

Prints the table (settings, values, errors against a Richardson-extrapolated reference,
significant digits, wall time), the observed orders (a spectral scheme: its geometric rate)
and the omitted settings, and writes ``convergence.csv``, ``convergence.json`` and
``work_precision.png`` to ``--out``. By default it climbs the discretiser's own ladder of
resolutions and tolerances within a wall-clock budget (``--budget``, 120 s); when the
budget is spent, or on Ctrl-C, it stops, and writes the finished rows all the same. The
files are checked writable before the first run; a study where every setting gave no value
writes nothing and exits 1.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

from bendoframe.cli import interrupts
from bendoframe.extras import needs
from bendoframe.host.manager import Plugins
from bendoframe.results.atomic_file import check_output_files
from bendoframe.scenes.scene_io import load_scene
from bendoframe.studies.convergence.quantities import SPECS, parse_quantity
from bendoframe.studies.convergence.settings import parse_discretiser

#: What the study writes in ``--out``, each checked before any run.
FILES = ("convergence.csv", "convergence.json", "work_precision.png")


def _list_of(kind: Callable, check: Callable[[object], bool], allowed: str):
    """An argparse type: a comma-separated list, each item converted and range-checked."""

    def parse(text: str) -> list:
        try:
            items = [kind(item) for item in text.split(",") if item.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not a comma-separated list of {allowed}") from None
        bad = [item for item in items if not check(item)]
        if not items or bad:
            raise argparse.ArgumentTypeError(f"{bad or text!r} out of range; expected {allowed}")
        return items

    return parse


def _positive(kind: Callable):
    """An argparse type: one number > 0."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
        return value

    return parse


def _quantity(text: str) -> str:
    try:
        return parse_quantity(text).spec
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _discretisers(text: str) -> list[dict]:
    try:
        return [parse_discretiser(item) for item in text.split(",") if item.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "convergence", help="convergence and work-precision study of a scene",
        description="Run a scene over the scheme's resolutions (its degree, its cells), tolerances, "
                    "discretisers and integrators; measure each setting's error against a "
                    "Richardson-extrapolated reference.",
    )
    p.add_argument("scene", help="scene file (.toml, .json, .yaml)")
    p.add_argument("--resolutions", type=_list_of(int, lambda n: n >= 1, "integers >= 1"),
                   default=None, help="the scheme's resolutions (degrees for spectral-pressure, cells "
                                      "for finite-volume), e.g. 4,8,12 (default: the discretiser's ladder)")
    p.add_argument("--rtol", type=_list_of(float, lambda r: 0.0 < r < 1.0, "numbers in (0, 1)"),
                   default=None, help="relative tolerances, e.g. 1e-6,1e-8 (default: the discretiser's ladder)")
    p.add_argument("--quick", action="store_true",
                   help="the discretiser's short ladder at its tightest tolerance")
    p.add_argument("--atol-ratio", type=_positive(float), default=None,
                   help="atol = ratio * rtol (default: the scene's atol / rtol)")
    p.add_argument("--quantity", type=_quantity, default="t_X:0.7", help=f"{SPECS}; default t_X:0.7")
    p.add_argument("--discretisers", type=_discretisers, default=None, metavar="NAME[:K=V],...",
                   help="discretisers to compare (default: the scene's)")
    p.add_argument("--methods", type=_list_of(str, lambda m: m in ("BDF", "Radau"),
                                              "BDF or Radau"),
                   default=None, help="integrators, e.g. BDF,Radau (default: the scene's)")
    p.add_argument("--order", type=_positive(float), default=None,
                   help="extrapolate the reference with this (formal) order instead of the observed one")
    p.add_argument("--budget", type=_positive(float), default=120.0, metavar="SECONDS",
                   help="wall-clock budget of the whole study (default 120): once spent, the study "
                        "stops and writes the rows it has")
    p.add_argument("--run-budget", type=_positive(float), default=None, metavar="SECONDS",
                   help="stop one run after this wall time, record it as a timeout and skip harder settings")
    p.add_argument("--repeat", type=_positive(int), default=1, help="runs per setting; the fastest is kept")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field, e.g. --set drop.volume=0.1 (repeatable)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output directory (default: convergence-SCENE in the current directory)")
    p.add_argument("--cost", choices=["wall_s", "cpu_s", "total_s"], default="wall_s",
                   help="the diagram's horizontal axis: integration wall time (default), CPU time, "
                        "or wall time with set-up")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the JSON document instead of the table")
    p.set_defaults(func=main)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    with needs("bendoframe convergence", "convergence"):  # tqdm, matplotlib: only for this command
        from bendoframe.studies.convergence import study, work_precision
    scene = load_scene(args.scene, args.overrides, plugins)
    out = check_output_files(args.out or f"convergence-{Path(args.scene).stem}", FILES, "--out", reads=(args.scene,))
    try:
        table = study(
            scene, resolutions=args.resolutions, rtols=args.rtol, quick=args.quick, quantity=args.quantity,
            discretisers=args.discretisers, methods=args.methods, atol_ratio=args.atol_ratio,
            order=args.order, budget_s=args.run_budget, study_budget_s=args.budget, repeat=args.repeat,
            plugins=plugins, progress=not args.no_progress,
        )
    except ValueError as exc:  # a scheme with nothing to refine, or one given its resolution
        print(f"bendoframe: {exc}", file=sys.stderr)
        return 2
    if table.rows and len(table.omissions) == len(table.rows):
        print(table.format())
        print(f"bendoframe: every one of the {len(table.rows)} settings gave no value (see omitted above); "
              "nothing was written", file=sys.stderr)
        return interrupts.exit_status() if "Ctrl-C" in (table.stopped or "") else 1
    files = [table.to_csv(out / FILES[0]), table.to_json(out / FILES[1])]
    png = out / FILES[2]
    work_precision(table, png, cost=args.cost)
    files.append(png)
    if args.json:
        print(json.dumps(table.to_dict(), allow_nan=False))
    else:
        print(table.format())
        print("\n".join(f"wrote {f}" for f in files))
    if table.stopped:
        print(f"stopped early: {table.stopped}", file=sys.stderr)
        if "Ctrl-C" in table.stopped:
            return interrupts.exit_status()  # 130 after Ctrl-C, 143 after SIGTERM
    return 0 if table.reference.limit is not None else 1
