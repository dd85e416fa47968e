"""``import bendoframe`` is lazy and its namespace is the API: nothing else, nothing loaded early."""

from __future__ import annotations

import json
import subprocess
import sys

import bendoframe as bf

_PROBE = """
import json, sys
import bendoframe
before = sorted(m for m in sys.modules if m.startswith("bendoframe"))
import bendoframe.interfaces
layer = sorted(m for m in sys.modules if m.startswith("bendoframe"))
print(json.dumps({"before": before, "layer": layer, "numpy": "numpy" in sys.modules and 0}))
"""


def test_importing_the_package_or_its_bottom_layer_loads_nothing_above_it():
    out = json.loads(subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                                    check=True).stdout)
    assert out["before"] == ["bendoframe"]
    assert all(m == "bendoframe" or m.startswith("bendoframe.interfaces") for m in out["layer"])


#: What a careless ``__init__`` shows: its own imports, and submodules once imported.
LEAKS = ("Any", "Path", "annotations", "importlib", "TYPE_CHECKING", "runner", "scene_io", "api", "extras")

_NAMES = """
import json
import bendoframe as bf
fresh = dir(bf)
bf.run, bf.Result, bf.OptionalDependencyError  # load the API: submodules become attributes
import bendoframe.studies.sweep
public = sorted(n for n in vars(bf) if not n.startswith("_") and not isinstance(vars(bf)[n], type(json)))
print(json.dumps({"fresh": fresh, "loaded": dir(bf), "public": public}))
"""


def test_the_namespace_lists_only_the_api():
    assert set(bf.__all__) == set(bf._API) | {"__version__"}
    assert set(dir(bf)) == set(bf.__all__)
    for leaked in LEAKS:
        assert leaked not in bf.__all__
        assert leaked not in dir(bf)
    assert callable(bf.run) and bf.Status.REACHED_X1.value == "reached_x1"


def test_dir_is_the_api_before_and_after_it_loads_and_the_module_holds_nothing_else():
    """In a fresh interpreter: ``dir(bendoframe)`` is ``__all__`` before any name is used and
    after, and the module's own globals other than the API are private (``_importlib``)."""
    out = json.loads(subprocess.run([sys.executable, "-c", _NAMES], capture_output=True, text=True,
                                    check=True).stdout)
    assert out["fresh"] == out["loaded"] == sorted(bf.__all__)
    assert set(out["public"]) <= set(bf.__all__), out["public"]  # submodules aside: attributes by import
