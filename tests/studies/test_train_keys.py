"""Sweeps and fits reach a drop of a train by the same dotted keys as ``--set`` (``drops.1.x_plus``)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.cli import main
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit.errors import FitInputError
from bendoframe.studies.fit.fit_track import fit_track, make_model
from bendoframe.studies.fit.model_track import fit_mapping
from bendoframe.studies.fit.synthetic import synthetic_track, write_track
from bendoframe.studies.fit.workers import Workers
from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep

PLUGINS = default_plugins()
TWO = bf.load_scene("example:two_drops").model_dump(mode="json", exclude_none=True)
#: One drop written as a train: the reference drop, V_hat = 0.3 from x_+(0) = 0.7.
ONE = {"drops": [{"volume": 0.3, "x_plus": 0.7}], "physics": {"bendability": 5.0}}
NOISE = 0.002  # of L, as in tests/studies/test_fit.py
TIMES = np.linspace(0.1, 0.95, 25)


def test_a_sweep_moves_one_drop_of_the_train(tmp_path):
    spec = SweepSpec(base=TWO, axes={"drops.1.x_plus": [0.75, 0.9]}, output=tmp_path / "out")
    outcome = run_sweep(spec, jobs=1, progress=False)
    assert outcome.statuses == {"reached_x1": 2}
    table = load_results(outcome.directory).sort_values("drops.1.x_plus")
    assert list(table["x_plus0"]) == [0.75, 0.9]  # the front drop's start
    np.testing.assert_allclose(table["V_hat"], 0.4, rtol=1e-15)  # all the liquid
    for x_plus, t07 in zip(table["x_plus0"], table["t_0.7"]):  # each case is the run of its scene
        # the sweep runs its cases together: the single run's to round-off (measured 5e-15)
        assert t07 == pytest.approx(bf.run(TWO, {"drops.1.x_plus": x_plus}).t_X(0.7), rel=1e-10)


def test_a_fit_frees_the_volume_of_a_drop_of_a_train(rng):
    """V_hat of the one drop of ``ONE``, fitted back from a noisy track of the truth (0.3)
    within two standard errors (as tests/studies/test_fit.py fits nu)."""
    mapping = fit_mapping(ONE, bf.validate(ONE))
    track = synthetic_track(mapping, TIMES, noise=NOISE, rng=rng)
    model = make_model(track, {**mapping, "drops": [{"volume": 0.25, "x_plus": 0.7}]},
                       [("drops.0.volume", 0.1, 0.5)], PLUGINS)
    assert model.free[0].initial == 0.25
    fitted = fit_track(model, Workers(1), starts=1, profile=False)
    value, se = fitted.best.x[0], fitted.uncertainty.standard_errors[0]
    assert abs(value - 0.3) < 2 * se and se < 0.02  # and informative, not vacuous


def test_a_fit_checks_a_drops_free_key_and_bounds_against_the_train():
    mapping = fit_mapping(TWO, bf.validate(TWO))
    track = synthetic_track(mapping, TIMES[:5])
    model = make_model(track, mapping, [("drops.1.x_plus", 0.7, 0.9)], PLUGINS)
    assert model.free[0].initial == 0.75
    with pytest.raises(FitInputError, match=r"drops\.1\.x_plus: the bound 0\.5 is not allowed: drops\.1\.x_plus"):
        make_model(track, mapping, [("drops.1.x_plus", 0.5, 0.9)], PLUGINS)  # overlaps drop 0
    with pytest.raises(FitInputError, match="drops.2"):
        make_model(track, mapping, [("drops.2.volume", 0.1, 0.3)], PLUGINS)


def test_the_fit_command_takes_a_drops_key(rng, tmp_path, capsys):
    (tmp_path / "one.json").write_text(json.dumps(ONE))
    mapping = fit_mapping(ONE, bf.validate(ONE))
    write_track(synthetic_track(mapping, TIMES, noise=NOISE, rng=rng), tmp_path / "track.csv")
    assert main(["fit", str(tmp_path / "one.json"), str(tmp_path / "track.csv"), "--free", "drops.0.volume=0.1:0.5",
                 "--set", "drops.0.volume=0.25", "--json", "-j", "1", "--starts", "1", "--no-profile"]) == 0
    (fitted,) = json.loads(capsys.readouterr().out)["tracks"]
    value, se = fitted["values"]["drops.0.volume"], fitted["standard_errors"]["drops.0.volume"]
    assert abs(value - 0.3) < 2 * se
