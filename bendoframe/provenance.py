"""What made a result: package, library and plugin versions."""

from __future__ import annotations

import datetime
import importlib.metadata
import platform

from .plugin_manager import Plugins

_LIBRARIES = ("bendoframe", "numpy", "scipy", "pluggy", "pydantic")


def provenance(plugins: Plugins) -> dict:
    """Versions of Python, the libraries and every loaded plugin, and the time of the run."""
    versions = {}
    for name in _LIBRARIES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return {
        "python": platform.python_version(),
        "versions": versions,
        "plugins": plugins.versions(),
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
