"""Checks of observers: a short reference run watched by the observer finishes, takes the same
path as without it, and leaves a value that ``json.dumps`` writes (the result file holds it)."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import numpy as np

from bendoframe.interfaces import Observer, Status
from bendoframe.testing.params import instance
from bendoframe.testing.runs import Run, Runs, reference_model

#: The arrays two runs must share, bit for bit, to be the same run.
PATH = ("t", "x_minus", "x_plus", "volume")


def _watched(cls: type[Observer], params: dict[str, Any] | None, runs: Runs) -> list[tuple[Run, Run]]:
    """(watched, unwatched) short reference runs on every installed scheme."""
    model = reference_model(runs.plugins)
    pairs = []
    for scheme in runs.schemes(model, "the reference drop"):
        watched = runs.run(scheme, model, "watched", observers=lambda: [instance(cls, params)])
        pairs.append((watched, runs.run(scheme, model, "unwatched")))
    return pairs


def check_finishes(cls: type[Observer], params: dict[str, Any] | None, runs: Runs) -> None:
    """The watched run reaches its end time (an observer that stops a run changes it)."""
    for watched, _ in _watched(cls, params, runs):
        assert watched.traj.status is Status.T_END, (
            f"expected the watched run to reach its end time; {watched.describe()}")


def check_json(cls: type[Observer], params: dict[str, Any] | None, runs: Runs) -> None:
    """``value()`` after the run is JSON (it goes into the result file and ``run --json``)."""
    for watched, _ in _watched(cls, params, runs):
        value = watched.observers[0].value()
        try:
            json.dumps(value)
        except (TypeError, ValueError) as exc:
            raise AssertionError(
                f"expected value() to be JSON (numbers, strings, lists, dicts, None); "
                f"json.dumps refused {value!r:.200}: {exc}") from None


def check_unchanged(cls: type[Observer], params: dict[str, Any] | None, runs: Runs) -> None:
    """The watched run is the unwatched one, bit for bit: an observer only watches (it must
    not write into the state it is handed or stop the run)."""
    for watched, alone in _watched(cls, params, runs):
        assert watched.traj.status is alone.traj.status, (
            f"expected the run to end as without the observer ({alone.describe()}); "
            f"{watched.describe()}")
        for name in PATH:
            a, b = getattr(watched.traj, name), getattr(alone.traj, name)
            assert a.shape == b.shape and np.array_equal(a, b), (
                f"expected the same path as without the observer; {name} differs "
                f"({a.size} against {b.size} states, last {a[-1]:.10g} against {b[-1]:.10g}) "
                f"on {watched.scheme.label}")


def observer_checks(cls: type[Observer], params: dict[str, Any] | None, runs: Runs,
                    **options: Any) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of an observer: short reference runs with and without it."""
    return [
        ("finishes_the_reference_run", lambda: check_finishes(cls, params, runs)),
        ("gives_a_json_value", lambda: check_json(cls, params, runs)),
        ("does_not_change_the_run", lambda: check_unchanged(cls, params, runs)),
    ]
