"""A sweep's cases run in batches (``--batch N``) against one at a time (``--batch 1``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.cli import main
from bendoframe.solver.settings import GLOBAL_ERROR_PER_RTOL
from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep
from bendoframe.studies.sweep.cases import expand
from bendoframe.studies.sweep.local import batches
from bendoframe.studies.sweep.record import run_case, run_cases

# test_sweep.py's reference drop: 20 cells at rtol 1e-5 (Radau, the scheme's default), ~0.2 s a case
BASE = {
    "drop": {"volume": 0.3, "x_plus": 0.7},
    "physics": {"bendability": 5.0},
    "numerics": {"discretiser": {"name": "finite-volume", "cells": 20}, "rtol": 1e-5, "atol": 1e-8},
}
#: t_0.7 of a case in a batch against alone, relative: two runs of one case (a batch may
#: step its runs differently) each lie within GLOBAL_ERROR_PER_RTOL * rtol of the exact time
T_TOL = 2.0 * GLOBAL_ERROR_PER_RTOL["Radau"] * 1e-5


def spec(tmp_path, name: str, axes: dict, **kw) -> SweepSpec:
    return SweepSpec(base=BASE, axes=axes, output=tmp_path / name, **kw)


def test_a_batched_sweep_records_what_one_at_a_time_records(tmp_path):
    # two bendabilities; V_hat = 2 does not validate; 3 steps fail the run
    axes = {"physics.bendability": [-4.0, 5.0], "drop.volume": [0.2, 2.0], "numerics.max_steps": [3, 100000]}
    run_sweep(spec(tmp_path, "one", axes), jobs=1, progress=False, batch=1)
    run_sweep(spec(tmp_path, "many", axes), jobs=1, progress=False, batch=4)
    one, many = load_results(tmp_path / "one"), load_results(tmp_path / "many")
    assert list(many.columns) == list(one.columns)
    for column in ("case_id", "status", "error"):
        assert list(many[column]) == list(one[column]), column
    for column in ("nu", "V_hat", "x_plus0"):  # NaN where the scene did not validate
        np.testing.assert_array_equal(many[column].to_numpy(float), one[column].to_numpy(float))
    assert (one["error"] == "SceneError").sum() == 4 and (one["status"] == "failed").sum() == 6
    assert set(one["status"]) == {"failed", "reached_x1"}
    np.testing.assert_allclose(many["t_0.7"].to_numpy(float), one["t_0.7"].to_numpy(float), rtol=T_TOL)


def test_the_sweep_command_takes_batch(tmp_path):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text('[sweep]\noutput = "out"\n[axes]\n"physics.bendability" = [4.0, 6.0]\n'
                     '[base.drop]\nvolume = 0.3\nx_plus = 0.7\n'
                     '[base.numerics]\ndiscretiser = { name = "finite-volume", cells = 20 }\nrtol = 1e-5\natol = 1e-8\n')
    assert main(["sweep", str(sweep), "-j", "1", "--batch", "2", "--no-progress", "-o", str(tmp_path / "b2")]) == 0
    assert main(["sweep", str(sweep), "-j", "1", "--batch", "1", "--no-progress", "-o", str(tmp_path / "b1")]) == 0
    two, one = load_results(tmp_path / "b2"), load_results(tmp_path / "b1")
    assert list(two["status"]) == list(one["status"]) == ["reached_x1", "reached_x1"]
    np.testing.assert_allclose(two["t_0.7"].to_numpy(float), one["t_0.7"].to_numpy(float), rtol=T_TOL)


def test_batches_keep_every_worker_busy():
    cases = list(range(10))
    assert batches(cases, 4) == [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9]]
    assert batches(cases, 64, jobs=2) == [cases[:5], cases[5:]]  # two workers: two batches
    assert batches(cases, 1, jobs=2) == [[k] for k in cases]
    assert batches([], 64, jobs=2) == []
    sizes = [len(b) for b in batches(list(range(200)), 64, jobs=2)]
    assert sizes == [50, 50, 50, 50]  # two rounds of the two workers, even: not 64, 64, 64, 8


def test_a_case_past_its_max_wall_ends_alone_in_its_batch(tmp_path):
    timed, free = expand(spec(tmp_path, "wall", {"physics.bendability": [3.0, 5.0]}))
    timed = dataclasses.replace(timed, max_wall_s=1e-9)  # stopped at its first step
    records = run_cases([timed, free])
    assert [r["status"] for r in records] == ["failed", "reached_x1"]
    assert records[0]["error"] == "WallTimeExceeded" and "max_wall_s = 1e-09 s" in records[0]["message"]
    assert records[1]["t_0.7"] == pytest.approx(run_case(free)["t_0.7"], rel=T_TOL)


def test_a_refused_scene_in_a_batch_gets_its_own_record(tmp_path):
    # rtol 1e-13 validates but the scheme refuses it (below round-off) when the batch builds it
    cases = expand(spec(tmp_path, "refused", {"numerics.rtol": [1e-5, 1e-13], "numerics.atol": [1e-8, 1e-16]},
                        combine="zip"))
    records = run_cases(cases)
    assert [r["error"] for r in records] == ["", "SceneError"]
    assert "numerics.rtol" in records[1]["message"] and records[0]["status"] == "reached_x1"


def test_a_bug_in_a_batch_leaves_each_case_its_own_record(tmp_path, monkeypatch):
    # a batch that raises is run again one case at a time: each case gets its own record
    def broken(*args, **kwargs):
        raise RuntimeError("a bug in the batch")

    cases = expand(spec(tmp_path, "bug", {"physics.bendability": [3.0, 5.0]}))
    alone = [run_case(case) for case in cases]
    monkeypatch.setattr("bendoframe.studies.sweep.record.run_scenes", broken)
    records = run_cases(cases)
    assert [r["status"] for r in records] == ["reached_x1", "reached_x1"]
    assert [r["t_0.7"] for r in records] == [r["t_0.7"] for r in alone]  # run alone: the same arithmetic


@pytest.mark.parametrize("command", ["sweep", "figure"])
@pytest.mark.parametrize(("value", "words"), [("0", "(got 0)"), ("-3", "(got -3)")])
def test_batch_must_be_positive(command, value, words, tmp_path, capsys):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text("")  # never read: the option is refused first
    target = str(sweep) if command == "sweep" else "fig4"
    assert main([command, target, "--batch", value]) == 2
    err = capsys.readouterr().err
    assert f"--batch must be a whole number in 1 <= --batch {words}" in err and err.count("\n") == 1


@pytest.mark.parametrize("call", ["bf.sweep", "run_sweep"])
def test_batch_is_checked_before_any_case_runs(call, tmp_path):
    with pytest.raises(ValueError, match=r"^batch must be a whole number in 1 <= batch \(got 0\)$"):
        if call == "bf.sweep":
            bf.sweep(BASE, {"physics.bendability": [4.0]}, output=tmp_path / "out", batch=0)
        else:
            run_sweep(spec(tmp_path, "out", {"physics.bendability": [4.0]}), progress=False, batch=0)
    assert not (tmp_path / "out").exists()
