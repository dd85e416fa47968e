"""The head and the ending every benchmark script here shares: what ran, when, at what load;
the report printed and, with ``--out``, appended to a results file."""

from __future__ import annotations

import sys
import time
from pathlib import Path


def head(script: str, argv: list[str] | None) -> list[str]:
    """The command line and the time and load average it ran at."""
    load = Path("/proc/loadavg").read_text().split()[:3]
    args = " ".join(argv if argv is not None else sys.argv[1:])
    return [f"# python tests/benchmarks/{script} {args}".rstrip(),
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {' '.join(load)} (2 cores)"]


def emit(lines: list[str], out: str | None) -> None:
    """Print the report and append it, with a blank line, to ``out`` if given."""
    text = "\n".join(lines)
    print(text)
    if out:
        with open(out, "a") as f:
            f.write(text + "\n\n")
