"""``bendoframe examples [NAME]``: the example scenes that ship with the package.

Without NAME, one line each: ``example:NAME`` (what any scene argument accepts) and what it
runs. With NAME, the scene's text, to read or to redirect into a file of one's own
(``bendoframe examples reference > mine.toml``).
"""

from __future__ import annotations

import argparse

from bendoframe.host.manager import Plugins
from bendoframe.scenes import examples
from bendoframe.scenes.scene_io import read_text, scene_file


def register(subparsers) -> None:
    p = subparsers.add_parser("examples", help="list the packaged example scenes, or print one")
    p.add_argument("name", nargs="?", help="print this example's scene (e.g. reference)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    if args.name is None:
        width = max(len(n) for n in examples.names()) + len(examples.PREFIX)
        for name in examples.names():
            print(f"{examples.PREFIX + name:<{width}}  {examples.summary(name)}")
        return 0
    name = args.name if args.name.startswith(examples.PREFIX) else examples.PREFIX + args.name
    print(read_text(scene_file(name)), end="")
    return 0
