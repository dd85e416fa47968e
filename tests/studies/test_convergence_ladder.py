"""Convergence studies that fit the scheme: each discretiser's own ladder, a wall-clock
budget, Ctrl-C keeping the finished rows, and a spectral scheme's geometric rate."""

import csv

import pytest
from paths import EXAMPLES

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.convergence import studies
from bendoframe.studies.convergence.geometric import geometric_rate
from bendoframe.studies.convergence.table import OK, SKIPPED

pytest.importorskip("tqdm")
REFERENCE = EXAMPLES / "reference.toml"


def test_the_ladder_is_the_discretisers_own():
    plugins = default_plugins()
    spectral, fv = plugins["discretiser"].get("spectral-pressure"), plugins["discretiser"].get("finite-volume")
    assert (spectral.settings.resolution, fv.settings.resolution) == ("degree", "cells")
    ladder = spectral.settings.ladder
    assert (min(ladder.resolutions), max(ladder.resolutions)) == (4, 16) and ladder.convergence == "geometric"
    assert (min(fv.settings.ladder.resolutions), max(fv.settings.ladder.resolutions)) == (25, 100)
    assert fv.settings.ladder.convergence == "algebraic"
    assert set(ladder.quick) <= set(ladder.resolutions)
    # a study given no resolutions climbs that ladder: the quick one at its tightest rtol
    # (a spent budget lists every setting without running them)
    table = studies.study(bf.load_scene(REFERENCE), quick=True, study_budget_s=1e-9, progress=False)
    assert [r.setting.resolution for r in table.rows] == list(ladder.quick)
    assert {(r.setting.resolution_name, r.setting.rtol) for r in table.rows} == {("degree", ladder.rtols[0])}


def test_ctrl_c_keeps_the_finished_rows_and_writes_the_table(tmp_path, monkeypatch, capsys):
    from bendoframe.cli.main import main

    real = studies.run_scene
    calls = {"n": 0}

    def interrupted_after_two(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(studies, "run_scene", interrupted_after_two)
    out = tmp_path / "study"
    code = main(["convergence", str(REFERENCE), "--resolutions", "4,6,8,10", "--rtol", "1e-6",
                 "--no-progress", "--out", str(out)])
    assert code == 130  # the shell's code for an interrupted command
    with open(out / "convergence.csv", newline="") as fh:
        records = list(csv.DictReader(fh))
    assert [int(r["resolution"]) for r in records] == [4, 6, 8, 10]  # every setting asked for
    assert [r["status"] for r in records] == [OK, OK, SKIPPED, SKIPPED]
    assert (out / "work_precision.png").is_file() and (out / "convergence.json").is_file()
    assert "interrupted" in capsys.readouterr().err


def test_a_spent_study_budget_stops_the_ladder_and_says_so():
    table = studies.study(bf.load_scene(REFERENCE), resolutions=[4, 6, 8], rtols=[1e-6], study_budget_s=1e-9,
                          progress=False)
    assert "budget" in table.stopped
    assert [r.status for r in table.rows] == ["timeout", SKIPPED, SKIPPED]
    assert "stopped early" in table.format()


def test_a_spectral_study_reports_digits_per_degree_not_an_order():
    table = studies.study(bf.load_scene(REFERENCE), resolutions=[4, 6, 8, 10, 12], rtols=[1e-10], progress=False)
    assert not table.series  # no algebraic orders
    [(_, rate)] = table.rates
    # The reference run's errors were measured at 3.2e-5 (N = 6), 5e-7 (N = 8), 8e-9 (N = 10),
    # about 0.9 digits per degree (docs/accuracy.md); the fit must land near that.
    assert 0.5 < rate.digits_per_unit < 1.5, rate
    assert "digits per degree" in table.format()  # the scheme's resolution is its degree


def test_the_geometric_fit_recovers_a_known_rate():
    degrees = [4, 6, 8, 10]
    errors = [3.0 * 10.0 ** (-0.8 * n) for n in degrees]
    assert geometric_rate(degrees, errors).digits_per_unit == pytest.approx(0.8, rel=1e-12)
    # errors below the floor (the integrator's) are left out of the fit
    noisy = errors + [1e-12, 2e-12]
    assert geometric_rate(degrees + [12, 14], noisy, floor=1e-10).digits_per_unit == pytest.approx(0.8)
