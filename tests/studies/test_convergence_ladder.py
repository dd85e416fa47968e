"""Convergence studies that fit the scheme: each discretiser's own ladder, a wall-clock
budget, Ctrl-C keeping the finished rows, and a spectral scheme's geometric rate."""

from pathlib import Path

import pytest

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.convergence import studies
from bendoframe.studies.convergence.geometric import geometric_rate
from bendoframe.studies.convergence.table import OK, SKIPPED
from paths import EXAMPLES

pytest.importorskip("tqdm")
REFERENCE = EXAMPLES / "reference.toml"


def test_the_ladder_is_the_discretisers_own():
    plugins = default_plugins()
    spectral, fv = plugins["discretiser"].get("spectral-pressure"), plugins["discretiser"].get("finite-volume")
    assert (min(spectral.ladder_cells), max(spectral.ladder_cells)) == (4, 16)
    assert (min(fv.ladder_cells), max(fv.ladder_cells)) == (25, 100)
    assert set(spectral.quick_cells) <= set(spectral.ladder_cells)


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
    code = main(["convergence", str(REFERENCE), "--cells", "4,6,8,10", "--rtol", "1e-6",
                 "--no-progress", "--out", str(out)])
    assert code == 130  # the shell's code for an interrupted command
    csv = (out / "convergence.csv").read_text().splitlines()
    assert len(csv) == 1 + 4  # header and every setting asked for
    statuses = [line.split(",")[5] for line in csv[1:]]
    assert statuses == [OK, OK, SKIPPED, SKIPPED]
    assert (out / "work_precision.png").is_file() and (out / "convergence.json").is_file()
    assert "interrupted" in capsys.readouterr().err


def test_a_spent_study_budget_stops_the_ladder_and_says_so():
    table = studies.study(bf.load_scene(REFERENCE), cells=[4, 6, 8], rtols=[1e-6], study_budget_s=1e-9,
                          progress=False)
    assert "budget" in table.stopped
    assert [r.status for r in table.rows] == ["timeout", SKIPPED, SKIPPED]
    assert "stopped early" in table.format()


def test_a_spectral_study_reports_digits_per_degree_not_an_order():
    table = studies.study(bf.load_scene(REFERENCE), cells=[4, 6, 8, 10, 12], rtols=[1e-10], progress=False)
    assert not table.series  # no algebraic orders
    [(_, rate)] = table.rates
    # The reference run's errors were measured at 3.2e-5 (N = 6), 5e-7 (N = 8), 8e-9 (N = 10),
    # about 0.9 digits per degree (docs/accuracy.md); the fit must land near that.
    assert 0.5 < rate.digits_per_degree < 1.5, rate
    assert "digits per degree" in table.format()


def test_the_geometric_fit_recovers_a_known_rate():
    degrees = [4, 6, 8, 10]
    errors = [3.0 * 10.0 ** (-0.8 * n) for n in degrees]
    assert geometric_rate(degrees, errors).digits_per_degree == pytest.approx(0.8, rel=1e-12)
    # errors below the floor (the integrator's) are left out of the fit
    noisy = errors + [1e-12, 2e-12]
    assert geometric_rate(degrees + [12, 14], noisy, floor=1e-10).digits_per_degree == pytest.approx(0.8)
