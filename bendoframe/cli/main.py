"""The ``bendoframe`` command line.

Bad input exits with status 2 and one line naming the file, the field or the flag, never a
traceback; so does a missing optional package (:mod:`bendoframe.extras`: the line names
the feature, the package and the extra to install), an input file that is not there, and
an output that cannot be written or would overwrite the command's own input (checked
before any run). A run that ends ``failed``, and a study whose every case failed, exit 1.
An interrupt exits with 130 (Ctrl-C) or 143 (SIGTERM) and one line saying what was kept; a
closed pipe (``bendoframe run ... | head -3``) exits quietly with 141. A write the machine
refuses (a full disk, a quota, a file-size limit) is one line and exit status 1. Anything else is a
bug, any other ``ImportError`` too: its traceback, then one line naming the plugin or
module it came from, and exit status 1.
"""

from __future__ import annotations

import argparse
import errno
import os
import stat
import sys
import traceback
from pathlib import Path

from pydantic import ValidationError

from bendoframe.cli import (
    animate,
    convergence,
    examples,
    figure,
    fit,
    interrupts,
    new_plugin,
    plot,
    plugins,
    run,
    sweep,
)
from bendoframe.cli.result_source import ResultFileError
from bendoframe.extras import OptionalDependencyError
from bendoframe.host.blame import culprit
from bendoframe.host.manager import PluginExitError, PluginImportError, Plugins, load_plugins
from bendoframe.host.provenance import package_version
from bendoframe.host.registry import DuplicatePluginError, UnknownPluginError
from bendoframe.results.atomic_file import OutputPathError
from bendoframe.scenes.input_limits import shorten
from bendoframe.scenes.scene_io import SceneError, format_errors, one_line, scene_file

#: Each module adds its parser with ``register(subparsers)``; its handler is ``set_defaults(func=...)``.
MODULES = [run, plot, animate, plugins, examples, sweep, figure, convergence, fit, new_plugin]

#: 128 + SIGPIPE, the status of a program the closed pipe would have stopped
BROKEN_PIPE = 141
#: What a full disk, a quota or a file-size limit (``ulimit -f``) says to a write: not a
#: bug and not bad input, a machine that cannot hold the output (exit 1, one line)
DISK_REFUSED = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EFBIG})


class _Parser(argparse.ArgumentParser):
    """argparse, with a usage error on one line (the usage itself is in ``--help``)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {one_line(message)} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="bendoframe", description="Simulate bendotaxis (Bradley et al., PRL 2019).")
    p.add_argument("--version", action="version", version=f"bendoframe {package_version()}")
    p.add_argument("-p", "--plugin", action="append", default=[], metavar="MODULE",
                   help="also load this plugin module (dotted name or .py file); repeatable")
    sub = p.add_subparsers(dest="command", required=True)
    for module in MODULES:
        module.register(sub)
    return p


def _report_bug(exc: BaseException, plugin_specs: list[str], plugins: Plugins | None) -> int:
    traceback.print_exception(exc, file=sys.stderr)
    print(f"bendoframe: internal error in {culprit(exc, plugins, plugin_specs)}: "
          f"{one_line(f'{type(exc).__name__}: {exc}')} (a bug: the traceback above shows where)",
          file=sys.stderr)
    return 1


def _error(message: str) -> int:
    print(f"bendoframe: {one_line(message)}", file=sys.stderr)
    return 2


def _input_file(argument: str) -> Path:
    """The file a scene, result or sweep argument names (``example:NAME`` resolved): one
    that does not exist, or a directory, is said to be so, not called an invalid scene."""
    path = scene_file(argument)
    try:
        found = path.stat()
    except FileNotFoundError:
        raise FileNotFoundError(f"{shorten(argument)}: no such file") from None
    except (OSError, ValueError):  # a NUL, a name too long, no permission: the reader says which
        return path
    if stat.S_ISDIR(found.st_mode):
        raise IsADirectoryError(f"{shorten(argument)}: a directory, not a file")
    return path


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    interrupts.install()
    plugins = None
    try:
        for name in ("scene", "result", "sweep"):  # a packaged example, example:NAME, is its file from here on
            if isinstance(getattr(args, name, None), str):
                setattr(args, name, str(_input_file(getattr(args, name))))
        plugins = load_plugins(tuple(args.plugin))
        status = args.func(args, plugins)
        sys.stdout.flush()  # a closed pipe shows here, inside the handlers below
        return status
    except SceneError as exc:
        return _error(f"invalid scene: {exc}")
    except ValidationError as exc:
        return _error(f"invalid input: {format_errors(exc)}")
    except (OutputPathError, ResultFileError, DuplicatePluginError, UnknownPluginError, PluginImportError,
            OptionalDependencyError, FileNotFoundError, IsADirectoryError) as exc:
        return _error(str(exc))
    except BrokenPipeError:
        # the reader went away (``| head``): nothing more to say, and nobody to say it to
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return BROKEN_PIPE
    except KeyboardInterrupt:
        return interrupts.report("nothing was computed or saved")
    except OSError as exc:
        if exc.errno not in DISK_REFUSED:
            return _report_bug(exc, args.plugin, plugins)
        where = f" {shorten(str(exc.filename))}" if exc.filename else " an output"
        print(f"bendoframe: cannot write{where}: {exc.strerror}; the files written before it are kept, "
              "make room and run the same command again", file=sys.stderr)
        return 1
    except SystemExit as exc:  # nothing of ours exits inside a command: a plugin did, a bug in it
        error = PluginExitError(f"sys.exit({exc.code!r}) was called during the command: a bug in the plugin "
                                "that called it (a plugin must not end the program)")
        return _report_bug(error.with_traceback(exc.__traceback__), args.plugin, plugins)
    except Exception as exc:  # noqa: BLE001 - the one place a bug is reported: traceback, plugin, exit 1
        return _report_bug(exc, args.plugin, plugins)

