"""Whole runs of the paper's model: direction, the rigid limit, volume, results on disk."""


import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import load_plugins
from bendoframe.results.result import Result

QUICK = {"discretiser": {"name": "finite-volume", "cells": 24}, "rtol": 1e-6, "atol": 1e-9}  # the paper's scheme


def run(nu, volume=0.3, x_plus=0.7, t_end=50.0, cells=24, discretiser=None, **numerics):
    scheme = {**QUICK["discretiser"], **(discretiser or {}), "cells": cells}
    return bf.run_scene(bf.validate({
        "drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu},
        "numerics": {**QUICK, "discretiser": scheme, **numerics}, "run": {"t_end": t_end},
    }))


@pytest.mark.parametrize("nu", [5.0, -5.0])
def test_both_signs_reach_the_free_end(nu):
    result = run(nu)
    assert result.status == bf.Status.REACHED_X1
    assert result.x_plus[-1] == pytest.approx(1.0, abs=1e-12)
    assert result.t_X(0.7) > 0


def test_rigid_walls_keep_the_drop_in_place():
    with np.errstate(divide="raise", invalid="raise"):  # no 0/0, no x/0 anywhere
        result = run(0.0, t_end=10.0)
    # no pressure, no motion: the drop is at rest from the start, and the run says so
    assert result.status == bf.Status.EQUILIBRIUM
    np.testing.assert_array_equal(result.x_plus, 0.7)
    np.testing.assert_array_equal(result.x_minus, result.x_minus[0])
    assert result.t_X(0.7) is None
    assert result.min_gap.min() == 1.0


def test_rigid_walls_in_a_taper_are_refused():
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 0.0},
                         "channel": {"geometry": {"name": "linear-taper", "alpha": 0.1}}})
    with pytest.raises(bf.SceneError, match="parallel channel"):
        bf.build_model(scene)


def test_conservative_flux_keeps_volume_to_round_off_and_paper_flux_leaks():
    conservative = run(5.0, cells=40, discretiser={"boundary_flux": "conservative"})
    paper = run(5.0, cells=40)  # the default: the supplement's face average
    # zero boundary flux: dz * sum(U) is a linear invariant that BDF keeps up to round-off in
    # the Newton updates; 1e-10 leaves room for ~1e3 steps of accumulated round-off.
    assert conservative.volume_drift < 1e-10
    # the supplement's face average leaks at O(dz^2); measurably more, still small
    assert 10 * conservative.volume_drift < paper.volume_drift < 1e-2
    # the two flux treatments differ at O(dz^2) in t_0.7 (40 cells: dz^2 ~ 6e-4)
    assert paper.t_X(0.7) == pytest.approx(conservative.t_X(0.7), rel=2e-2)


def test_volume_drift_at_100_cells_meets_the_issue_bound():
    result = run(5.0, cells=100, rtol=1e-6, discretiser={"boundary_flux": "conservative"})
    assert result.status == bf.Status.REACHED_X1
    assert result.volume_drift < 1e-6
    # The supplement's face average leaks O(dz^2): 2.0e-5 at 80 cells at rtol 1e-6
    # (test_numbers_unchanged), so ~1.3e-5 here; 3e-5 allows for the n^-3 part.
    assert 1e-6 < run(5.0, cells=100, rtol=1e-6).volume_drift < 3e-5


def test_t_X_from_a_crossing_matches_a_closed_form_path():
    # x_+(t) = 6X0 / (6 - a X0 t), the small-drop law, sampled on a coarse grid
    a, x0 = 1.5, 0.5
    t_hit = 6 * (1 - x0) / (a * x0)  # x_+ = 1
    t = np.linspace(0.0, t_hit, 40)
    x = 6 * x0 / (6 - a * x0 * t)
    dx = a * x**2 / 6
    zeros = np.zeros_like(t)
    result = Result(t=t, x_minus=x - 0.1, x_plus=x, dx_minus=dx, dx_plus=dx, volume=1 + zeros, min_gap=1 + zeros,
                    min_gap_x=zeros, min_gap_deflection=zeros, resolution=zeros + np.nan, rate_error=zeros + np.nan, gap_error=zeros + np.nan,
                    drop_x_minus=(x - 0.1)[:, None], drop_x_plus=x[:, None], drop_dx_minus=dx[:, None], drop_dx_plus=dx[:, None],
                    drop_volume=1 + zeros[:, None],
                    profile_t=np.empty(0), profile_x=np.empty(0),
                    profile_h=np.empty((0, 0)), status=bf.Status.REACHED_X1)
    exact = 6 * (1 - 0.7) / (a * 0.7)
    # cubic Hermite between samples: error ~ (dt^4 / 384) max|x''''|, well below 1e-6 here
    assert result.t_X(0.7) == pytest.approx(exact, rel=1e-6)
    assert result.t_X(0.5) == pytest.approx(t_hit, rel=1e-12)  # started at X: from t = 0
    assert result.t_X(0.3) is None  # never crossed upward


def test_result_round_trips_through_its_file(tmp_path):
    result = bf.run_scene(bf.validate({
        "drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
        "numerics": QUICK, "run": {"t_end": 50.0, "profiles": 5, "profile_points": 11},
    }))
    path = result.save(tmp_path / "deep" / "r.npz")
    loaded = Result.load(path)
    assert loaded.status == result.status
    np.testing.assert_array_equal(loaded.x_plus, result.x_plus)
    assert loaded.t_X(0.7) == result.t_X(0.7)
    assert loaded.scene == result.scene
    assert loaded.provenance["plugins"]["discretiser:finite-volume"]["distribution"] == "bendoframe"
    assert loaded.provenance["versions"]["scipy"]
    # profiles only at times the run reached: t = 0 and the sample times before the end
    assert loaded.profile_h.shape == (len(loaded.profile_t), 11)
    np.testing.assert_allclose(loaded.profile_h[0], 1.0)  # h(x, 0) = 1: the flat initial wall
    assert not list(tmp_path.rglob("*.tmp"))


def test_failed_integration_reports_why_and_keeps_what_it_computed():
    plugins = load_plugins((str(SUPPORT_PLUGINS / "broken_wetting.py"),))
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7},
                         "physics": {"bendability": 5.0, "wetting": "breaks-down"},
                         "numerics": QUICK, "run": {"t_end": 1.0}}, plugins)
    result = bf.run_scene(scene)
    assert result.status == bf.Status.FAILED
    assert "t=" in result.message  # says when
    assert result.t[-1] <= 0.0101  # the path up to the breakdown is kept, and is finite
    assert len(result.t) > 1 and np.isfinite(result.x_plus).all()
