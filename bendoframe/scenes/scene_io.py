"""Reading scenes from TOML, JSON or YAML, with ``--set key=value`` overrides.

Input is read defensively, so that a malformed or hostile file ends in one line naming
the file, in bounded time and memory: only regular files are read (a FIFO would block,
``/dev/zero`` never ends), at most :data:`MAX_FILE_BYTES`; the text must be UTF-8
(:mod:`bendoframe.results.bounded_read`); a key named twice in a table is refused in every
format (TOML by its parser, JSON by :mod:`bendoframe.results.strict_json`, YAML by
:mod:`bendoframe.scenes.yaml_text`, which also reads YAML by the 1.2 core schema); YAML
aliases are refused (a few hundred bytes of nested aliases expand to gigabytes); numbers
longer than Python's 4300-digit conversion limit and mappings nested deeper than
:data:`MAX_DEPTH` are refused; values echoed in messages are cut to :data:`MAX_ECHO`.
"""

from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from bendoframe.host.manager import Plugins
from bendoframe.results import bounded_read, strict_json
from bendoframe.scenes import examples
from bendoframe.scenes.dotted import set_dotted
from bendoframe.scenes.input_limits import (
    LONG_NUMBER,
    MAX_DEPTH,
    MAX_DIGITS,
    MAX_FILE_BYTES,
    MAX_LINE,
    SceneError,
    one_line,
    shorten,
)
from bendoframe.scenes.scene import Scene


def read_text(path: str | Path, what: str = "scene") -> str:
    """The UTF-8 text of a regular file of at most :data:`MAX_FILE_BYTES`, or :class:`SceneError`
    (:mod:`bendoframe.results.bounded_read`: no FIFO, device or directory is read)."""
    return bounded_read.read_text(path, what, MAX_FILE_BYTES, SceneError)


def depth(value: Any, limit: int = MAX_DEPTH) -> int:
    """How deep tables and arrays nest in ``value`` (0 for a scalar; counting stops past ``limit``)."""
    level, frontier = 0, [value]
    while level <= limit:
        containers = [item for item in frontier if isinstance(item, (dict, list))]
        if not containers:
            return level
        level += 1
        frontier = [child for c in containers for child in (c.values() if isinstance(c, dict) else c)]
    return level


def _check_shape(data: Any, where: str) -> None:
    if depth(data) > MAX_DEPTH:
        raise SceneError(f"{where}: tables or arrays nested deeper than {MAX_DEPTH} levels")


def _check_numbers(text: str, where: str) -> None:
    long = LONG_NUMBER.search(text)
    if long:
        line = f" (line {text.count(chr(10), 0, long.start()) + 1})" if "\n" in text else ""
        raise SceneError(f"{where}: a number of {len(long.group())} digits{line}; at most {MAX_DIGITS}")


def _parse(text: str, suffix: str, name: str) -> Any:
    """The value in a TOML, JSON or YAML text, or a :class:`SceneError` with the parser's
    complaint on one line (and the line and column where it has them)."""
    def invalid(complaint: str) -> SceneError:
        return SceneError(f"{name} is not valid {suffix[1:].upper()}: {complaint}")
    if suffix == ".toml":
        try:
            return tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise invalid(_toml_repeat(text, str(exc)) or one_line(exc)) from None
    if suffix == ".json":
        try:
            return strict_json.loads(text)
        except json.JSONDecodeError as exc:
            raise invalid(one_line(exc)) from None
        except strict_json.DuplicateKeyError as exc:
            raise SceneError(f"{name}: {exc}") from None
    from bendoframe.scenes import yaml_text  # PyYAML loads only for YAML scenes

    try:
        return yaml_text.load(text)
    except yaml_text.YAMLError as exc:
        raise invalid(yaml_text.where(exc) or one_line(exc)) from None


_TOML_AT = re.compile(r"Cannot overwrite a value \(at line (\d+), column \d+\)")


def _toml_repeat(text: str, complaint: str) -> str | None:
    """tomllib's "Cannot overwrite a value (at line N)" said as the key repeated and its table."""
    found = _TOML_AT.fullmatch(complaint)
    if found is None:
        return None
    number = int(found.group(1))
    lines = text.splitlines()
    key = lines[number - 1].partition("=")[0].strip() if number <= len(lines) else ""
    headers = [line.strip() for line in lines[:number - 1] if line.strip().startswith("[")]
    table = headers[-1] if headers else "the top level"
    return f"duplicate key {shorten(key)!r} in {shorten(table)} (line {number})" if key else None


def scene_file(path: str | Path) -> Path:
    """The file a scene argument names: ``path``, or a packaged ``example:NAME``
    (:mod:`bendoframe.scenes.examples`), else :class:`SceneError` listing the examples."""
    try:
        return examples.scene_path(path)
    except ValueError as exc:
        raise SceneError(str(exc)) from None


def read_mapping(path: str | Path, what: str = "scene") -> dict[str, Any]:
    """The raw mapping in a ``.toml``, ``.json``, ``.yaml`` or ``.yml`` file (or ``example:NAME``)."""
    path = scene_file(path)
    if path.suffix not in (".toml", ".json", ".yaml", ".yml"):
        raise SceneError(f"{shorten(path.name)}: a {what} is .toml, .json, .yaml or .yml")
    text = read_text(path, what)
    _check_numbers(text, path.name)
    try:
        data = _parse(text, path.suffix, path.name)
    except RecursionError:
        raise SceneError(f"{path.name}: tables or arrays nested too deeply (at most {MAX_DEPTH} levels)") from None
    if not isinstance(data, dict):
        raise SceneError(f"{path.name}: a {what} is a table of sections, not {type(data).__name__}")
    _check_shape(data, path.name)
    return data


def parse_value(text: str) -> Any:
    """A ``--set`` value: a TOML value (number, bool, string, array, inline table) or a bare word."""
    _check_numbers(text, f"--set value {shorten(text, 20)!r}")
    try:
        value = tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text
    except RecursionError:
        raise SceneError(f"--set value {shorten(text)!r}: nested too deeply") from None
    _check_shape(value, f"--set value {shorten(text)!r}")
    return value


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Set ``--set`` items, ``KEY=VALUE`` with a dotted key (:mod:`bendoframe.scenes.dotted`)
    and a TOML value: ``["drop.volume=0.1", "numerics.discretiser.degree=12"]``."""
    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise SceneError(f"--set {shorten(item)!r}: expected KEY=VALUE, e.g. drop.volume=0.1")
        try:
            set_dotted(data, key.strip(), parse_value(value.strip()))
        except SceneError as exc:
            raise SceneError(f"--set {exc}") from None
    return data


def format_errors(error: ValidationError) -> str:
    """One line per problem: ``field.path: message (got value)``, long values cut short
    (tables and arrays are not echoed)."""
    lines = []
    for e in error.errors():
        where = shorten(".".join(str(p) for p in e["loc"]) or "scene")
        message = shorten(e["msg"].removeprefix("Value error, "), MAX_LINE)
        got = e.get("input")
        # a check that names a field inside this one ("drops.1.x_plus: ...") gives its value
        # itself; a table or an array of them is not echoed, the message says what is wrong in it
        inside = message.startswith(f"{where}.")
        quiet = isinstance(got, (dict, list)) or inside or e["type"] == "missing"
        shown = "" if quiet else f" (got {shorten(repr(got))})"
        # a model-level check that names its own field ("laboratory.length = ...") says it once
        lead = "" if inside or message.startswith(f"{where}:") else f"{where}: "
        lines.append(f"{lead}{message}{shown}")
    return "\n".join(lines)


def validate(data: dict[str, Any], plugins: Plugins) -> Scene:
    """A :class:`Scene` validated against ``plugins``, or :class:`SceneError` naming the fields."""
    _check_shape(data, "scene")
    try:
        return Scene.model_validate(data, context={"plugins": plugins})
    except ValidationError as exc:
        raise SceneError(format_errors(exc)) from None


def load_scene(path: str | Path, overrides: list[str], plugins: Plugins) -> Scene:
    """Read, override and validate a scene file against ``plugins``."""
    return validate(apply_overrides(read_mapping(path), list(overrides)), plugins)
