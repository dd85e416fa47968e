"""``bendoframe plugins [NAME]``: what is registered, by kind, with its provider and parameters."""

from __future__ import annotations

import argparse

from ..plugin_manager import Plugins


def register(subparsers) -> None:
    p = subparsers.add_parser("plugins", help="list registered plugins, or show one")
    p.add_argument("name", nargs="?", help="show this plugin in full")
    p.set_defaults(func=main)


def _doc(cls) -> str:
    return (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""


def _params(cls) -> list[str]:
    lines = []
    for field, info in cls.Params.model_fields.items():
        default = "required" if info.is_required() else f"default {info.default!r}"
        lines.append(f"      {field} ({default}): {info.description or ''}".rstrip(": "))
    return lines


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    found = False
    for kind, registry in plugins.registries.items():
        names = [n for n in registry.names() if args.name in (None, n)]
        if not names:
            continue
        found = True
        print(f"{kind}:")
        for name in names:
            cls = registry.get(name)
            print(f"  {name:<18} {_doc(cls)}  [{registry.provider(name)}]")
            print("\n".join(_params(cls)) if args.name or cls.Params.model_fields else "", end="")
            if args.name or cls.Params.model_fields:
                print()
            if args.name and cls.__doc__:
                print("\n".join("    " + line.strip() for line in cls.__doc__.strip().splitlines()[1:] if line.strip()))
    if not found:
        print(f"no plugin named {args.name!r}")
        return 2
    return 0
