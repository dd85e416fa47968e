"""The plugin guide's own package (``docs/examples/guide_plugins``), written from the guide alone
and installed as a user would: a free/clamped and a pinned/pinned support and an observer.

Its code is the guide's code (checked here block for block); pip installs it into a temporary
target (:mod:`plugin_packages`), its generated conformance suite passes there, and bendoframe
runs its scenes through the entry point alone.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from paths import DOCS, GUIDE_PLUGINS
from plugin_packages import install, run

MODULES = ("supports.py", "largest_deflection.py", "__init__.py")


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict[str, str]:
    return install(GUIDE_PLUGINS, tmp_path_factory.mktemp("guide"))


def run_json(scene: str, installed: dict[str, str], cwd: Path, *overrides: str) -> dict:
    path = Path(installed["BENDOFRAME_EXAMPLE"]) / scene
    sets = [arg for o in overrides for arg in ("--set", o)]
    out = run(["-m", "bendoframe.cli", "run", str(path), "--json", *sets], installed, cwd)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.parametrize("module", MODULES)
def test_the_package_is_the_guides_code(module: str) -> None:
    """Each module of the package is one ``python`` block of the guide, as it stands."""
    guide = (DOCS / "plugin_guide.md").read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", guide, flags=re.MULTILINE | re.DOTALL)
    source = (GUIDE_PLUGINS / "bendoframe_guide_plugins" / module).read_text()
    assert source in blocks, f"bendoframe_guide_plugins/{module} is not a block of plugin_guide.md"


def test_its_generated_conformance_suite_passes(installed, tmp_path) -> None:
    """One test id per standard check for each of its three plugins, all passing."""
    tests = Path(installed["BENDOFRAME_EXAMPLE"]) / "tests"
    out = run(["-m", "pytest", "-q", "-rA", "-p", "no:cacheprovider", str(tests)], installed, tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    passed = {line.rsplit("::", 1)[-1] for line in out.stdout.splitlines() if line.startswith("PASSED")}
    for check in ("free-clamped-leaves_by_a_free_end", "pinned-pinned-comes_to_rest_where_no_end_is_free",
                  "largest-deflection-does_not_change_the_run"):
        assert f"test_conforms[{check}]" in passed


def test_the_free_clamped_run_mirrors_the_papers(installed, tmp_path) -> None:
    """The reversed strip with the mirrored drop (0.3 < x < 0.6) is the paper's reference run
    (0.4 < x < 0.7) turned end for end: it leaves at x = 0 at the same t_0.7.

    Both run at rtol 1e-8, atol 1e-11. At the default rtol 1e-5 the integrator's error weights
    each meniscus by |x|, which the mirror changes (x_+ near 1 against x_- near 0), so the two
    paths differ by their tolerance: 3.5e-8 in t_0.7. At 1e-8 they agree to 8e-11.
    """
    tight = ("numerics.rtol=1e-8", "numerics.atol=1e-11")
    reversed_ = run_json("free_clamped.toml", installed, tmp_path, *tight)
    paper = run_json("free_clamped.toml", installed, tmp_path, *tight, "channel.support=clamped-free",
                     "drop.x_plus=0.7")
    assert paper["status"] == "reached_x1" and reversed_["status"] == "reached_x0"
    assert abs(reversed_["t_07"] - paper["t_07"]) <= 1e-8


def test_between_pins_the_drop_comes_to_rest_at_the_centre(installed, tmp_path) -> None:
    summary = run_json("pinned_pinned.toml", installed, tmp_path)
    assert summary["status"] == "equilibrium"
    # the strip is symmetric about x = 1/2; the rest speed 1e-7 leaves the drop within 1e-4
    assert 0.5 * (summary["x_minus"] + summary["x_plus"]) == pytest.approx(0.5, abs=1e-4)


def test_the_observers_value_is_in_the_json_summary(installed, tmp_path) -> None:
    """``run.observers = ["largest-deflection"]``: its value under "observers" in ``--json``."""
    summary = run_json("free_clamped.toml", installed, tmp_path)
    found = summary["observers"]["largest-deflection"]
    # the wetting drop closes the walls behind it; at the free end x = 0 the half-gap has fallen
    # from 1 to 0.249 by the time the drop leaves (t = 0.972, the end of the run)
    assert found["x"] == 0.0 and found["t"] == summary["t"]
    # w = h - h0 with h0 = 1, the parallel channel: the same evaluation, to round-off
    assert found["deflection"] == pytest.approx(1.0 - found["h"], abs=1e-14)
    assert found["h"] == pytest.approx(0.249, abs=1e-3)
