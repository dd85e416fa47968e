"""Dotted keys into a scene mapping: the one setter behind ``--set``, the Python API's
overrides, sweep axes and fit parameters.

A key names a field through its tables, ``drop.volume``, ``numerics.discretiser.degree``;
inside a list it names an entry by its place (``physics.effects.0.rate``, ``drops.1.x_plus``)
or, for a list of plugins, by the plugin's name (``physics.effects.evaporation.rate``). A
plugin given by its name alone (``discretiser = "finite-volume"``) becomes the table
``{name = "finite-volume"}`` when one of its parameters is set; a missing table is created
(``--set numerics.discretiser.degree=12`` on a scene with no ``[numerics]``; the scene's
validation then fills the default plugin's name).
"""

from __future__ import annotations

import copy
from typing import Any

from bendoframe.scenes.input_limits import MAX_DEPTH, SceneError, shorten


def get_dotted(data: dict[str, Any], key: str) -> Any:
    """The value at ``key``; :class:`SceneError` naming the key if the scene does not hold it."""
    value: Any = data
    for part in _parts(key):
        value, _ = _child(value, part, key, create=False)
    return value


def set_dotted(data: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """Set ``key`` to (a copy of) ``value`` in ``data``, in place, and return ``data``."""
    *parents, leaf = _parts(key)
    table: Any = data
    for part in parents:
        table, _ = _child(table, part, key, create=True)
    if isinstance(table, list):
        _, index = _child(table, leaf, key, create=False)
    elif isinstance(table, dict):
        index = leaf
    else:
        raise SceneError(f"{shorten(key)}: {shorten(str(table))!r} is a value, not a table")
    table[index] = copy.deepcopy(value)
    return data


def _parts(key: str) -> list[str]:
    parts = key.strip().split(".")
    if not all(parts):
        raise SceneError(f"{shorten(key)!r}: a dotted key names fields, e.g. drop.volume")
    if len(parts) > MAX_DEPTH:
        raise SceneError(f"{shorten(key)!r}: more than {MAX_DEPTH} levels")
    return parts


def _child(container: Any, part: str, key: str, *, create: bool) -> tuple[Any, Any]:
    """The table or list inside ``container`` that ``part`` names, and where it sits."""
    if isinstance(container, dict):
        if part not in container:
            if not create:
                raise SceneError(f"{shorten(key)}: the scene has no {shorten(part)!r} here")
            container[part] = {}
        elif isinstance(container[part], str) and create:  # a plugin by name: its table
            container[part] = {"name": container[part]}
        return container[part], part
    if isinstance(container, list):
        index = _index(container, part)
        if index is None:
            raise SceneError(f"{shorten(key)}: no entry {shorten(part)!r} in this list of the scene "
                             f"(an index below {len(container)}, or a plugin's name)")
        if isinstance(container[index], str) and create:
            container[index] = {"name": container[index]}
        return container[index], index
    raise SceneError(f"{shorten(key)}: {shorten(part)!r} is inside a value, not a table")


def _index(items: list, part: str) -> int | None:
    """The place in ``items`` that ``part`` names: a position, or a plugin's name."""
    if part.isdigit():
        return int(part) if int(part) < len(items) else None
    for i, item in enumerate(items):
        if item == part or (isinstance(item, dict) and item.get("name") == part):
            return i
    return None
