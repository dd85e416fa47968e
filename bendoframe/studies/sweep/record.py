"""Running cases and reducing each result to a flat record (one row of the sweep table).

A worker runs its cases a batch at a time (:func:`run_cases`, through
:func:`~bendoframe.scenes.runner.run_scenes`), each with its own ``max_wall_s`` watchdog,
which ends that case ``failed`` and leaves the others running. A record never raises for
its case: an invalid scene, a solver failure and a case past its ``max_wall_s`` are
recorded with status ``failed`` (a result: a rerun keeps it); any other exception is a bug
in the code, recorded with status ``error``, the exception and the plugin or module it
came from (shown in the table, but run again by the next rerun, so a fixed plugin gets a
fresh result). An interrupt is not a record: it stops the sweep. Every record has the same keys.
"""

from __future__ import annotations

import datetime
import json
import math
import socket
import time
from typing import Any

from bendoframe.host.blame import culprit
from bendoframe.host.manager import load_plugins
from bendoframe.host.provenance import provenance
from bendoframe.interfaces.observer import Step, Stop
from bendoframe.interfaces.status import Status
from bendoframe.results.result import Result
from bendoframe.scenes.runner import run_scene, run_scenes
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.solver.observers import WallClock
from bendoframe.studies.sweep.cases import Case

#: The status of a record whose case raised a bug: shown in the table, run again by a rerun.
ERROR = "error"
#: The status of a case whose worker was lost (killed, a broken pool): not a result, not stored.
LOST = "lost"

#: Columns that are floats (null where undefined), in the order they are stored.
FLOAT_FIELDS = (
    "nu",
    "V_hat",
    "x_plus0",
    "t_final",
    "x_minus_final",
    "x_plus_final",
    "volume_drift",
    "min_gap",
    "min_gap_x",
    "min_gap_t",
    "touch_t",
    "touch_x",
    "solver_wall_s",
    "wall_s",
)


def t_X_column(X: float) -> str:
    """The column holding t_X: ``t_0.7`` for X = 0.7."""
    return f"t_{X:g}"


def axis_value(value: Any) -> Any:
    """A swept value as a table cell: scalars as they are, tables and lists as JSON text."""
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    return json.dumps(value, sort_keys=True)


class Watchdog(WallClock):
    """Ends a case ``failed`` once its run has taken the sweep's ``max_wall_s`` of wall time,
    counted from the start of its run (where a batch advances its runs together, the batch's
    time since they started), and only that case; ``fired`` keeps the message it ended with."""

    name = "sweep-max-wall"

    def __init__(self, limit: float) -> None:
        super().__init__(limit)
        self.fired: str | None = None

    def accepted(self, step: Step) -> Stop | None:
        if super().accepted(step) is None:
            return None
        self.fired = f"stopped after max_wall_s = {self.limit:g} s at t = {step.t:.6g}"
        return Stop(Status.FAILED, self.fired)


def _watchdog(limit: float | None) -> list[Watchdog]:
    """The watchers of a case with this ``max_wall_s`` (none without a limit)."""
    return [] if limit is None else [Watchdog(limit)]


def _finite(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _outcome(result: Result, t_X: tuple[float, ...], watchers: list[Watchdog]) -> dict[str, Any]:
    """The record's fields of a run (a watchdog that ended it: ``WallTimeExceeded``)."""
    s = result.summary()
    touched = result.status == Status.WALLS_TOUCH
    out = {
        "status": result.status.value,
        "message": result.message,
        "error": "",
        "t_final": s["t"],
        "x_minus_final": s["x_minus"],
        "x_plus_final": s["x_plus"],
        "volume_drift": _finite(s["volume_drift"]),
        "min_gap": s["min_gap"],
        "min_gap_x": s["min_gap_x"],
        "min_gap_t": s["min_gap_t"],
        # the walls_touch event ends the run, so the last sample is the touch
        "touch_t": float(result.t[-1]) if touched else None,
        "touch_x": float(result.min_gap_x[-1]) if touched else None,
        "steps": s["steps"],
        "solver_wall_s": result.wall_s,
    }
    out.update({t_X_column(X): result.t_X(X) for X in t_X})
    for watchdog in watchers:
        if watchdog.fired is not None:
            out.update(message=watchdog.fired, error="WallTimeExceeded")
    return out


def empty_outcome(t_X: tuple[float, ...]) -> dict[str, Any]:
    """The outcome fields of a case that produced no result."""
    out: dict[str, Any] = {
        k: None for k in FLOAT_FIELDS if k not in ("nu", "V_hat", "x_plus0", "wall_s")
    }
    out.update({"status": Status.FAILED.value, "message": "", "error": "", "steps": 0})
    out.update({t_X_column(X): None for X in t_X})
    return out


def _provenance(plugins) -> dict[str, Any]:
    p = provenance(plugins)
    return {
        "bendoframe_version": p["versions"].get("bendoframe"),
        "python": p["python"],
        "numpy": p["versions"].get("numpy"),
        "scipy": p["versions"].get("scipy"),
        "plugins": json.dumps(p["plugins"], sort_keys=True),
        "host": socket.gethostname(),
        "finished": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }


def run_case(case: Case, plugin_modules: tuple[str, ...] = ()) -> dict[str, Any]:
    """Validate and run one case; the record of how it went (never raises ``Exception``).

    Parameters
    ----------
    case
        The case, with its unvalidated scene mapping.
    plugin_modules
        Extra plugin modules to load (``bendoframe -p``); loaded again in each worker.
    """
    start = time.perf_counter()
    plugins = load_plugins(tuple(plugin_modules))
    record, outcome, scene = _validated(case, plugins)
    if scene is not None:
        watchers = _watchdog(case.max_wall_s)
        try:
            outcome = _outcome(run_scene(scene, watchers=watchers), case.t_X, watchers)
        except SceneError as exc:  # a scene its scheme refuses
            outcome.update(message=f"invalid scene: {exc}", error="SceneError")
        except Exception as exc:  # noqa: BLE001 - a bug in one case must not stop the sweep: recorded, not cached
            outcome.update(status=ERROR, error=type(exc).__name__,
                           message=f"internal error in {culprit(exc, plugins, plugin_modules)}: {type(exc).__name__}: {exc}")
    return _finished(record, outcome, time.perf_counter() - start, plugins)


def run_cases(cases: list[Case], plugin_modules: tuple[str, ...] = ()) -> list[dict[str, Any]]:
    """Validate and run cases as one batch (:func:`~bendoframe.scenes.runner.run_scenes`);
    each record as :func:`run_case` gives it, its ``wall_s`` its share of the batch's.

    A batch that raises (a scene its scheme refuses: the batch builds every case's system
    before any runs; or a bug in one case's plugin) is run again one case at a time, so
    that each case gets its own record and culprit.
    """
    if len(cases) == 1:
        return [run_case(cases[0], plugin_modules)]
    start = time.perf_counter()
    plugins = load_plugins(tuple(plugin_modules))
    checked = [_validated(case, plugins) for case in cases]
    runnable = [k for k, (_, _, scene) in enumerate(checked) if scene is not None]
    watchers = {k: _watchdog(cases[k].max_wall_s) for k in runnable}
    try:
        results = run_scenes([checked[k][2] for k in runnable], batch=max(1, len(runnable)),
                             watchers=[watchers[k] for k in runnable])
    except Exception:  # noqa: BLE001 - not hidden: each case runs again alone and records its own error
        return [run_case(case, plugin_modules) for case in cases]
    outcomes = [outcome for _, outcome, _ in checked]
    for k, result in zip(runnable, results):
        outcomes[k] = _outcome(result, cases[k].t_X, watchers[k])
    share = (time.perf_counter() - start) / len(cases)
    return [_finished(record, outcome, share, plugins) for (record, _, _), outcome in zip(checked, outcomes)]


def _validated(case: Case, plugins) -> tuple[dict[str, Any], dict[str, Any], Scene | None]:
    """``(record, outcome, scene)``: the case's record so far, its outcome (empty, or an
    invalid scene's) and the scene to run (``None`` when it is invalid)."""
    record: dict[str, Any] = {"case_id": case.case_id, "case_index": case.index}
    record.update({name: axis_value(v) for name, v in case.values.items()})
    record.update({"nu": None, "V_hat": None, "x_plus0": None})
    outcome = empty_outcome(case.t_X)
    try:
        scene = validate(case.scene, plugins)
    except SceneError as exc:
        outcome.update(message=f"invalid scene: {exc}", error="SceneError")
        return record, outcome, None
    record.update({"nu": scene.bendability, "V_hat": scene.volume, "x_plus0": scene.x_plus0})
    # a record keeps no wall profiles, so the run computes none
    return record, outcome, scene.model_copy(update={"run": scene.run.model_copy(update={"profiles": 0})})


def _finished(record: dict[str, Any], outcome: dict[str, Any], wall_s: float, plugins) -> dict[str, Any]:
    """The record with its outcome, wall time and provenance; an interrupted case stops the sweep."""
    if outcome["status"] == Status.INTERRUPTED.value:
        raise KeyboardInterrupt  # the integrator kept the path; a sweep does not keep half a case
    record.update(outcome)
    record["wall_s"] = wall_s
    record.update(_provenance(plugins))
    return record


def lost_record(case: Case, exc: BaseException) -> dict[str, Any]:
    """The record of a case whose worker died (the executor raised instead of returning).

    Its status is :data:`LOST`: the sweep counts it and reports it, but does not store it,
    so the next run computes the case.
    """
    record: dict[str, Any] = {"case_id": case.case_id, "case_index": case.index}
    record.update({name: axis_value(v) for name, v in case.values.items()})
    record.update({"nu": None, "V_hat": None, "x_plus0": None})
    record.update(empty_outcome(case.t_X))
    hint = ("; a script that runs a sweep needs the `if __name__ == \"__main__\":` guard"
            if type(exc).__name__ == "BrokenProcessPool" else "")
    record.update(status=LOST, error=type(exc).__name__,
                  message=f"worker lost: {type(exc).__name__}: {exc}{hint}")
    record["wall_s"] = None
    record.update(
        {k: None for k in ("bendoframe_version", "python", "numpy", "scipy", "plugins", "host")}
    )
    record["finished"] = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    return record
