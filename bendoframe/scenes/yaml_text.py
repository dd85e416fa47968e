"""YAML scenes, read as YAML 1.2's core schema (loaded only for ``.yaml`` files).

PyYAML resolves plain scalars by YAML 1.1's rules, which read ``cells: 010`` as 8 (octal),
``rtol: 1e-5`` as a string (1.1's floats need a dot), ``yes``/``no``/``on``/``off`` as
booleans, ``1:30`` as 90 (sexagesimal) and ``2024-01-01`` as a date. This loader resolves
them by the 1.2 core schema instead: integers are decimal (``010`` is 10), ``0o17`` or
``0x1f``; floats are ``1e-5``, ``1.5``, ``.inf``, ``.nan``; booleans are only
``true``/``false`` (any case as the spec spells it); ``null``, ``~`` and an empty value are null;
everything else is a string. Aliases are refused (a few hundred bytes of nested aliases expand
to gigabytes), and so is a key named twice in a mapping, by its table and line.
"""

from __future__ import annotations

import re
from typing import Any

import yaml

from bendoframe.results.strict_json import table_name

#: What a malformed YAML text raises.
YAMLError = yaml.YAMLError

_INT = re.compile(r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN)")
_BOOL = re.compile(r"true|True|TRUE|false|False|FALSE")
_NULL = re.compile(r"~|null|Null|NULL|")


class _CoreLoader(yaml.SafeLoader):
    """PyYAML's safe loader with the YAML 1.2 core schema, no aliases and no repeated keys."""

    yaml_implicit_resolvers: dict = {}  # noqa: RUF012 - PyYAML's own class-level table, filled below

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, "aliases (*name) are not allowed in a scene: write the value out",
                event.start_mark)
        return super().compose_node(parent, index)

    def construct_document(self, node):
        _refuse_repeated_keys(node)
        return super().construct_document(node)


for _tag, _pattern, _first in (
        ("bool", _BOOL, "tTfF"), ("int", _INT, "-+0123456789"), ("float", _FLOAT, "-+.0123456789"),
        ("null", _NULL, ["~", "n", "N", ""])):
    _CoreLoader.add_implicit_resolver(f"tag:yaml.org,2002:{_tag}", re.compile(rf"^(?:{_pattern.pattern})$"),
                                      list(_first))


def _int(loader: _CoreLoader, node: yaml.ScalarNode) -> int:
    text = loader.construct_scalar(node)
    if text.startswith(("0o", "0x")):
        return int(text[2:], 8 if text[1] == "o" else 16)
    if not _INT.fullmatch(text):  # an explicit !!int tag on something else
        raise yaml.constructor.ConstructorError(None, None, f"{text!r} is not an integer", node.start_mark)
    return int(text, 10)


def _float(loader: _CoreLoader, node: yaml.ScalarNode) -> float:
    text = loader.construct_scalar(node)
    if not _FLOAT.fullmatch(text) and not _INT.fullmatch(text):
        raise yaml.constructor.ConstructorError(None, None, f"{text!r} is not a number", node.start_mark)
    if text.lower().lstrip("+-") in (".inf", ".nan"):
        return float(text.replace(".", ""))
    return float(int(text, 0)) if text.startswith(("0o", "0x")) else float(text)


def _bool(loader: _CoreLoader, node: yaml.ScalarNode) -> bool:
    return loader.construct_scalar(node).lower() == "true"


_CoreLoader.add_constructor("tag:yaml.org,2002:int", _int)
_CoreLoader.add_constructor("tag:yaml.org,2002:float", _float)
_CoreLoader.add_constructor("tag:yaml.org,2002:bool", _bool)


def _refuse_repeated_keys(root: yaml.Node) -> None:
    """A ``ConstructorError`` naming the first key a mapping repeats, its table and its line."""
    stack: list[tuple[yaml.Node, list[str]]] = [(root, [])]
    while stack:
        node, where = stack.pop()
        if isinstance(node, yaml.SequenceNode):
            stack.extend((item, [*where, str(i)]) for i, item in enumerate(node.value))
        if not isinstance(node, yaml.MappingNode):
            continue
        seen: set[str] = set()
        for key, value in node.value:
            name = key.value if isinstance(key, yaml.ScalarNode) else None
            if name is not None and name in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {name!r} in {table_name(where)}", key.start_mark)
            if name is not None:
                seen.add(name)
            stack.append((value, [*where, str(name)]))


def load(text: str) -> Any:
    """The value of a YAML text, by the 1.2 core schema (aliases and repeated keys refused)."""
    return yaml.load(text, Loader=_CoreLoader)


def where(exc: yaml.YAMLError) -> str | None:
    """The complaint with its line and column, where the parser marked them."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem_mark is not None:
        mark = exc.problem_mark
        return f"{exc.problem} (line {mark.line + 1}, column {mark.column + 1})"
    return None
