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


def test_the_namespace_lists_only_the_api():
    assert set(bf.__all__) == set(bf._API) | {"__version__"}
    assert set(dir(bf)) == set(bf.__all__)
    for leaked in ("Any", "Path", "annotations", "runner", "scene_io"):
        assert leaked not in bf.__all__
    assert callable(bf.run) and bf.Status.REACHED_X1.value == "reached_x1"
