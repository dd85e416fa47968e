"""The record store of a sweep: one JSON part per finished case, and a consolidated table.

Layout of the output directory::

    sweep.json          what was asked (the spec and the case list)
    parts/<case>.json   one record per finished case
    parts/invalid/      parts that did not parse or lacked fields, kept aside (their cases rerun)
    results.parquet     every finished case of the current spec, in case order
    .lock               held while a sweep writes the directory (:mod:`.lock`)

Every file is written to a temporary file in the same directory, flushed to disk and
renamed over its target (``os.replace`` is atomic on POSIX and Windows), so a reader -
or a rerun after an interrupt - sees either the old file or the new one, never half of
one. A valid part exists exactly when its case finished; a rerun skips those cases. A part
that is empty, truncated, not a record of its case (``{}``), holds a field of the wrong type
(a string where a number belongs) or is unreadable (:mod:`.part_file`) is moved to
``parts/invalid/CASE.TIME.PID.json`` with the reason beside it (``CASE.TIME.PID.why``), and
its case counts as unfinished, so a resume computes it again; the sweep's summary line says
how many parts were set aside, and why the first one was. A record whose status is ``error``
(a bug, not a result) is stored, so the table shows it, but is not counted as finished.

The table is Apache Parquet, written with **pyarrow**: columnar, typed, compressed, and
read directly by ``pandas.read_parquet`` (and from there ``DataFrame.to_xarray``).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from bendoframe.extras import needs
from bendoframe.results import strict_json
from bendoframe.results.atomic_file import write_bytes_atomic
from bendoframe.results.bounded_read import read_bytes
from bendoframe.studies.sweep.cases import Case
from bendoframe.studies.sweep.part_file import PartError, read_part
from bendoframe.studies.sweep.record import ERROR, FLOAT_FIELDS

with needs("bendoframe.studies.sweep", "sweep"):
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

FORMAT = "bendoframe-sweep/1"
#: ``sweep.json`` larger than this is not one this code wrote: it lists at most 100 000
#: cases of a few hundred bytes each.
MAX_MANIFEST_BYTES = 256 << 20


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that no reader ever sees a partial file."""
    write_bytes_atomic(path, data)


def _column(name: str, values: list[Any]) -> pa.Array:
    """A typed column: floats for the known numeric fields, inferred otherwise.

    A swept column mixing types (say numbers and strings) is stored as JSON text.
    """
    if name in FLOAT_FIELDS or name.startswith("t_"):
        return pa.array(values, type=pa.float64())
    try:
        return pa.array(values)
    except (pa.ArrowInvalid, pa.ArrowTypeError):
        return pa.array([None if v is None else json.dumps(v) for v in values], type=pa.string())


def to_table(records: list[dict[str, Any]], metadata: dict[str, Any] | None = None) -> pa.Table:
    """Records (dicts with the same keys) as a pyarrow table, with JSON ``metadata``."""
    names = list(records[0]) if records else ["case_id"]
    columns = [_column(n, [r.get(n) for r in records]) for n in names]
    meta = {b"bendoframe": json.dumps({"format": FORMAT, **(metadata or {})}).encode()}
    return pa.Table.from_arrays(columns, names=names).replace_schema_metadata(meta)


class SweepStore:
    """The output directory of one sweep."""

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)
        self.parts = self.directory / "parts"
        self.table_path = self.directory / "results.parquet"
        self.manifest_path = self.directory / "sweep.json"
        #: Why each part set aside by this store was (one line each, naming the file and field).
        self.set_aside_reasons: list[str] = []

    def part_path(self, case_id: str) -> Path:
        return self.parts / f"{case_id}.json"

    def write_manifest(self, spec: dict[str, Any], cases: list[Case]) -> None:
        """Record what the sweep asks for (rewritten on every run)."""
        doc = {
            "format": FORMAT,
            "spec": spec,
            "cases": [{"index": c.index, "case_id": c.case_id, "values": c.values} for c in cases],
        }
        atomic_write_bytes(self.manifest_path, json.dumps(doc, indent=1, default=str).encode())

    def write(self, record: dict[str, Any]) -> None:
        """Store one finished case durably."""
        atomic_write_bytes(self.part_path(record["case_id"]), json.dumps(record).encode())

    def read(self, case_id: str) -> dict[str, Any] | None:
        """The record of a finished case, or ``None`` (an invalid part is moved aside)."""
        path = self.part_path(case_id)
        try:
            return read_part(path, case_id)
        except FileNotFoundError:
            return None
        except PartError as exc:
            if path.exists() or path.is_symlink():
                self.set_aside(path, str(exc))
            return None

    def set_aside(self, path: Path, reason: str = "") -> Path:
        """Move an invalid part to ``parts/invalid/`` (kept for inspection, out of the way),
        with ``reason`` in a ``.why`` file beside it."""
        aside = self.parts / "invalid" / f"{path.stem}.{time.strftime('%Y%m%dT%H%M%S')}.{os.getpid()}.json"
        aside.parent.mkdir(parents=True, exist_ok=True)
        os.replace(path, aside)
        if reason:
            atomic_write_bytes(aside.with_suffix(".why"), f"{reason}\n".encode())
        self.set_aside_reasons.append(f"{reason or path.name} (now {aside.relative_to(self.directory)})")
        return aside

    def identity(self) -> dict[str, Any] | None:
        """What makes the stored sweep the same sweep: its axis names and how they combine."""
        if not self.manifest_path.exists():
            return None
        try:
            doc = strict_json.loads(read_bytes(self.manifest_path, "sweep manifest", MAX_MANIFEST_BYTES))
            spec = doc["spec"]
            return {"axes": sorted(spec["axes"]), "combine": spec["combine"]}
        # a manifest this code did not write (InputFileError: not a regular file, too large)
        except (ValueError, KeyError, TypeError, RecursionError):
            return None

    def finished(self, cases: Iterable[Case], *, retry_failed: bool = False) -> set[str]:
        """The ids of the cases that need not run again."""
        done = set()
        for case in cases:
            record = self.read(case.case_id)
            if record is None or record["status"] == ERROR:
                continue
            if not (retry_failed and record["status"] == "failed"):
                done.add(case.case_id)
        return done

    def consolidate(self, cases: list[Case], metadata: dict[str, Any] | None = None) -> Path:
        """Write ``results.parquet`` from the parts of ``cases`` (finished ones, in case order)."""
        records = []
        for case in cases:
            record = self.read(case.case_id)
            if record is not None:
                record["case_index"] = (
                    case.index
                )  # its place in the current spec, which may have grown
                records.append(record)
        table = to_table(records, metadata)
        sink = pa.BufferOutputStream()
        pq.write_table(table, sink)
        atomic_write_bytes(self.table_path, sink.getvalue().to_pybytes())
        return self.table_path


def load_results(directory: str | Path):
    """The consolidated table of a sweep directory (or a ``.parquet`` path) as a pandas DataFrame."""
    path = Path(directory)
    if path.is_dir():
        path = SweepStore(path).table_path
    return pd.read_parquet(path)
