"""JSON read with duplicate keys refused (Python's ``json`` keeps the last one silently).

``{"drop": {"volume": 0.1, "volume": 0.3}}`` is a scene that says two things; the reader
refuses it naming the key and the table holding it (``duplicate key 'volume' in
[drop]``) instead of running with 0.3. Used for JSON scenes, the metadata of result files
and sweep parts.
"""

from __future__ import annotations

import json
from typing import Any


class DuplicateKeyError(ValueError):
    """A JSON object names a key twice: the message names the key and its table."""


class _Repeated(dict):
    """An object read from JSON that named ``repeated`` more than once."""

    repeated: str = ""


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) == len(pairs):
        return out
    seen: set[str] = set()
    marked = _Repeated(out)
    marked.repeated = next(k for k, _ in pairs if k in seen or seen.add(k))
    return marked


def table_name(path: list[str]) -> str:
    """A table's dotted path as a TOML header: ``[drop]``, ``[drops.1]``; the top level as ``the top level``."""
    return f"[{'.'.join(path)}]" if path else "the top level"


def _find(value: Any, path: list[str]) -> str | None:
    """The first repeated key under ``value`` (which is at ``path``), said with its table."""
    stack = [(value, path)]
    while stack:
        item, where = stack.pop()
        if isinstance(item, _Repeated):
            return f"duplicate key {item.repeated!r} in {table_name(where)}"
        if isinstance(item, dict):
            stack.extend((v, [*where, str(k)]) for k, v in reversed(list(item.items())))
        elif isinstance(item, list):
            stack.extend((v, [*where, str(i)]) for i, v in reversed(list(enumerate(item))))
    return None


def loads(text: str | bytes) -> Any:
    """The value of a JSON text; :class:`DuplicateKeyError` for a key named twice in an
    object, ``json.JSONDecodeError`` (a ``ValueError``) for text that is not JSON."""
    value = json.loads(text, object_pairs_hook=_pairs)
    problem = _find(value, [])
    if problem is not None:
        raise DuplicateKeyError(problem)
    return value
