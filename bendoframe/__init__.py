"""bendoframe: bendotaxis, the self-propulsion of a drop between two flexible strips.

Bradley, Box, Hewitt & Vella, "Wettability-independent droplet transport by bendotaxis",
Phys. Rev. Lett. 123, 074503 (2019), and its supplement.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bendoframe.api import run, sweep
from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.host.provenance import package_version
from bendoframe.interfaces.status import Status
from bendoframe.scenes import runner, scene_io
from bendoframe.scenes.result import Result
from bendoframe.scenes.runner import build_model, run_scene
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError

__version__ = package_version()



def validate(data: dict[str, Any], plugins: Plugins | None = None) -> Scene:
    """A :class:`Scene` from a mapping, validated against ``plugins`` (default: the
    installed ones), or :class:`SceneError` naming the fields."""
    return scene_io.validate(data, default_plugins() if plugins is None else plugins)


def load_scene(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Scene:
    """Read a scene file, apply ``--set``-style ``overrides`` and validate it against
    ``plugins`` (default: the installed ones)."""
    return scene_io.load_scene(path, list(overrides), default_plugins() if plugins is None else plugins)


def run_file(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Result:
    """Load, validate and run a scene file (``plugins`` default: the installed ones)."""
    return runner.run_file(path, list(overrides), default_plugins() if plugins is None else plugins)


__all__ = [
    "Result", "Scene", "SceneError", "Status", "__version__",
    "build_model", "load_scene", "run", "run_file", "run_scene", "sweep", "validate",
]
