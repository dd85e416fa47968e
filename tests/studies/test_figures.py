"""The paper's figures on quick grids: files written, and the physics each figure shows."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from paths import SUPPORT_PLUGINS

from bendoframe.cli import main
from bendoframe.studies.figures import Settings, fig4, small_volume
from bendoframe.studies.figures.asymptotics import small_volume_prefactor, small_volume_t_X
from bendoframe.studies.figures.fig3 import read_laboratory_points

QUICK = Settings(quick=True, jobs=1, progress=False)


def _written(made) -> None:
    assert made.png.stat().st_size > 10_000  # a drawn figure, not an empty canvas
    assert made.png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    meta = json.loads(made.meta.read_text())
    assert meta["settings"]["quick"] and meta["cases"] == len(made.table) and meta["wall_s"] > 0
    assert len(pd.read_csv(made.data)) == len(made.table)


def test_small_volume_prefactor_is_the_papers_number():
    # supplement eq. E:asy_result with X = 0.7: 6 * 0.3 / 0.7
    assert small_volume_prefactor(0.7) == pytest.approx(2.5714, abs=5e-5)
    assert small_volume_t_X(0.7, -5.0, 0.2) == pytest.approx(18 / 7, rel=1e-15)
    with pytest.raises(ValueError, match="0 < X < 1"):
        small_volume_prefactor(1.0)


def test_fig3_command_with_laboratory_points(tmp_path, capsys):
    # Two laboratory rows, in SI units, and the dimensionless numbers worked by hand from
    # the paper's definitions (B = E b^3/12, nu = L^4 gamma cos(theta)/(H0^2 B), ...).
    E, b, gap, L, w, mu, gamma, theta, V_uL, t_s = (
        63e9,
        200e-6,
        400e-6,
        20e-3,
        5e-3,
        0.1,
        0.022,
        0.0,
        15.0,
        60.0,
    )
    H0, B = gap / 2, E * b**3 / 12
    nu = L**4 * gamma / (H0**2 * B)
    V_hat = V_uL * 1e-9 / (gap * w * L)
    tau_c = mu * L**2 / (gamma * H0)
    lab = tmp_path / "lab.csv"
    header = "youngs_modulus,strip_thickness,wall_separation,length,width,viscosity,surface_tension,contact_angle,drop_volume,t_07_s,label"
    lab.write_text(
        f"{header}\n{E},{b},{gap},{L},{w},{mu},{gamma},{theta},{V_uL},{t_s},oil\n"
        f"{E},{b},{gap},{L},{w},{mu},{gamma},102.0,{V_uL},{t_s},water\n"
    )
    points = read_laboratory_points(lab)
    assert points.loc[0, "abscissa"] == pytest.approx(1 / (nu * V_hat), rel=1e-12)
    assert points.loc[0, "t_07"] == pytest.approx(t_s / tau_c, rel=1e-12)
    # non-wetting (theta > 90 deg): nu < 0 and the abscissa uses |nu|, as the paper's |gamma cos(theta)|
    assert points.loc[1, "nu"] < 0 < points.loc[1, "abscissa"]

    out = tmp_path / "figs"
    assert (
        main(
            [
                "figure",
                "fig3",
                "--quick",
                "-o",
                str(out),
                "-j",
                "1",
                "--no-progress",
                "--lab",
                str(lab),
            ]
        )
        == 0
    )
    assert "fig3: 4 cases" in capsys.readouterr().out
    data = pd.read_csv(out / "fig3.csv")
    assert (out / "fig3.png").stat().st_size > 10_000 and len(
        pd.read_csv(out / "fig3-laboratory.csv")
    ) == 2
    assert set(data["status"]) == {"reached_x1"}
    # the scheme conserves the drop volume to round-off (conservative boundary flux)
    assert data["volume_drift"].max() < 1e-9
    for _, curve in data.groupby("V_hat"):
        # the paper: t_0.7 decreases as nu grows at fixed V_hat, i.e. grows with 1/(nu V_hat)
        assert np.all(np.diff(curve.sort_values("abscissa")["t_07"].to_numpy()) > 0)


def test_fig4_quick_map_and_touching_curve(tmp_path):
    made = fig4.make(tmp_path, QUICK)
    _written(made)
    data = made.table.set_index("nu")
    assert set(data["status"]) == {"reached_x1"}
    t = data["t_07"]
    # t_0.7 decreases as |nu| increases, for wetting and non-wetting drops alike (fig. 4)
    assert t[1.0] < t[0.5] and t[-1.0] < t[-0.5]
    # At leading order in nu the motion depends on |nu| only (supplement eq. E:asy_KBC):
    # t(-nu)/t(nu) = 1 + a nu + O(nu^2), so doubling nu doubles the asymmetry; the ratio
    # is 2 (1 + O(nu V_hat)) with nu V_hat <= 0.3 here, hence the 20% band.
    asym = {n: t[-n] / t[n] - 1.0 for n in (0.5, 1.0)}
    assert asym[0.5] > 0.0  # a wetting drop is faster: the gap narrows, -nu/h grows
    assert asym[1.0] / asym[0.5] == pytest.approx(2.0, rel=0.2)
    # Non-wetting strips bend outwards: the gap narrows only in the first instants, while
    # the outward bulges at the menisci are fed by liquid from the middle of the drop
    # (volume is conserved) - a dip of ~1e-4 |nu| V_hat at t ~ 1e-5, the same on 30 and
    # 50 cells - and never again. Wetting ones (nu > 0) close the gap by several per cent.
    wet, dry = data.loc[[0.5, 1.0]], data.loc[[-1.0, -0.5]]
    assert (dry["min_gap"] > 1.0 - 1e-4).all() and (dry["min_gap_t"] < 1e-3).all()
    assert (wet["min_gap"] < 0.97).all()
    curve = made.extra["touch"].set_index("V_hat")
    runs = made.extra["touch-runs"]
    assert (curve.loc[0.4, "nu_low"], curve.loc[0.4, "nu_high"]) == (5.0, 10.0)
    touched = runs[runs["status"] == "walls_touch"]
    assert len(touched) == 1
    # a cantilever bent inwards is closest at its free end: the tips touch first
    assert touched["touch_x"].iloc[0] == pytest.approx(1.0, abs=1e-12)
    assert (tmp_path / "fig4-touch.csv").exists() and (tmp_path / "fig4-touch-runs.csv").exists()


def test_small_volume_quick_approaches_the_asymptote(tmp_path):
    made = small_volume.make(tmp_path, QUICK)
    _written(made)
    data = made.table.set_index(["nu", "V_hat"])
    assert set(data["status"]) == {"reached_x1"}
    c = small_volume_prefactor(0.7)
    for nu in (4.0, 6.0):
        err = {V: abs(data.loc[(nu, V), "nu_V_t_07"] / c - 1.0) for V in (0.1, 0.2)}
        # nu V_hat t_0.7 -> 2.5714 as V_hat -> 0 (supplement fig.): the error shrinks with V_hat
        assert err[0.1] < err[0.2]
    # For nu = 4 the deflection scale nu V_hat / 3 is ~0.13 at V_hat = 0.1, so the
    # asymptote should hold to ~10% (measured 6%; 19% at V_hat = 0.2).
    assert data.loc[(4.0, 0.1), "nu_V_t_07"] == pytest.approx(c, rel=0.1)


def test_figure_command_rejects_bad_options(tmp_path, capsys):
    assert main(["figure", "fig4", "--quick", "--lab", "x.csv", "-o", str(tmp_path)]) == 2
    assert "fig3 only" in capsys.readouterr().err
    # --resolution is the chosen scheme's, checked against the range its parameter accepts
    for options, words in [(["--resolution", "1"], "4..256 for spectral-pressure (its degree"),
                           (["--discretiser", "finite-volume", "--resolution", "4"], "8..2000 for finite-volume (its cells"),
                           (["--discretiser", "point-force", "--resolution", "4"], "point-force has no resolution"),
                           (["--resolution", "300"], "4..256")]:
        assert main(["figure", "fig3", *options, "-o", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert "--resolution" in err and words in err and len(err.strip().splitlines()) == 1, err
    bad = tmp_path / "lab.csv"
    bad.write_text("a,b\n1,2\n")
    assert main(["figure", "fig3", "--quick", "--lab", str(bad), "-o", str(tmp_path)]) == 2
    assert "nu, V_hat, t_07" in capsys.readouterr().err


def test_the_resolution_is_set_as_the_schemes_own_parameter():
    from bendoframe.studies.figures.trapping import _scene
    from bendoframe.studies.trapping.authors import NUMERICS

    fv = Settings(resolution=30, discretiser="finite-volume", rtol=1e-5)
    assert fv.numerics() == {"discretiser": {"name": "finite-volume", "cells": 30}, "rtol": 1e-5, "atol": 1e-8}
    # quick: the default scheme (named by the scene's validation) at degree 8, rtol 1e-6
    assert QUICK.numerics() == {"discretiser": {"degree": 8}, "rtol": 1e-6, "atol": 1e-9}
    assert Settings().numerics() == {}  # the scheme's defaults throughout
    assert QUICK.describe()["resolution"] == 8 and QUICK.describe()["resolution_name"] == "degree"
    # trapping runs the authors' scheme at the degree asked for, leaving their setting alone
    assert _scene(Settings(resolution=10), 1.0)["numerics"]["discretiser"] == {"name": "spectral-pressure", "degree": 10}
    assert NUMERICS["discretiser"] == {"name": "spectral-pressure", "degree": 12}


def test_figure_runs_its_sweeps_with_the_plugins_given_by_p(monkeypatch, tmp_path):
    """``bendoframe -p MODULE figure ...`` hands the module to every worker of the sweep."""

    from bendoframe.studies.figures import common

    class Seen(BaseException):
        """Stops the figure once its first sweep is asked for (past the command line's
        report of internal errors, which catches Exception)."""

    def record(spec, **options):
        raise Seen(options)

    plugin = str(SUPPORT_PLUGINS / "pinned_free.py")
    monkeypatch.setattr(common, "run_sweep", record)
    with pytest.raises(Seen) as seen:
        main(["-p", plugin, "figure", "small-volume", "--quick", "--no-progress", "-o", str(tmp_path)])
    assert seen.value.args[0]["plugin_modules"] == (plugin,)
def test_fig3_draws_seconds_only_for_points_of_one_channel():
    """t_0.7 in seconds needs one tau_c: laboratory points from one channel give it, points
    from several channels, or dimensionless ones, do not."""
    from bendoframe.studies.figures.fig3 import _one_channel

    assert _one_channel(pd.DataFrame({"tau_c_s": [7.4, 7.4]})) == 7.4
    assert _one_channel(pd.DataFrame({"tau_c_s": [7.4, 3.1]})) is None
    assert _one_channel(pd.DataFrame({"t_07": [1.0]})) is None
    assert _one_channel(None) is None
