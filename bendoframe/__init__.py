"""bendoframe: bendotaxis, the self-propulsion of a drop between two flexible strips.

Bradley, Box, Hewitt & Vella, "Wettability-independent droplet transport by bendotaxis",
Phys. Rev. Lett. 123, 074503 (2019), and its supplement.

The names below load on first use: ``import bendoframe`` (or any layer of it, such as
``bendoframe.interfaces``) costs nothing until a run, a scene or a result is asked for.
The module holds nothing else (its own imports under private names), so that ``dir()``,
tab completion and ``from bendoframe import *`` see only the API.
"""

import importlib as _importlib
from typing import TYPE_CHECKING as _TYPE_CHECKING

if _TYPE_CHECKING:
    from bendoframe.api import load_scene, run, run_file, sweep, validate
    from bendoframe.extras import OptionalDependencyError
    from bendoframe.interfaces.status import Status
    from bendoframe.results.result import Result
    from bendoframe.scenes.runner import build_model, run_scene, run_scenes
    from bendoframe.scenes.scene import Scene
    from bendoframe.scenes.scene_io import SceneError

#: The public API: each name and the module that defines it.
_API = {
    "run": "bendoframe.api",
    "sweep": "bendoframe.api",
    "load_scene": "bendoframe.api",
    "run_file": "bendoframe.api",
    "validate": "bendoframe.api",
    "build_model": "bendoframe.scenes.runner",
    "run_scene": "bendoframe.scenes.runner",
    "run_scenes": "bendoframe.scenes.runner",
    "Scene": "bendoframe.scenes.scene",
    "SceneError": "bendoframe.scenes.scene_io",
    "OptionalDependencyError": "bendoframe.extras",
    "Result": "bendoframe.results.result",
    "Status": "bendoframe.interfaces.status",
}

__all__ = [
    "OptionalDependencyError", "Result", "Scene", "SceneError", "Status", "__version__", "build_model",
    "load_scene", "run", "run_file", "run_scene", "run_scenes", "sweep", "validate",
]


def __getattr__(name: str) -> object:
    if name == "__version__":
        from bendoframe.host.provenance import package_version

        return package_version()
    if name in _API:
        value = getattr(_importlib.import_module(_API[name]), name)
        globals()[name] = value  # later lookups do not come here
        return value
    raise AttributeError(f"module 'bendoframe' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
