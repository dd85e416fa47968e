"""The ``bendoframe`` command line. Bad input exits with status 2 and a message, never a traceback."""

from __future__ import annotations

import argparse
import sys

from pydantic import ValidationError

from . import __version__
from .commands import MODULES
from .plugin_manager import load_plugins
from .registry import DuplicatePluginError
from .scene_io import SceneError, format_errors


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="bendoframe", description="Simulate bendotaxis (Bradley et al., PRL 2019).")
    p.add_argument("--version", action="version", version=f"bendoframe {__version__}")
    p.add_argument("-p", "--plugin", action="append", default=[], metavar="MODULE",
                   help="also load this plugin module (dotted name or .py file); repeatable")
    sub = p.add_subparsers(dest="command", required=True)
    for module in MODULES:
        module.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        plugins = load_plugins(tuple(args.plugin))
        return args.func(args, plugins)
    except SceneError as exc:
        print(f"bendoframe: invalid scene:\n{exc}", file=sys.stderr)
    except ValidationError as exc:
        print(f"bendoframe: invalid input:\n{format_errors(exc)}", file=sys.stderr)
    except (DuplicatePluginError, ImportError, FileNotFoundError) as exc:
        print(f"bendoframe: {exc}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
