"""Axes and overrides checked before any case runs: an axis that names no scene field, or
an override (``sweep.set``, ``--set``) its own field refuses, would fail every case; it is
a sweep error instead of a sweep of failed cases.

Each distinct value of each axis is set, the other axes at their first values, on the base
scene and validated; only an unknown key counts (a field the scene does not have, a
parameter its plugin does not have). A value out of its field's range (V_hat = 2) or an
error between fields (x_-(0) = x_+(0) - V_hat < 0 in one combination) is that case's:
recorded as failed with the scene's message while the sweep goes on (docs/sweeps.md).
"""

from __future__ import annotations

import copy

from bendoframe.host.manager import load_plugins
from bendoframe.scenes.dotted import set_dotted
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.studies.sweep.spec import SweepError, SweepSpec


def _about(key: str, message: str, unknown_only: bool = False) -> str | None:
    """The line of a validation ``message`` about field ``key`` itself (with
    ``unknown_only``, only one saying that the scene has no such field), if any."""
    parent, _, last = key.rpartition(".")
    for line in message.splitlines():
        line = line.strip()
        if line.startswith(f"{key}:") and (not unknown_only or "Extra inputs are not permitted" in line):
            return line
        if parent and line.startswith(f"{parent}:") and f"no parameter {last!r}" in line:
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
    """Raise :class:`SweepError` naming an axis that names no field, or an override its
    field refuses."""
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
                line = _about(name, str(exc), unknown_only=True)
                if line is not None:
                    raise SweepError(f"axes: {name!r} names no scene field: {line}") from None
