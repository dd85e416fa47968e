"""The plugin host: loads entry points, runs the registry hooks, holds the registries."""

from __future__ import annotations

import contextlib
import importlib
import importlib.metadata
import importlib.util
import signal
import threading
from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from types import ModuleType

import pluggy

from bendoframe.host.registry import ENTRY_POINT_GROUP, Provider, Registry
from bendoframe.interfaces import (
    BeamSupport,
    Discretiser,
    Effect,
    Geometry,
    Observer,
    WettingLaw,
    hookspecs,
)

#: kind -> (hook that fills it, base class)
KINDS = {
    "support": ("bendoframe_register_supports", BeamSupport),
    "wetting": ("bendoframe_register_wetting_laws", WettingLaw),
    "geometry": ("bendoframe_register_geometries", Geometry),
    "discretiser": ("bendoframe_register_discretisers", Discretiser),
    "effect": ("bendoframe_register_effects", Effect),
    "observer": ("bendoframe_register_observers", Observer),
}


@dataclass
class Plugins:
    """The registries of every kind, filled from one plugin manager."""

    manager: pluggy.PluginManager
    registries: dict[str, Registry] = field(default_factory=dict)

    def __getitem__(self, kind: str) -> Registry:
        return self.registries[kind]

    def __deepcopy__(self, memo: dict) -> Plugins:
        """The same set: a scene copied deeply still refers to the plugins it was validated with."""
        return self

    def versions(self) -> dict[str, dict[str, str | None]]:
        """Every registered plugin as ``{"kind:name": {"module", "distribution", "version"}}``."""
        out: dict[str, dict[str, str | None]] = {}
        for kind, registry in self.registries.items():
            for name in registry.names():
                p: Provider = registry.provider(name)
                out[f"{kind}:{name}"] = {
                    "module": p.module, "distribution": p.distribution, "version": p.version,
                }
        return out


def new_manager(extra: list[ModuleType | object] | None = None, entry_points: bool = True) -> pluggy.PluginManager:
    """A plugin manager with the hookspecs, the installed entry points and ``extra`` plugins.

    The entry points are those ``importlib.metadata.entry_points`` gives: one distribution of
    each name, the one that imports would find first (pluggy's own loader would also load a
    shadowed copy's, whose modules may not exist)."""
    pm = pluggy.PluginManager("bendoframe")
    pm.add_hookspecs(hookspecs)
    if entry_points:
        for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
            if pm.get_plugin(ep.name) is None and not pm.is_blocked(ep.name):
                pm.register(ep.load(), name=ep.name)
    for plugin in extra or []:
        pm.register(plugin)
    return pm


def collect(pm: pluggy.PluginManager) -> Plugins:
    """Run every registry hook of ``pm`` and return the filled registries."""
    plugins = Plugins(pm)
    for kind, (hook_name, base) in KINDS.items():
        registry = Registry(kind, base)
        getattr(pm.hook, hook_name)(registry=registry)
        plugins.registries[kind] = registry
    return plugins


class PluginImportError(ImportError):
    """A ``-p`` module that does not exist or does not parse (bad input: one line, exit 2).

    A module that parses but raises while it is imported is a bug in that plugin, and is
    left to propagate: the command line reports it with its traceback, naming the plugin.
    """


class PluginExitError(RuntimeError):
    """A ``-p`` module that called ``sys.exit`` or raised SystemExit or KeyboardInterrupt while
    it was imported, or a plugin that raised SystemExit during a command: a bug in that plugin
    (its traceback, exit 1), never the command's exit."""


@contextlib.contextmanager
def _signals_seen() -> Iterator[list[int]]:
    """The SIGINT and SIGTERM that arrive in the block, noted before their handlers run, so
    that a KeyboardInterrupt a module raises itself is told from a Ctrl-C (main thread only)."""
    seen: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield seen
        return
    before = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}

    def noting(signum, frame):
        seen.append(signum)
        handler = before[signum]
        if callable(handler):
            handler(signum, frame)
        elif handler == signal.SIG_DFL:
            signal.signal(signum, signal.SIG_DFL)
            signal.raise_signal(signum)

    for sig, handler in before.items():
        if handler is not signal.SIG_IGN and handler is not None:
            signal.signal(sig, noting)
    try:
        yield seen
    finally:
        for sig, handler in before.items():
            if handler is not None:
                signal.signal(sig, handler)


def import_plugin_module(spec: str) -> ModuleType:
    """Import a plugin given as a dotted module name or a path to a ``.py`` file."""
    if not spec.strip() or (spec.startswith(".") and Path(spec).suffix != ".py"):
        raise PluginImportError(f"-p {spec!r}: not a module name (a dotted name or a .py file)")
    with _signals_seen() as seen:
        try:
            return _import(spec)
        except (SystemExit, KeyboardInterrupt) as exc:
            if isinstance(exc, KeyboardInterrupt) and seen:
                raise  # a real Ctrl-C or SIGTERM while importing
            what = (f"called sys.exit({exc.code!r})" if isinstance(exc, SystemExit)
                    else "raised KeyboardInterrupt")
            error = PluginExitError(f"plugin module {spec!r} (-p) {what} while it was imported: a bug in that "
                                    "plugin (a module must not end the program)")
            raise error.with_traceback(exc.__traceback__) from None


def _import(spec: str) -> ModuleType:
    path = Path(spec)
    try:
        if path.suffix == ".py":
            if not path.is_file():
                raise PluginImportError(f"-p {spec!r}: no such plugin file")
            module_spec = importlib.util.spec_from_file_location(path.stem, path)
            module = importlib.util.module_from_spec(module_spec)
            module_spec.loader.exec_module(module)
            return module
        return importlib.import_module(spec)
    except SyntaxError as exc:
        where = f"{Path(exc.filename).name}, line {exc.lineno}" if exc.filename else f"line {exc.lineno}"
        raise PluginImportError(f"-p {spec!r}: {exc.msg} ({where})") from None
    except ModuleNotFoundError as exc:
        if exc.name is None or not (spec == exc.name or spec.startswith(f"{exc.name}.")):
            raise  # a dependency of the plugin is missing: reported as that module
        raise PluginImportError(f"-p {spec!r}: no module named {exc.name!r} (a dotted name or a .py file)") from None


@cache
def default_plugins() -> Plugins:
    """The registries from the installed entry points (cached)."""
    return collect(new_manager())


def load_plugins(extra: tuple[str, ...] = ()) -> Plugins:
    """The installed plugins plus modules named in ``extra`` (as for ``bendoframe -p``)."""
    if not extra:
        return default_plugins()
    pm = new_manager([import_plugin_module(s) for s in extra])
    try:
        pm.check_pending()  # a hook implementation no spec declares: a misspelt hook does nothing
    except pluggy.PluginValidationError as exc:
        raise PluginImportError(f"-p {', '.join(extra)}: {exc}") from None
    return collect(pm)
