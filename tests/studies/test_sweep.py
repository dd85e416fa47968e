"""Sweeps: case expansion, failure records, resume after an interrupt, local vs Dask runs."""

from __future__ import annotations

import json
import math
import os
import re
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from paths import EXAMPLES

import bendoframe as bf
from bendoframe.cli import main
from bendoframe.studies.sweep import (
    SweepError,
    SweepSpec,
    expand,
    load_results,
    load_sweep,
    run_sweep,
    sweep_from_mapping,
)
from bendoframe.studies.sweep.store import SweepStore, atomic_write_bytes

# A coarse but converged-enough reference drop: 20 cells, rtol 1e-5 (each case ~1 s).
BASE = {
    "drop": {"volume": 0.3, "x_plus": 0.7},
    "physics": {"bendability": 5.0},
    "numerics": {"discretiser": {"name": "finite-volume", "cells": 20}, "rtol": 1e-5, "atol": 1e-8},
}
# Columns that legitimately differ between two runs of the same case.
VOLATILE = ["wall_s", "solver_wall_s", "finished", "host"]


def spec(tmp_path: Path, axes: dict, **kw) -> SweepSpec:
    return SweepSpec(base=BASE, axes=axes, output=tmp_path / kw.pop("name", "out"), **kw)


# -- the sweep file and its cases ----------------------------------------------------------


@settings(max_examples=40)  # no simulation here: cheap examples, so more of them
@given(st.lists(st.integers(1, 4), min_size=1, max_size=3))
def test_product_has_every_combination_once_and_ids_ignore_axis_order(lengths):
    keys = ["physics.bendability", "drop.volume", "numerics.discretiser.cells"][: len(lengths)]
    axes = {
        k: [float(i + 1) if k != "numerics.discretiser.cells" else 20 + i for i in range(n)]
        for k, n in zip(keys, lengths)
    }
    cases = expand(SweepSpec(base=BASE, axes=axes))
    assert len(cases) == math.prod(lengths)
    assert len({c.case_id for c in cases}) == len(cases)
    assert {tuple(sorted(c.values.items())) for c in cases} == {
        tuple(sorted(c.values.items()))
        for c in expand(SweepSpec(base=BASE, axes=dict(reversed(axes.items()))))
    }
    reordered = {c.case_id for c in expand(SweepSpec(base=BASE, axes=dict(reversed(axes.items()))))}
    assert reordered == {c.case_id for c in cases}


def test_zip_pairs_axes_and_case_ids_follow_the_base_scene():
    axes = {"physics.bendability": [1.0, 2.0, 3.0], "drop.volume": [0.1, 0.2, 0.3]}
    cases = expand(SweepSpec(base=BASE, axes=axes, combine="zip"))
    assert [(c.values["physics.bendability"], c.values["drop.volume"]) for c in cases] == [
        (1.0, 0.1),
        (2.0, 0.2),
        (3.0, 0.3),
    ]
    assert cases[1].scene["drop"] == {"volume": 0.2, "x_plus": 0.7}
    other = expand(SweepSpec(base={**BASE, "run": {"t_end": 5.0}}, axes=axes, combine="zip"))
    assert not {c.case_id for c in cases} & {c.case_id for c in other}


def test_ranges_expand_like_numpy_and_bad_files_name_the_field(tmp_path):
    data = {
        "sweep": {"base": "reference.toml"},
        "axes": {
            "physics": {"bendability": {"start": 1, "stop": 8, "num": 4, "scale": "log"}},
            "drop.volume": {"start": 0.1, "stop": 0.4, "num": 4},
        },
    }
    s = sweep_from_mapping(data, EXAMPLES)
    np.testing.assert_allclose(s.axes["physics.bendability"], [1.0, 2.0, 4.0, 8.0], rtol=1e-15)
    np.testing.assert_allclose(s.axes["drop.volume"], np.linspace(0.1, 0.4, 4), rtol=0)
    bad = [
        (
            {"axes": {"drop.volume": {"start": 0, "stop": 1, "num": 3, "scale": "log"}}},
            r"axis 'drop.volume'.*log",
        ),
        ({"axes": {"drop.volume": []}}, r"axis 'drop.volume'"),
        ({"sweep": {"base": "reference.toml", "t_X": [1.5]}}, r"sweep.t_X"),
        (
            {
                "sweep": {"base": "reference.toml", "combine": "zip"},
                "axes": {"drop.volume": [0.1], "physics.bendability": [1.0, 2.0]},
            },
            r"equal length",
        ),
        ({"sweep": {"base": "missing.toml"}}, r"sweep.base: cannot read"),
        ({"sweep": {}}, r"give the base scene once"),
        ({"axs": {}}, r"unknown sections \['axs'\]"),
    ]
    for change, pattern in bad:
        mapping = {"sweep": {"base": "reference.toml"}, "axes": {"drop.volume": [0.1]}, **change}
        with pytest.raises(SweepError, match=pattern):
            sweep_from_mapping(mapping, EXAMPLES)


def test_the_example_sweep_file_validates():
    s = load_sweep(EXAMPLES / "sweep_nu.toml")
    cases = expand(s)
    assert [c.values["physics.bendability"] for c in cases] == [1.0, 2.0, 4.0, 6.0, 8.0, 10.0]
    assert s.output == Path("sweep_nu") and s.t_X == [0.7, 0.8]
    for case in cases:  # every case is a valid scene
        bf.validate(case.scene)
    # by its packaged name, its base is found beside it (as `bendoframe sweep example:sweep_nu`)
    assert load_sweep("example:sweep_nu") == s


# -- running: failures, resume, atomic files -----------------------------------------------


def test_failed_and_short_cases_are_recorded_and_the_sweep_goes_on(tmp_path):
    s = spec(tmp_path, {"drop.volume": [0.3, 2.0], "run.t_end": [1e-3, 1e3]})
    outcome = run_sweep(s, jobs=1, progress=False)
    table = load_results(s.output).set_index(["drop.volume", "run.t_end"])
    assert outcome.ran == 4 and dict(outcome.statuses) == {
        "failed": 2,
        "t_end": 1,
        "reached_x1": 1,
    }
    for t_end in (1e-3, 1e3):  # V_hat = 2 > 1: rejected by the scene, recorded, not raised
        row = table.loc[(2.0, t_end)]
        assert row["status"] == "failed" and row["error"] == "SceneError"
        assert "drop.volume" in row["message"] and math.isnan(row["nu"])
    short = table.loc[(0.3, 1e-3)]
    # t_end ends the run exactly at the requested time, before the drop gets anywhere
    assert short["status"] == "t_end" and short["t_final"] == pytest.approx(1e-3, rel=1e-12)
    assert math.isnan(short["t_0.7"])
    full = table.loc[(0.3, 1e3)]
    direct = bf.run_scene(bf.validate({**BASE, "run": {"t_end": 1e3}}))
    # the record is the run, reduced: same deterministic computation in this process
    assert full["t_0.7"] == direct.t_X(0.7) and full["x_plus_final"] == pytest.approx(
        1.0, abs=1e-12
    )
    # the supplement's meniscus-face fluxes leak volume at O(dz^2) (docs/stability.md):
    # 3.2e-4 at these 20 cells, within the scheme's declared 0.5 dz^2 = 1.25e-3
    assert 0.0 < full["volume_drift"] < 0.5 / 20**2
    assert full["nu"] == 5.0 and full["V_hat"] == 0.3 and full["x_plus0"] == 0.7
    assert full["bendoframe_version"] == bf.__version__ and "finite-volume" in full["plugins"]


def _no_temporaries(directory: Path) -> bool:
    return not [p for p in directory.rglob("*") if p.name.endswith(".tmp")]


def test_an_interrupted_sweep_resumes_running_only_what_is_missing(tmp_path):
    s = spec(tmp_path, {"physics.bendability": [4.0, 5.0, 6.0]})

    def interrupt(record):
        raise KeyboardInterrupt  # Ctrl-C just after the first case was stored

    with pytest.raises(KeyboardInterrupt):
        run_sweep(s, jobs=1, progress=False, on_record=interrupt)
    store = SweepStore(s.output)
    parts = sorted(store.parts.glob("*.json"))
    assert len(parts) == 1 and _no_temporaries(s.output)
    assert len(load_results(s.output)) == 1  # the table is consolidated even on interrupt
    first = parts[0].read_bytes(), parts[0].stat().st_mtime_ns

    again = run_sweep(s, jobs=1, progress=False)
    assert (again.ran, again.skipped) == (2, 1)
    assert (parts[0].read_bytes(), parts[0].stat().st_mtime_ns) == first  # never rewritten

    lost = max(store.parts.glob("*.json"))
    lost.unlink()
    assert (run_sweep(s, jobs=1, progress=False).ran, len(list(store.parts.glob("*.json")))) == (
        1,
        3,
    )

    grown = s.model_copy(update={"axes": {"physics.bendability": [4.0, 5.0, 6.0, 7.0]}})
    outcome = run_sweep(grown, jobs=1, progress=False)
    assert (outcome.ran, outcome.skipped) == (1, 3)
    table = load_results(s.output)
    assert list(table["physics.bendability"]) == [4.0, 5.0, 6.0, 7.0]
    assert list(table["case_index"]) == [0, 1, 2, 3]
    # the paper: t_0.7 decreases as the bendability increases (fig. 4, fixed V_hat)
    assert np.all(np.diff(table["t_0.7"].to_numpy()) < 0)


def test_an_interrupt_stops_the_worker_processes_at_once(tmp_path):
    # One case fails validation at once; the other two would run for minutes (100 cells,
    # rtol 1e-10). Ctrl-C after the first record must not wait for them. One case per
    # task (batch 1): a batch hands over its records when all its cases are done.
    s = spec(tmp_path, {"drop.volume": [2.0, 0.2, 0.25]})
    s = s.model_copy(update={"set": ["numerics.discretiser.cells=100", "numerics.rtol=1e-10"]})

    def interrupt(record):
        raise KeyboardInterrupt

    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        run_sweep(s, jobs=2, progress=False, on_record=interrupt, batch=1)

    def managers():  # the pool's thread, which waits for its workers before it ends
        return [t for t in threading.enumerate() if type(t).__name__ == "_ExecutorManagerThread"]

    while managers() and time.perf_counter() - start < 30:
        time.sleep(0.1)
    assert not managers(), "the pool still waits for a running case"
    assert [
        r["status"]
        for r in map(json.loads, map(Path.read_text, SweepStore(s.output).parts.glob("*")))
    ] == ["failed"]


def test_atomic_writes_leave_the_old_file_or_the_new_one(tmp_path, monkeypatch):
    target = tmp_path / "part.json"
    atomic_write_bytes(target, b"old")

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_bytes(target, b"new and longer")
    assert target.read_bytes() == b"old" and _no_temporaries(tmp_path)


def test_retry_failed_runs_failed_cases_again(tmp_path):
    s = spec(tmp_path, {"drop.volume": [0.3, 2.0]}, max_wall_s=1e-9)  # every run is stopped at once
    first = run_sweep(s, jobs=1, progress=False)
    table = load_results(s.output).set_index("drop.volume")
    assert dict(first.statuses) == {"failed": 2}
    assert (
        table.loc[0.3, "error"] == "WallTimeExceeded" and "max_wall_s" in table.loc[0.3, "message"]
    )
    assert run_sweep(s, jobs=1, progress=False).ran == 0
    assert run_sweep(s, jobs=1, progress=False, retry_failed=True).ran == 2


# -- local processes against a Dask cluster -------------------------------------------------


def test_local_processes_and_a_dask_cluster_give_the_same_records(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    axes = {"physics.bendability": [4.0, 6.0], "drop.volume": [0.25, 0.35]}
    local = spec(tmp_path, axes, name="local")
    remote = spec(tmp_path, axes, name="dask")
    run_sweep(local, jobs=2, progress=False)
    # a one-worker cluster on the loopback interface, reached over TCP as a real one is
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        outcome = run_sweep(remote, scheduler=cluster.scheduler_address, progress=False)
    assert outcome.ran == 4
    a = load_results(local.output).drop(columns=VOLATILE)
    b = load_results(remote.output).drop(columns=VOLATILE)
    assert list(a["status"]) == ["reached_x1"] * 4
    # same inputs through the same deterministic code: equal to round-off (exactly, in practice)
    pd.testing.assert_frame_equal(a, b, check_exact=False, rtol=1e-12)


# -- the command line -----------------------------------------------------------------------


def test_the_sweep_command_runs_resumes_and_rejects_bad_files(tmp_path, capsys):
    (tmp_path / "scene.toml").write_text(
        "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n"
        "[numerics]\ndiscretiser = { name = \"finite-volume\", cells = 20 }\nrtol = 1e-5\natol = 1e-8\n"
    )
    (tmp_path / "nu.toml").write_text(
        '[sweep]\nbase = "scene.toml"\nt_X = [0.7, 0.9]\n[axes]\n"physics.bendability" = [5.0, 7.0]\n'
    )
    args = [
        "sweep",
        str(tmp_path / "nu.toml"),
        "-o",
        str(tmp_path / "out"),
        "-j",
        "1",
        "--no-progress",
    ]
    assert main(args) == 0
    assert re.search(r"2 cases: 2 run, 0 already done \(reached_x1 2\)", capsys.readouterr().out)
    assert main(args) == 0
    assert "0 run, 2 already done" in capsys.readouterr().out
    table = load_results(tmp_path / "out")
    # t_X is the time from X to the end, so the last 10% takes less than the last 30%
    assert np.all(table["t_0.9"] < table["t_0.7"])
    (tmp_path / "bad.toml").write_text(
        '[sweep]\nbase = "scene.toml"\ncombine = "grid"\n[axes]\nx = [1]\n'
    )
    assert main(["sweep", str(tmp_path / "bad.toml")]) == 2
    assert "sweep.combine" in capsys.readouterr().err


@pytest.mark.parametrize(("axes", "overrides", "says"), [
    ({"physics.bendabilty": [1.0, 2.0]}, [], "physics.bendabilty: Extra inputs"),
    ({"drop.nope": [1.0]}, [], "'drop.nope' names no scene field"),
    ({"numerics.discretiser.nope": [1]}, [], "no parameter 'nope'"),
    ({"physics.bendability": [2.0]}, ["drop.volume="], "set drop.volume"),
    ({"physics.bendability": [2.0]}, ["drop.volume=-1"], "set drop.volume"),
])
def test_an_axis_naming_no_field_or_a_refused_override_is_refused_before_any_case(tmp_path, axes, overrides,
                                                                                  says):
    """Either would fail every case: not a sweep of failed cases with exit 0; nothing runs,
    nothing is written. (A value out of range fails its own case only, below and in
    test_failed_and_short_cases_are_recorded_and_the_sweep_goes_on.)"""
    with pytest.raises(SweepError, match=re.escape(says)):
        run_sweep(spec(tmp_path, axes, set=overrides), jobs=1, progress=False)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("axes", [{"drop.x_plus": [0.5, 0.9], "drop.volume": [0.6]},
                                  {"drop.volume": [0.3, "a"]}])
def test_a_value_wrong_in_some_cases_is_left_to_those_cases(tmp_path, axes):
    """x_-(0) = x_+(0) - V_hat < 0 at (0.6, 0.5) but not at (0.6, 0.9); "a" for a volume:
    the case is recorded as failed with the scene's message and the sweep runs the others."""
    outcome = run_sweep(spec(tmp_path, axes, set=["run.t_end=0.01"]), jobs=1, progress=False)
    assert outcome.ran == 2 and outcome.statuses["failed"] == 1
