"""Where a run ends comes from the model, not from the support: a drop leaves by whichever end
lets it go, and comes to rest where none does.

Independent checks: the mirror image x -> 1 - x of the paper's strip (free at x = 0, clamped
at x = 1) must give the paper's run mirrored, t_0.7 measured from the end the drop reaches;
pinned at both ends, the strip is symmetric about x = 1/2, so a drop settles at the centre.
"""

from __future__ import annotations

import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import load_plugins
from bendoframe.results.result_view import on_path

PLUGINS = load_plugins((str(SUPPORT_PLUGINS / "end_supports.py"),))
#: Tight enough that each run's own integration error (20-40 rtol in t) is far below the
#: 1e-8 the mirror is checked to. At the default rtol 1e-5 the two runs differ by 3.5e-8:
#: the error control weights each meniscus by |x|, which the mirror changes, so the two runs
#: take different steps (each still within its 1e-6 of the continuum).
TIGHT = {"rtol": 1e-8, "atol": 1e-11}


def run(support, volume, x_plus, nu=5.0, numerics=None, t_end=1000.0):
    return bf.run_scene(bf.validate({
        "channel": {"support": support}, "drop": {"volume": volume, "x_plus": x_plus},
        "physics": {"bendability": nu}, "numerics": numerics or {}, "run": {"t_end": t_end},
    }, PLUGINS))


@pytest.mark.parametrize("nu", [5.0, -3.0])
def test_the_mirrored_strip_gives_the_mirrored_run(nu):
    paper = run("clamped-free", 0.3, 0.7, nu, TIGHT)
    mirror = run("free-clamped", 0.3, 0.6, nu, TIGHT)  # x_-(0) = 1 - 0.7, x_+(0) = 1 - 0.4
    assert paper.status is bf.Status.REACHED_X1 and mirror.status is bf.Status.REACHED_X0
    assert (paper.end, mirror.end) == (1, 0)
    assert mirror.t_X(0.7) == pytest.approx(paper.t_X(0.7), abs=1e-8)
    assert mirror.summary()["t_07"] == mirror.t_X(0.7)
    # the whole path, mirrored: x_+ of one is 1 - x_- of the other at the same time, each read
    # between its steps on the cubic through its recorded states and speeds (the runs take
    # different steps); measured 2e-9
    t = np.linspace(0.0, min(paper.t[-1], mirror.t[-1]), 50)
    front = [on_path(s, paper.t, paper.x_plus, paper.dx_plus) for s in t]
    back = [1.0 - on_path(s, mirror.t, mirror.x_minus, mirror.dx_minus) for s in t]
    assert np.max(np.abs(np.subtract(front, back))) < 1e-7
    assert mirror.volume_drift < 1e-12


def test_t_x_of_a_run_that_left_by_x0_is_measured_from_that_end():
    """Started away from X, t_X is measured from the last crossing of the way out, as for x = 1."""
    paper = run("clamped-free", 0.2, 0.5, 5.0, TIGHT)
    mirror = run("free-clamped", 0.2, 0.7, 5.0, TIGHT)
    for X in (0.6, 0.8):
        assert mirror.t_X(X) == pytest.approx(paper.t_X(X), abs=1e-8)


def test_a_drop_pinned_at_both_ends_comes_to_rest_at_the_centre():
    result = run("pinned-pinned", 0.2, 0.8, 5.0, t_end=1e4)
    assert result.status is bf.Status.EQUILIBRIUM, result.message
    assert abs(0.5 * (result.x_minus[-1] + result.x_plus[-1]) - 0.5) < 1e-3
    assert result.t_X(0.7) is None and result.end is None
    assert result.volume_drift < 1e-12


def test_the_paper_strip_still_ends_at_x1_for_both_signs():
    for nu in (5.0, -5.0):
        result = run("clamped-free", 0.3, 0.7, nu)
        assert result.status is bf.Status.REACHED_X1 and result.message == "x_+ reached the end x = 1"
