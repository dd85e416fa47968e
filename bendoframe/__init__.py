"""bendoframe: bendotaxis, the self-propulsion of a drop between two flexible strips.

Bradley, Box, Hewitt & Vella, "Wettability-independent droplet transport by bendotaxis",
Phys. Rev. Lett. 123, 074503 (2019), and its supplement.
"""

from importlib.metadata import PackageNotFoundError, version

from .api import run, sweep
from .result import Result
from .runner import build_model, run_file, run_scene
from .scene import Scene
from .scene_io import SceneError, load_scene, validate
from .status import Status

try:
    __version__ = version("bendoframe")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "Result", "Scene", "SceneError", "Status", "__version__",
    "build_model", "load_scene", "run", "run_file", "run_scene", "sweep", "validate",
]
