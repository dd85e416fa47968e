"""A missing optional package, for every feature that needs one: one line naming the
feature, the package and the extra to install (:mod:`bendoframe.extras`); the command line
prints it and exits with status 2, the Python API raises ``OptionalDependencyError`` with
that message and nothing chained to it.

Each group of checks runs in a fresh interpreter that hides one package
(:mod:`hidden_packages`): ~2 s a group.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from hidden_packages import PRELUDE, hidden_env, run_checks

import bendoframe as bf

QUICK = {"numerics__discretiser__degree": 8, "numerics__rtol": 1e-6, "numerics__atol": 1e-9}
#: The supplement's channel with each quantity written with its unit (strings need pint).
LAB_WITH_UNITS = {"youngs_modulus": "63 GPa", "strip_thickness": "180 um", "wall_separation": "430 um",
                  "length": "27 mm", "width": "5 mm", "viscosity": "48 mPa s", "surface_tension": "22 mN/m",
                  "contact_angle": "0 deg", "drop_volume": "15 uL"}
LAB_BARE = {"youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
            "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022, "contact_angle": 0.0}
UNITS_HINT = "(or give bare numbers: SI, the drop volume in uL, the contact angle in degrees)"


def line(feature: str, package: str, extra: str, instead: str = "") -> str:
    return f"{feature} needs {package}: pip install 'bendoframe[{extra}]'" + (f" {instead}" if instead else "")


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """A directory with a result file, a laboratory scene with units and a train with units."""
    work = tmp_path_factory.mktemp("extras")
    bf.run("example:reference", **QUICK).save(work / "r.npz")
    (work / "lab.json").write_text(json.dumps({"laboratory": LAB_WITH_UNITS, "drop": {"x_plus": 0.7}}))
    (work / "train.json").write_text(json.dumps({
        "laboratory": LAB_BARE, "drops": [{"volume": "2 uL", "x_plus": 0.4}, {"volume": 2.0, "x_plus": 0.8}]}))
    return work


FIT = ["fit", "example:reference", "track.csv", "--free", "t0"]

#: hidden package -> [(check, the one line it must give)]; a command line check also exits 2.
CASES = {
    "matplotlib": [
        ({"cli": ["plot", "r.npz"]}, line("bendoframe plot", "matplotlib", "plots")),
        ({"cli": ["animate", "r.npz", "-o", "r.gif"]}, line("bendoframe animate", "matplotlib", "plots")),
        ({"cli": ["figure", "fig3", "--quick"]}, line("bendoframe figure", "matplotlib", "figures")),
        ({"cli": ["convergence", "example:reference", "--quick"]},
         line("bendoframe convergence", "matplotlib", "convergence")),
        ({"cli": [*FIT, "--plot", "fit.png"]}, line("bendoframe fit --plot", "matplotlib", "plots")),
        ({"python": "from bendoframe import Result\nResult.load('r.npz').plot('r.png')"},
         line("Result.plot", "matplotlib", "plots")),
        ({"python": "import bendoframe.studies.figures"},
         line("bendoframe.studies.figures", "matplotlib", "figures")),
        ({"python": "from bendoframe.studies.convergence import work_precision"},
         line("bendoframe.studies.convergence.work_precision", "matplotlib", "convergence")),
        ({"python": "from bendoframe.results.plots.animation import animate"},
         line("bendoframe.results.plots", "matplotlib", "plots")),
        ({"python": "from bendoframe.studies.fit.plot import plot_fit\nplot_fit([], 'fit.png')"},
         line("a fit's plots (bendoframe fit --plot, --corner)", "matplotlib", "plots")),
    ],
    "pandas": [
        ({"cli": ["sweep", "example:sweep_nu", "-o", "nu"]}, line("bendoframe sweep", "pandas", "sweep")),
        ({"cli": ["figure", "fig3", "--quick"]}, line("bendoframe figure", "pandas", "figures")),
        ({"python": "import bendoframe as bf\nbf.sweep('example:reference', {'physics.bendability': [2.0]})"},
         line("bendoframe.sweep", "pandas", "sweep")),
        ({"python": "from bendoframe import Result\nResult.load('r.npz').to_dataframe()"},
         line("Result.to_dataframe", "pandas", "sweep")),
        # a fit's worker pool is the sweep's, and needs none of the sweep extra's packages
        ({"python": "from bendoframe.studies.fit.workers import Workers\n"
                    "with Workers(2) as w:\n    assert w.map(abs, [-1, -2]) == [1, 2]"}, None),
    ],
    "pyarrow": [
        ({"python": "from bendoframe.studies.sweep import load_results"},
         line("bendoframe.studies.sweep", "pyarrow", "sweep")),
    ],
    "tqdm": [
        ({"cli": ["sweep", "example:sweep_nu", "-o", "nu"]}, line("bendoframe sweep", "tqdm", "sweep")),
        ({"cli": ["convergence", "example:reference", "--quick"]},
         line("bendoframe convergence", "tqdm", "convergence")),
        ({"python": "from bendoframe.studies.convergence import study"},
         line("bendoframe.studies.convergence.study", "tqdm", "convergence")),
        # a run's progress bar is tqdm's; without it there is no bar, and the run goes on
        ({"cli": ["run", "example:reference", "--no-save", "--set", "numerics.discretiser.degree=8"]}, None),
    ],
    "dask": [
        ({"cli": ["sweep", "example:sweep_nu", "-o", "nu", "--scheduler", "tcp://127.0.0.1:9"]},
         line("a sweep on a Dask cluster (--scheduler)", "dask[distributed]", "sweep")),
    ],
    "emcee": [
        ({"cli": [*FIT, "--posterior"]}, line("bendoframe fit --posterior", "emcee", "fit")),
        ({"python": "from bendoframe.studies.fit.posterior import sample\nsample(None, None, None, 1.0, None)"},
         line("a posterior (bendoframe fit --posterior)", "emcee", "fit")),
    ],
    "imageio_ffmpeg": [
        ({"cli": ["animate", "r.npz", "-o", "r.mp4"]},
         line("bendoframe animate to an MP4", "imageio-ffmpeg", "video", "(or write a .gif)")),
        ({"python": "from bendoframe import Result\nfrom bendoframe.results.plots.animation import animate\n"
                    "animate(Result.load('r.npz'), 'r.mp4', fps=2, duration=1)"},
         line("an MP4 animation", "imageio-ffmpeg", "video", "(or write a .gif)")),
    ],
    "pint": [
        # said once, for the first field with a unit, not once per field
        ({"cli": ["run", "lab.json", "--no-save"]},
         line("laboratory.youngs_modulus = '63 GPa'", "pint", "units", UNITS_HINT)),
        ({"cli": ["run", "train.json", "--no-save"]}, line("drops.0.volume = '2 uL'", "pint", "units", UNITS_HINT)),
        ({"python": "import json, bendoframe as bf\nbf.validate(json.load(open('lab.json')))"},
         line("laboratory.youngs_modulus = '63 GPa'", "pint", "units", UNITS_HINT)),
        # bare numbers need no pint
        ({"python": f"import bendoframe as bf\nbf.validate({{'laboratory': {LAB_BARE!r} | {{'drop_volume': 15.0}},"
                    " 'drop': {'x_plus': 0.7}})"}, None),
    ],
}


@pytest.mark.parametrize("hidden", sorted(CASES))
def test_a_missing_package_is_one_line_naming_feature_package_and_extra(hidden, work):
    cases = CASES[hidden]
    outcomes = run_checks({hidden, "distributed"} if hidden == "dask" else {hidden}, [c for c, _ in cases], work)
    for (check, expected), got in zip(cases, outcomes, strict=True):
        if "cli" in check:
            if expected is None:
                assert got["status"] == 0, (check, got["stderr"])
                continue
            assert (got["status"], got["stderr"]) == (2, f"bendoframe: {expected}\n"), check
        elif expected is None:
            assert got["raised"] is None, (check, got.get("traceback"))
        else:
            assert (got["raised"], got["message"]) == ("OptionalDependencyError", expected), check
            # what the user sees is the one error: no bare ModuleNotFoundError chained to it
            assert not got["chained"] and "ModuleNotFoundError" not in got["traceback"], got["traceback"]
            assert got["traceback"].rstrip().endswith(f"bendoframe.extras.OptionalDependencyError: {expected}")


def test_the_command_exits_2_with_the_line_and_no_traceback(work):
    """The whole program, as a user starts it: ``python -m bendoframe plot`` without matplotlib."""
    code = PRELUDE + "import runpy\nrunpy.run_module('bendoframe', run_name='__main__')\n"
    done = subprocess.run([sys.executable, "-c", code, "plot", "r.npz"], cwd=work, env=hidden_env({"matplotlib"}),
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 2
    assert done.stderr == f"bendoframe: {line('bendoframe plot', 'matplotlib', 'plots')}\n"
