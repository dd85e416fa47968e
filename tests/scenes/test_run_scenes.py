"""Many scenes in batches (bf.run_scenes): each result what run_scene gives its scene."""

from __future__ import annotations

import math

import pytest

import bendoframe as bf
from bendoframe.interfaces import Status
from bendoframe.solver.observers import Progress
from bendoframe.solver.settings import GLOBAL_ERROR_PER_RTOL


def scene(nu=5.0, volume=0.3, discretiser=None, **numerics):
    return bf.validate({
        "drop": {"volume": volume, "x_plus": 0.7},
        "physics": {"bendability": nu},
        "numerics": {"discretiser": discretiser or {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6,
                     **numerics},
        "run": {"profiles": 0},
    })


FV = {"name": "finite-volume", "cells": 20}


def mixed():
    """Scenes of different nu and V, an adaptive and a fixed-degree scheme, a finite-volume
    one, one that fails (three steps allowed) and one with a Richardson estimate (~1 s in all)."""
    return [
        scene(),
        scene(nu=8.0, volume=0.2),
        scene(discretiser={"name": "spectral-pressure"}),
        scene(discretiser=FV, rtol=1e-5),
        scene(max_steps=3),
        scene(discretiser=FV, rtol=1e-5, richardson=True),
    ]


def close(a, b, scene_) -> bool:
    # two runs of one scene may take different steps (a batch advances its runs together):
    # each t_X is within GLOBAL_ERROR_PER_RTOL * rtol of the exact one, so they are within twice that
    num = scene_.numerics
    return math.isclose(a, b, rel_tol=2.0 * GLOBAL_ERROR_PER_RTOL[num.method] * num.rtol)


@pytest.mark.parametrize("batch", [1, 4, 64])
def test_each_result_is_what_run_scene_gives(batch):
    scenes = mixed()
    alone = [bf.run_scene(s) for s in scenes]
    together = bf.run_scenes(scenes, batch=batch)
    assert [r.status for r in together] == [r.status for r in alone]
    assert alone[4].status == Status.FAILED and "max_steps" in together[4].message
    for s, a, b in zip(scenes, alone, together):
        if a.status != Status.FAILED:
            assert close(b.t_X(0.7), a.t_X(0.7), s)
    assert together[5].richardson is not None and all(r.richardson is None for r in together[:5])
    assert together[5].richardson == alone[5].richardson


def test_each_scene_has_its_own_watchers():
    seen = [[], []]
    watchers = [[Progress(lambda t, a, b, k=k: seen[k].append(t))] for k in range(2)]
    results = bf.run_scenes([scene(), scene(nu=8.0, volume=0.2)], watchers=watchers)
    # a Progress watcher sees every accepted step that is not a state change
    for k, result in enumerate(results):
        assert 0 < len(seen[k]) <= result.summary()["steps"] and seen[k][-1] == pytest.approx(result.t[-1])


def test_a_refused_scene_names_its_index_and_nothing_runs():
    steps = []
    refused = scene(rtol=1e-13, atol=1e-16)  # validates; its scheme refuses atol below round-off
    with pytest.raises(bf.SceneError, match=r"^scenes\[1\]: numerics.atol"):
        bf.run_scenes([scene(), refused], watchers=[[Progress(lambda *a: steps.append(a))], []])
    assert steps == []


def test_no_scenes_no_results():
    assert bf.run_scenes([]) == []


@pytest.mark.parametrize(("kwargs", "error", "words"), [
    ({"batch": 0}, ValueError, r"batch must be a whole number in 1 <= batch \(got 0\)"),
    ({"batch": 2.0}, TypeError, r"batch must be a whole number in 1 <= batch \(got float 2.0\)"),
    ({"batch": True}, TypeError, r"batch must be a whole number"),
    ({"watchers": [[]]}, ValueError, r"watchers must hold one list of Observers per scene \(2\), not 1"),
    ({"watchers": [[], [object()]]}, TypeError, r"watchers\[1\] must be a list of Observer instances"),
    ({"watchers": "progress"}, TypeError, r"watchers must be a list of one list of Observers per scene"),
])
def test_argument_errors_are_one_line(kwargs, error, words):
    with pytest.raises(error, match=words) as info:
        bf.run_scenes([scene(), scene()], **kwargs)
    assert "\n" not in str(info.value)


def test_scenes_must_be_validated_scenes():
    with pytest.raises(TypeError, match="must be a validated Scene"):
        bf.run_scenes([scene(), {"drop": {"volume": 0.3}}])
    with pytest.raises(TypeError, match="scenes must be a list of validated Scenes"):
        bf.run_scenes(scene())


def test_an_interrupted_run_stops_the_later_batches():
    def interrupt(*_):
        raise KeyboardInterrupt  # as Ctrl-C during a step: the controller ends the run `interrupted`

    later = []
    with pytest.raises(KeyboardInterrupt):
        bf.run_scenes([scene(), scene()], batch=1,
                      watchers=[[Progress(interrupt)], [Progress(lambda *a: later.append(a))]])
    assert later == []
