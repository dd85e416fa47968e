"""Reading scenes from TOML, JSON or YAML, with ``--set key=value`` overrides."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from .plugin_manager import Plugins, default_plugins
from .scene import Scene


class SceneError(ValueError):
    """A scene that cannot be read or does not validate; the message names each field."""


def read_mapping(path: str | Path) -> dict[str, Any]:
    """The raw mapping in a ``.toml``, ``.json``, ``.yaml`` or ``.yml`` file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SceneError(f"cannot read scene {str(path)!r}: {exc.strerror}") from None
    try:
        if path.suffix == ".toml":
            data = tomllib.loads(text)
        elif path.suffix == ".json":
            data = json.loads(text)
        elif path.suffix in (".yaml", ".yml"):
            data = yaml.safe_load(text)
        else:
            raise SceneError(f"{path.name}: a scene is .toml, .json, .yaml or .yml")
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, yaml.YAMLError) as exc:
        raise SceneError(f"{path.name} is not valid {path.suffix[1:].upper()}: {exc}") from None
    if not isinstance(data, dict):
        raise SceneError(f"{path.name}: a scene is a table of sections, not {type(data).__name__}")
    return data


def parse_value(text: str) -> Any:
    """A ``--set`` value: a TOML value (number, bool, string, array, inline table) or a bare word."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Set dotted keys: ``["drop.volume=0.1", "numerics.method=Radau"]``."""
    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise SceneError(f"--set {item!r}: expected KEY=VALUE, e.g. drop.volume=0.1")
        *parents, leaf = key.strip().split(".")
        table = data
        for part in parents:
            table = table.setdefault(part, {})
            if not isinstance(table, dict):
                raise SceneError(f"--set {item!r}: {part!r} is not a table")
        table[leaf] = parse_value(value.strip())
    return data


def format_errors(error: ValidationError) -> str:
    """One line per problem: ``field.path: message (got value)``."""
    lines = []
    for e in error.errors():
        where = ".".join(str(p) for p in e["loc"]) or "scene"
        message = e["msg"].removeprefix("Value error, ")
        got = e.get("input")
        shown = "" if isinstance(got, dict) or e["type"] == "missing" else f" (got {got!r})"
        # a model-level check that names its own field ("laboratory.length = ...") says it once
        lead = "" if message.startswith(f"{where}.") or message.startswith(f"{where}:") else f"{where}: "
        lines.append(f"{lead}{message}{shown}")
    return "\n".join(lines)


def validate(data: dict[str, Any], plugins: Plugins | None = None) -> Scene:
    """A validated :class:`Scene` from a mapping, or :class:`SceneError` naming the fields."""
    try:
        return Scene.model_validate(data, context={"plugins": plugins or default_plugins()})
    except ValidationError as exc:
        raise SceneError(format_errors(exc)) from None


def load_scene(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Scene:
    """Read, override and validate a scene file."""
    return validate(apply_overrides(read_mapping(path), list(overrides)), plugins)
