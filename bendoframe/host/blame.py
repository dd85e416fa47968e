"""Which plugin a bug came from: the innermost frame of a traceback that a plugin owns.

A plugin's classes are registered with their :class:`~bendoframe.host.registry.Provider` (module
and distribution); a ``-p`` file is imported under its stem. An exception that is not
bad input is reported naming the plugin whose code raised it, so its author, not the
user, is the one to look.
"""

from __future__ import annotations

import traceback

from bendoframe.host.manager import Plugins


def _owners(plugins: Plugins | None, plugin_specs: tuple[str, ...] | list[str]) -> dict[str, str]:
    """Module name -> how to name the plugin it holds."""
    owners: dict[str, str] = {}
    if plugins is not None:
        for kind, registry in plugins.registries.items():
            for name in registry.names():
                provider = registry.provider(name)
                owners.setdefault(provider.module, f"{kind} plugin {name!r} ({provider})")
    for spec in plugin_specs:
        module = spec.replace("\\", "/").rsplit("/", 1)[-1].removesuffix(".py") if spec.endswith(".py") else spec
        owners.setdefault(module, f"plugin module {spec!r} (-p)")
    return owners


def culprit(exc: BaseException, plugins: Plugins | None = None,
            plugin_specs: tuple[str, ...] | list[str] = ()) -> str:
    """The plugin whose code raised ``exc`` (or, for a :class:`~bendoframe.interfaces.PluginReturnError`,
    returned what it should not); else the innermost bendoframe module it passed."""
    owners = _owners(plugins, plugin_specs)
    modules = [frame.f_globals.get("__name__", "?") for frame, _ in traceback.walk_tb(exc.__traceback__)]
    if getattr(exc, "plugin_module", None):  # a plugin's bad return, found by its caller's check
        modules.append(exc.plugin_module)
    for module in reversed(modules):
        for owner, label in owners.items():
            if module == owner or module.startswith(owner + "."):
                return label
    ours = [m for m in modules if m.split(".")[0] == "bendoframe"]
    return f"module {(ours or modules or ['?'])[-1]}"
