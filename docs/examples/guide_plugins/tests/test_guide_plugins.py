"""Tests of the guide's plugins: the standard checks, one test per check, then their physics.

Run with ``python -m pytest tests`` once the package is installed (``pip install -e .``).
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_guide_plugins.largest_deflection import LargestDeflection
from bendoframe_guide_plugins.supports import FreeClamped, PinnedPinned

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.testing import parametrize_with_checks, point_load_deflection, self_compliance

S = np.linspace(0.05, 0.95, 19)


@parametrize_with_checks([FreeClamped, PinnedPinned, LargestDeflection])
def test_conforms(plugin, check):
    check()


def test_is_discovered_through_its_entry_point() -> None:
    plugins = default_plugins()
    assert plugins["support"].get("free-clamped") is FreeClamped
    assert plugins["support"].get("pinned-pinned") is PinnedPinned
    assert plugins["observer"].get("largest-deflection") is LargestDeflection
    assert plugins["observer"].provider("largest-deflection").distribution == "bendoframe-guide-plugins"


def test_free_clamped_is_the_papers_strip_mirrored() -> None:
    """G(x; s) of the reversed strip is the clamped/free one at 1 - x, 1 - s (exact cubics)."""
    clamped_free = default_plugins()["support"].create("clamped-free").conditions()
    x = np.linspace(0.0, 1.0, 11)
    for s in S:
        mine = point_load_deflection(FreeClamped().conditions(), s, x)
        assert np.allclose(mine, point_load_deflection(clamped_free, 1.0 - s, 1.0 - x), atol=1e-13)


def test_pinned_pinned_self_compliance_peaks_at_the_centre() -> None:
    """G(s, s) = s^2 (1 - s)^2 / 3, the simply supported beam's s^2 (L - s)^2 / (3 B L)."""
    assert np.allclose(self_compliance(PinnedPinned().conditions(), S), S**2 * (1 - S) ** 2 / 3, atol=1e-14)


def run(support: str, x_plus: float) -> bf.Result:
    scene = {
        "channel": {"support": support},
        "drop": {"volume": 0.3, "x_plus": x_plus},
        "physics": {"bendability": 5.0},
        "run": {"observers": ["largest-deflection"]},
    }
    return bf.run_scene(bf.validate(scene))


def test_the_largest_deflection_of_a_leaving_drop_is_at_the_free_end_as_it_leaves() -> None:
    """The walls close behind the wetting drop until it leaves: the largest deflection is the
    last wall's, at the free end x = 0, at the end of the run."""
    result = run("free-clamped", 0.6)
    assert result.status.value == "reached_x0"
    found = result.observers["largest-deflection"]
    last = result.profile_h[-1]
    assert found["t"] == result.t[-1] and found["x"] == 0.0
    # w = h - h0 with h0 = 1 (the parallel channel), read from the same last wall
    assert found["deflection"] == pytest.approx(np.max(np.abs(last - 1.0)), abs=1e-12)


def test_between_pins_the_drop_settles_at_the_centre() -> None:
    result = run("pinned-pinned", 0.7)
    assert result.status.value == "equilibrium"
    # V_hat = 0.3 rests centred: the mirror symmetry of the strip, to the rest speed's 1e-7
    assert 0.5 * (result.x_minus[-1] + result.x_plus[-1]) == pytest.approx(0.5, abs=1e-4)
    assert result.observers["largest-deflection"]["x"] == pytest.approx(0.5, abs=0.02)  # the centre, to the grid
