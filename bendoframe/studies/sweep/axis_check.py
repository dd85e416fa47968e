"""Axes and overrides checked before any case runs: an axis that names no scene field, a
value the field itself refuses (a string for a number, one out of its range), or an
override (``sweep.set``, ``--set``) its field refuses is a sweep error, not a sweep of
failed cases.

Each distinct value of each axis is set, the other axes at their first values, on the base
scene and validated; only an error about that axis's own field counts (an unknown key, a
plugin parameter its plugin does not have, the field's type or range). An error between
fields (x_-(0) = x_+(0) - V_hat < 0 for one combination) is left to the cases, which may
be valid in other combinations.
"""

from __future__ import annotations

import copy

from bendoframe.host.manager import load_plugins
from bendoframe.scenes.dotted import set_dotted
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.studies.sweep.spec import SweepError, SweepSpec


def _about(key: str, message: str) -> str | None:
    """The line of a validation ``message`` that is about field ``key`` itself, if any."""
    parent, _, last = key.rpartition(".")
    for line in message.splitlines():
        line = line.strip()
        if line.startswith(f"{key}:") or (parent and line.startswith(f"{parent}:")
                                          and f"no parameter {last!r}" in line):
            return line
    return None


def _check_set(spec: SweepSpec, base: dict, first: dict, plugins) -> None:
    """The first case refused for a field that ``sweep.set`` (or ``--set``) sets: the
    override is wrong for every case."""
    scene = copy.deepcopy(base)
    try:
        for key, v in first.items():
            set_dotted(scene, key, v)
        validate(scene, plugins)
    except SceneError as exc:
        for key in (item.split("=", 1)[0].strip() for item in spec.set):
            line = _about(key, str(exc))
            if line is not None:
                raise SweepError(f"set {key}: {line}") from None


def check_axes(spec: SweepSpec, plugin_modules: tuple[str, ...] = ()) -> None:
    """Raise :class:`SweepError` naming the axis and the value its field refuses."""
    plugins = load_plugins(tuple(plugin_modules))
    base = spec.base_scene()
    first = {name: values[0] for name, values in spec.axes.items() if values}
    _check_set(spec, base, first, plugins)
    for name, values in spec.axes.items():
        seen: list[object] = []
        for value in values:
            if value in seen:
                continue
            seen.append(value)
            scene = copy.deepcopy(base)
            try:
                for key, v in {**first, name: value}.items():
                    set_dotted(scene, key, v)
            except SceneError as exc:
                raise SweepError(f"axes: {name!r} names no scene field ({exc})") from None
            try:
                validate(scene, plugins)
            except SceneError as exc:
                line = _about(name, str(exc))
                if line is not None:
                    raise SweepError(f"axes: {name} = {value!r} is refused: {line}") from None
