"""Runs of drop trains for the train figure: drops on a named support, a named scheme, reduced to
the times of their merges and departures.

Scenes do not carry trains yet, so these runs are built as the core builds any run (the model
from registered plugins, the discretiser's capabilities checked, its system integrated with
the error control a scene without a resolution would get) and farmed out to local processes,
each taking a batch of them at a time (:func:`~bendoframe.solver.batch_integrate.integrate_batch`).
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from bendoframe.interfaces.model import DropAt, Model
from bendoframe.interfaces.resolution import Resolvable
from bendoframe.solver.batch_integrate import PreparedRun, integrate_batch
from bendoframe.solver.resolution_control import ResolutionControl, gap_accuracy
from bendoframe.solver.settings import DEFAULT_BATCH, RunSettings
from bendoframe.studies.figures.common import _plugins
from bendoframe.studies.sweep.local import batches

#: Long enough for the slowest case to end by its own events: the smallest drops on a free strip
#: leave by t ~ 300, drops between clamps come to rest by t ~ 6000.
T_END = 1e5


@dataclass(frozen=True)
class Case:
    """One run: ``drops`` as (volume, x_+(0)) pairs, rear first, on ``support`` at ``bendability``,
    by the discretiser ``scheme`` at ``resolution`` and ``rtol`` (``None``: the scheme's own)."""

    support: str
    drops: tuple[tuple[float, float], ...]
    scheme: str
    resolution: int | None = None
    rtol: float | None = None
    bendability: float = 5.0


def _system(case: Case, plugins):
    """The case's model and its discretiser's system, refused with a ``ValueError`` if the
    scheme cannot carry it."""
    support = plugins["support"].get(case.support)()
    geometry, wetting = plugins["geometry"].get("parallel")(), plugins["wetting"].get("equal-angles")()
    drops = tuple(DropAt(v, x) for v, x in case.drops)
    model = Model(bendability=case.bendability, train=drops, support=support, geometry=geometry, wetting=wetting)
    scheme = plugins["discretiser"].get(case.scheme)
    name = scheme.settings.resolution
    params = scheme.Params(**{name: case.resolution}) if name and case.resolution else scheme.Params()
    discretiser = scheme(params)
    refusal = discretiser.capabilities.refusal(model, scheme.name)
    if refusal is not None:
        raise ValueError(refusal)
    return discretiser, discretiser.build(model)


def _prepared(case: Case, plugin_modules: tuple[str, ...], max_wall_s: float | None) -> PreparedRun:
    """The arguments of ``integrate`` for ``case``: its system, settings and error control."""
    discretiser, system = _system(case, _plugins(plugin_modules))
    declared = discretiser.settings
    rtol = case.rtol or declared.rtol
    atol = declared.atol if case.rtol is None else rtol * 1e-3
    adapt = isinstance(system, Resolvable) and case.resolution is None and declared.accuracy is not None
    control = ResolutionControl(declared.accuracy, gap_accuracy(declared.accuracy)) if adapt else None
    settings = RunSettings(t_end=T_END, method=declared.method, rtol=rtol, atol=atol, max_wall_s=max_wall_s)
    return system, settings, (), control


def run_batch(cases: list[Case], plugin_modules: tuple[str, ...] = (), max_wall_s: float | None = None) -> list[dict]:
    """Run ``cases`` as one batch (:func:`~bendoframe.solver.batch_integrate.integrate_batch`):
    each one's status and message, the time it ended, its merges and departures as
    ``(kind, drops, t)`` and its share of the batch's wall time (as a sweep's record: a run's
    own wall time in a batch is the batch's until it ends, so their sum would count the
    batch's time once for each case)."""
    start = time.perf_counter()
    runs = [_prepared(case, plugin_modules, max_wall_s) for case in cases]
    trajectories = integrate_batch(runs)
    share = (time.perf_counter() - start) / max(len(cases), 1)
    out = []
    for traj in trajectories:
        moves = [(d["kind"], tuple(d["drops"]), float(d["t"])) for d in traj.transitions if d["kind"] in ("merged", "left")]
        out.append({"status": traj.status.value, "message": traj.message, "t_end": float(traj.t[-1]), "events": moves,
                    "wall_s": share})
    return out


def _run_batch(args: tuple) -> list[dict]:
    return run_batch(*args)


def run_cases(cases: list[Case], jobs: int | None = None, plugin_modules: tuple[str, ...] = (),
              max_wall_s: float | None = None, batch: int = DEFAULT_BATCH) -> list[dict]:
    """Every case's outcome, in order; ``jobs`` local processes (``None``: one per CPU, 1: in
    this process), each taking ``batch`` cases at a time (fewer: :func:`~bendoframe.studies.sweep.local.batches`)."""
    work = [(chunk, plugin_modules, max_wall_s) for chunk in batches(cases, batch, jobs or os.cpu_count() or 1)]
    if jobs == 1 or len(work) <= 1:
        return [outcome for item in work for outcome in _run_batch(item)]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return [outcome for outcomes in pool.map(_run_batch, work) for outcome in outcomes]
