"""What made a result: package, library and plugin versions."""

from __future__ import annotations

import datetime
import functools
import importlib.metadata
import platform

from bendoframe.host.manager import Plugins

_LIBRARIES = ("bendoframe", "numpy", "scipy", "pluggy", "pydantic")


@functools.cache
def _library_versions() -> dict[str, str | None]:
    """Installed versions of the libraries, read once per process (reading package metadata
    costs ~1 ms a library, more than a short run)."""
    versions = {}
    for name in _LIBRARIES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def package_version() -> str:
    """bendoframe's installed version (``0+unknown`` in a source tree never installed)."""
    return _library_versions()["bendoframe"] or "0+unknown"


def provenance(plugins: Plugins) -> dict:
    """Versions of Python, the libraries and every loaded plugin, and the time of the run."""
    return {
        "python": platform.python_version(),
        "versions": dict(_library_versions()),
        "plugins": plugins.versions(),
        "created": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
