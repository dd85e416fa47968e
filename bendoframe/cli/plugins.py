"""``bendoframe plugins [NAME]``: what is registered, by kind, with its provider and parameters.

Without ``NAME`` every plugin is listed with its one-line help and each parameter's type,
default and help text (from its pydantic ``Params``); with ``NAME`` one plugin is shown in
full: the whole docstring, each parameter's allowed range and examples, and the scene
line that selects it.
"""

from __future__ import annotations

import argparse
import inspect
import json
import sys
from typing import Any

from pydantic.fields import FieldInfo

from bendoframe.host.manager import Plugins
from bendoframe.interfaces import Plugin

#: Where a scene names a plugin of each kind: (section, key, a list of plugins?).
SCENE_KEYS = {
    "support": ("channel", "support", False),
    "geometry": ("channel", "geometry", False),
    "wetting": ("physics", "wetting", False),
    "effect": ("physics", "effects", True),
    "discretiser": ("numerics", "discretiser", False),
    "observer": ("run", "observers", True),
}
_BOUNDS = (("ge", ">="), ("gt", ">"), ("le", "<="), ("lt", "<"))


def register(subparsers) -> None:
    p = subparsers.add_parser("plugins", help="list registered plugins, or show one in full")
    p.add_argument("name", nargs="?", help="show this plugin in full")
    p.set_defaults(func=main)


def summary(cls: type[Plugin]) -> str:
    """The first line of the class docstring: its help."""
    return (inspect.getdoc(cls) or "").split("\n", 1)[0]


def type_name(info: FieldInfo) -> str:
    """A field's annotation as a user reads it: ``float``, ``Literal['a', 'b']``."""
    annotation = info.annotation
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


def bounds(info: FieldInfo) -> str:
    """``0 <= value <= 1e8`` style constraints from ``Field(ge=..., le=...)``."""
    parts = []
    for item in info.metadata:
        for attr, symbol in _BOUNDS:
            value = getattr(item, attr, None)
            if value is not None:
                parts.append(
                    f"{symbol} {value:g}" if isinstance(value, float) else f"{symbol} {value}"
                )
    return ", ".join(parts)


def parameter_line(field: str, info: FieldInfo) -> str:
    """``name: type = default  help`` (``required`` when there is no default)."""
    default = "required" if info.is_required() else f"= {info.default!r}"
    return f"{field}: {type_name(info)} {default}" + (
        f"  {info.description}" if info.description else ""
    )


def scene_line(kind: str, name: str, params: dict[str, Any]) -> str:
    """The TOML line that selects this plugin with ``params``."""
    section, key, many = SCENE_KEYS[kind]
    if params:
        inner = ", ".join(
            [f"name = {json.dumps(name)}"] + [f"{k} = {_toml(v)}" for k, v in params.items()]
        )
        value = "{ " + inner + " }"
    else:
        value = json.dumps(name)
    return f"[{section}]\n{key} = {'[' + value + ']' if many else value}"


class _Placeholder(str):
    """A required value with no example: shown as ``<name>`` for the user to fill in."""


def _toml(value: Any) -> str:
    return str(value) if isinstance(value, _Placeholder) else json.dumps(value)


def _example_params(cls: type[Plugin]) -> dict[str, Any]:
    """Each parameter's first example, else its default (for the scene line)."""
    out = {}
    for field, info in cls.Params.model_fields.items():
        if info.examples:
            out[field] = info.examples[0]
        elif info.is_required():
            out[field] = _Placeholder(f"<{field}>")
    return out


def show_one(kind: str, name: str, plugins: Plugins) -> str:
    """Everything about one plugin."""
    registry = plugins[kind]
    cls = registry.get(name)
    lines = [f"{name} ({kind})", f"  {summary(cls)}", f"  provided by {registry.provider(name)}"]
    rest = (inspect.getdoc(cls) or "").split("\n", 1)[1:]
    if rest and rest[0].strip():
        lines += [""] + ["  " + line if line else "" for line in rest[0].strip("\n").splitlines()]
    fields = cls.Params.model_fields
    lines += ["", "parameters:" if fields else "parameters: none"]
    for field, info in fields.items():
        lines.append(f"  {parameter_line(field, info)}")
        extra = [b for b in (bounds(info),) if b]
        if info.examples:
            extra.append("e.g. " + ", ".join(repr(e) for e in info.examples))
        if extra:
            lines.append(f"      ({'; '.join(extra)})")
    lines += ["", "in a scene:"] + [
        "  " + line for line in scene_line(kind, name, _example_params(cls)).splitlines()
    ]
    return "\n".join(lines)


def list_all(plugins: Plugins) -> str:
    """Every plugin, by kind, with its parameters."""
    lines = []
    for kind, registry in plugins.registries.items():
        if not registry.names():
            continue
        lines.append(f"{kind}:")
        for name in registry.names():
            cls = registry.get(name)
            lines.append(f"  {name:<18} {summary(cls)}  [{registry.provider(name)}]")
            lines += [f"      {parameter_line(f, i)}" for f, i in cls.Params.model_fields.items()]
    return "\n".join(lines)


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    if args.name is None:
        print(list_all(plugins))
        return 0
    kinds = [kind for kind, registry in plugins.registries.items() if args.name in registry]
    if not kinds:
        known = sorted({n for r in plugins.registries.values() for n in r.names()})
        print(
            f"bendoframe: no plugin named {args.name!r}; registered: {', '.join(known)}",
            file=sys.stderr,
        )
        return 2
    print("\n\n".join(show_one(kind, args.name, plugins) for kind in kinds))
    return 0
