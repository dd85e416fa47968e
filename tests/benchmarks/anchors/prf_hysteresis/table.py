"""The anchor scripts' output: a CSV whose first line is the command that made it."""

from __future__ import annotations

import csv
import sys
from pathlib import Path


def write_table(path: Path, rows: list[dict], note: str = "") -> None:
    """``rows`` as CSV under a ``# python <argv>`` line (and ``note``, if any)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        fh.write(f"# python {' '.join(sys.argv)}{'  (' + note + ')' if note else ''}\n")
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
