"""What a run loads: a short run must not wait for machinery it does not use.

Startup is a large part of a short command (docs/performance.md): scipy.optimize alone takes
~0.4 s to import, as long as the reference run. Timing belongs in benchmarks; what is checked
here is what gets imported and scanned, which does not depend on the machine.
"""

from __future__ import annotations

import json
import subprocess
import sys

from paths import EXAMPLES

#: Packages that no step of a default run needs: fits, Radau, profile tables and the trapping
#: analysis import them when used, ODE systems (finite volume, point force) scipy.sparse when
#: built, and YAML scenes PyYAML when read; the command line describes the convergence study's
#: options from its quantities alone, not its tables.
NOT_FOR_A_RUN = ("scipy.optimize", "scipy.interpolate", "scipy.integrate", "scipy.sparse", "yaml",
                 "bendoframe.studies.fit", "bendoframe.studies.sweep", "bendoframe.studies.convergence.table")

_PROBE = """
import importlib.metadata, json, sys
scans = []
original = importlib.metadata.packages_distributions
importlib.metadata.packages_distributions = lambda: scans.append(1) or original()
from bendoframe.cli.main import main
status = main(["run", sys.argv[1], "-o", sys.argv[2]])
print(json.dumps({"status": status, "scans": len(scans), "modules": sorted(sys.modules)}))
"""


def test_the_first_command_loads_only_what_a_run_needs(tmp_path):
    out = subprocess.run([sys.executable, "-c", _PROBE, str(EXAMPLES / "reference.toml"), str(tmp_path / "r.npz")],
                         capture_output=True, text=True, check=True)
    probe = json.loads(out.stdout.strip().splitlines()[-1])
    assert probe["status"] == 0
    loaded = [m for m in probe["modules"] if m.startswith(NOT_FOR_A_RUN)]
    assert loaded == []
    # The built-in plugins' distribution is found from the entry points, without scanning
    # every installed distribution's file list (~0.5 s).
    assert probe["scans"] == 0
