"""Reading one sweep part (``parts/<case>.json``) strictly: its fields declared with their types.

A part is the record of one finished case (:mod:`.record`), written atomically by the sweep;
a resume reads every part to skip the finished cases. :func:`read_part` refuses, with a
:class:`PartError` naming the file and the field, a part that is not a regular file or is
larger than :data:`MAX_PART_BYTES`, is not UTF-8 JSON, names a key twice, is not a table,
belongs to another case, or holds a field of the wrong type: a string where a number
belongs (``t_final``, ``t_0.7``), a float or a boolean where an integer belongs
(``case_index``, ``steps``), a number where text belongs (``status``, ``message``). The
store sets such a part aside and its case runs again (:mod:`.store`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bendoframe.results import strict_json
from bendoframe.results.bounded_read import InputFileError, decode_text, read_bytes
from bendoframe.studies.sweep.record import FLOAT_FIELDS

#: A part larger than this is refused: a record is ~1 KB, its message at most a few lines and
#: its swept values (tables as JSON text) at most a scene's size.
MAX_PART_BYTES = 1 << 20
#: Fields every part has, with the types they hold.
TEXT = ("case_id", "status", "message", "error")
INTEGER = ("case_index",)
#: Fields a part may hold, with their types (``None`` allowed).
OPTIONAL_INTEGER = ("steps",)
OPTIONAL_TEXT = ("bendoframe_version", "python", "numpy", "scipy", "plugins", "host", "finished")


class PartError(InputFileError):
    """A sweep part that is not the record of its case (one line naming the file and field)."""


def _kind(value: Any) -> str:
    return "null" if value is None else type(value).__name__


def _check_fields(record: dict[str, Any], name: str) -> None:
    def wrong(key: str, expected: str) -> PartError:
        return PartError(f"{name}: {key} holds {_kind(record[key])} {str(record[key])[:40]!r}, not {expected}")

    for key in (*TEXT, *INTEGER):
        if key not in record:
            raise PartError(f"{name}: no field {key!r} (a part holds {', '.join((*TEXT, *INTEGER))})")
    for key in TEXT:
        if not isinstance(record[key], str):
            raise wrong(key, "text")
    for key in (*INTEGER, *OPTIONAL_INTEGER):
        value = record.get(key)
        if (key in INTEGER or value is not None) and (isinstance(value, bool) or not isinstance(value, int)):
            raise wrong(key, "an integer")
    for key, value in record.items():
        number = key in FLOAT_FIELDS or key.startswith("t_")
        if number and value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise wrong(key, "a number or null")
        if key in OPTIONAL_TEXT and value is not None and not isinstance(value, str):
            raise wrong(key, "text or null")


def read_part(path: str | Path, case_id: str, max_bytes: int = MAX_PART_BYTES) -> dict[str, Any]:
    """The record in the part at ``path`` of the case ``case_id``, every field checked, or
    :class:`PartError` (``FileNotFoundError`` when there is no part: the case has not run)."""
    path = Path(path)
    name = path.name
    if not path.exists() and not path.is_symlink():
        raise FileNotFoundError(path)
    text = decode_text(read_bytes(path, "sweep part", max_bytes, PartError), name, "sweep part", PartError)
    try:
        record = strict_json.loads(text)
    except ValueError as exc:  # not JSON (empty, truncated), or a key named twice
        raise PartError(f"{name}: not a JSON record ({' '.join(str(exc).split())[:120]})") from None
    except RecursionError:
        raise PartError(f"{name}: nested too deeply for a record") from None
    if not isinstance(record, dict):
        raise PartError(f"{name}: a JSON {type(record).__name__}, not a record (a table)")
    _check_fields(record, name)
    if record["case_id"] != case_id:
        raise PartError(f"{name}: case_id is {record['case_id'][:40]!r}, the record of another case")
    return record
