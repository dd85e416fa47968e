"""Convergence and work-precision studies for any registered discretiser and integrator.

``study(scene, cells=[...], rtols=[...])`` runs the scene at every combination of
discretiser, integrator, tolerance and cell count, one run at a time (so the wall times
are not distorted by runs competing for the cores), and measures each setting's error
in the quantity of interest against a Richardson-extrapolated reference. Without
``cells`` and ``rtols`` it climbs the discretiser's own ladder
(:attr:`~bendoframe.interfaces.Discretiser.ladder_cells`, ``ladder_rtols``; ``quick``:
``quick_cells`` at the tightest tolerance). A study stops cleanly, keeping the rows it
has, when its wall-clock budget ``study_budget_s`` is spent or on Ctrl-C: the table says
so (``stopped``) and lists the settings not run.

A scheme that converges geometrically (``convergence = "geometric"``, e.g.
``spectral-pressure``) is measured against its finest degree and reports its rate in
digits per degree (:mod:`.geometric`), not an algebraic order.

The reference is extrapolated from the finest three cell counts of one series - by
default the first discretiser and method at the tightest tolerance whose fine runs
succeeded - so it carries that series' temporal error: make that tolerance tight enough
that the differences between cell counts dominate (``tol_error`` in the table shows how
much the tolerance changes each value).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

from tqdm import tqdm

from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.host.provenance import provenance
from bendoframe.interfaces.status import Status
from bendoframe.scenes.runner import run_scene
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.solver.observers import Progress
from bendoframe.studies.convergence.geometric import finest_estimate, series_rates
from bendoframe.studies.convergence.quantities import Quantity, QuantityUndefined, parse_quantity
from bendoframe.studies.convergence.richardson import (
    RichardsonEstimate,
    Value,
    distance,
    magnitude,
    richardson,
    significant_digits,
    successive_orders,
)
from bendoframe.studies.convergence.settings import (
    DiscretiserSpec,
    Setting,
    discretiser_label,
    parse_discretiser,
)
from bendoframe.studies.convergence.table import (
    ERROR,
    INVALID,
    OK,
    SKIPPED,
    TIMEOUT,
    UNDEFINED,
    ConvergenceTable,
    Row,
    SeriesOrder,
)


class _OverBudget(Exception):
    """Raised from the step callback to stop a run that has used up its wall-time budget."""

    def __init__(self, t: float, steps: int) -> None:
        super().__init__(t, steps)
        self.t, self.steps = t, steps


def study(
    scene: Scene | Mapping[str, Any],
    *,
    cells: Sequence[int] | None = None,
    rtols: Sequence[float] | None = None,
    quick: bool = False,
    study_budget_s: float | None = None,
    quantity: str | Quantity = "t_X:0.7",
    discretisers: Sequence[DiscretiserSpec] | None = None,
    methods: Sequence[str] | None = None,
    atol_ratio: float | None = None,
    reference_series: tuple[DiscretiserSpec, str, float] | None = None,
    reference_cells: Sequence[int] | None = None,
    order: float | None = None,
    reference: Value | None = None,
    budget_s: float | None = None,
    repeat: int = 1,
    plugins: Plugins | None = None,
    progress: bool = True,
    on_row: Callable[[Row], None] | None = None,
) -> ConvergenceTable:
    """Refine a scene in cells and tolerance; return errors, observed orders and costs.

    Parameters
    ----------
    scene
        A validated :class:`Scene` or a scene mapping; its numerics are the defaults.
    cells
        Cell counts to run, e.g. doubling 25, 50, ..., 1600 (default: the first
        discretiser's ``ladder_cells``, or ``quick_cells`` with ``quick``).
    rtols
        Integrator relative tolerances (default: the first discretiser's
        ``ladder_rtols``; with ``quick`` only the tightest of them).
    quick
        The short ladder (see ``cells`` and ``rtols``).
    study_budget_s
        Wall-clock budget of the whole study: once spent, the run under way is stopped
        (``timeout``) and the settings left are ``skipped``, and the table says so.
    quantity
        A :class:`Quantity` or its spec: ``t_X:0.7``, ``x_plus_final``, ``touch_time``,
        ``wall_shape:T``.
    discretisers
        Registered discretiser names, ``name:key=value`` strings or mappings (default:
        the scene's). Any plugin's discretiser can be studied.
    methods
        Integrators, ``BDF`` and/or ``Radau`` (default: the scene's).
    atol_ratio
        atol = atol_ratio * rtol (default: the scene's atol / rtol).
    reference_series
        (discretiser, method, rtol) to extrapolate the reference from; default the
        first discretiser and method at the tightest tolerance that gives an estimate.
    reference_cells
        Extrapolate from these cell counts only (default: all; the finest three that
        succeeded are used). Leave out fine meshes whose values round-off has spoiled:
        the series' successive orders show where the sequence stops converging.
    order
        Extrapolate the reference with this order (the discretiser's formal order, 2
        for the finite-volume scheme) rather than the observed one, which round-off and
        the integrator's error make noisy; the observed order is still reported.
    reference
        A known value to measure errors against instead (no extrapolation).
    budget_s
        Stop a run after this much wall time and record it as ``timeout``; settings of
        the same discretiser and method with at least as many cells and at most that
        tolerance are then ``skipped``.
    repeat
        Run each setting this many times and keep the fastest wall time.
    plugins
        The registries (default: those a validated ``scene`` was validated against, else
        the installed plugins).
    progress
        Draw a tqdm progress bar on stderr.
    on_row
        Called with each finished row.

    Returns
    -------
    ConvergenceTable
        Rows for every setting (failed ones with their status and message), the reference
        with its observed order, and the observed order of every series.
    """
    plugins = plugins or (scene.plugins if isinstance(scene, Scene) else default_plugins())
    base_scene = scene if isinstance(scene, Scene) else validate(dict(scene), plugins)
    base = base_scene.model_dump(mode="json", exclude_none=True)
    qty = quantity if isinstance(quantity, Quantity) else parse_quantity(quantity)
    num = base_scene.numerics
    specs = [parse_discretiser(d) for d in (discretisers or [{"name": num.discretiser.name,
                                                               **num.discretiser.params}])]
    scheme = plugins["discretiser"].get(specs[0]["name"]) if specs[0]["name"] in plugins["discretiser"] else None
    methods = list(methods or [num.method])
    if rtols is None:
        rtols = (scheme.ladder_rtols[:1] if quick else scheme.ladder_rtols) if scheme else [num.rtol]
    if cells is None:
        cells = (scheme.quick_cells if quick else scheme.ladder_cells) if scheme else [num.cells]
    rtols = sorted(set(rtols), reverse=True)  # loose to tight
    cells = sorted({int(n) for n in cells})
    ratio = atol_ratio if atol_ratio is not None else num.atol / num.rtol
    _check(cells, rtols, ratio, repeat, budget_s)
    if study_budget_s is not None and not study_budget_s > 0.0:
        raise ValueError(f"study_budget_s must be > 0 (seconds), got {study_budget_s}")

    settings = [
        Setting(discretiser_label(spec), method, rtol, float(f"{ratio * rtol:.12g}"), n, spec)
        for spec in specs for method in methods for rtol in rtols for n in cells
    ]
    rows: list[Row] = []
    timeouts: list[Setting] = []
    stopped = ""
    deadline = None if study_budget_s is None else time.perf_counter() + study_budget_s
    bar = tqdm(total=len(settings), desc=f"convergence {qty.label}", unit="run", disable=not progress)
    try:
        for s in settings:
            if stopped:
                rows.append(Row(s, SKIPPED, f"not run: {stopped}"))
                continue
            bar.set_postfix_str(f"{s.discretiser} {s.method} rtol={s.rtol:.0e} cells={s.cells}")
            blocker = next((b for b in timeouts if _harder(s, b)), None)
            if blocker is not None:
                row = Row(s, SKIPPED, f"not run: {blocker.cells} cells at rtol={blocker.rtol:.0e} "
                                      f"already exceeded the {budget_s:g} s budget")
            else:
                left = None if deadline is None else max(deadline - time.perf_counter(), 0.0)
                run_budget = budget_s if left is None else min(left, budget_s or left)
                try:
                    row = _run_setting(s, base, qty, plugins, run_budget, repeat)
                except KeyboardInterrupt:
                    stopped = "the study was interrupted (Ctrl-C)"
                    rows.append(Row(s, SKIPPED, f"not run: {stopped}"))
                    continue
                if row.status == TIMEOUT:
                    if left is not None and run_budget == left:
                        stopped = f"the study's {study_budget_s:g} s budget was spent"
                    else:
                        timeouts.append(s)
            rows.append(row)
            bar.update(1)
            if on_row is not None:
                on_row(row)
    finally:
        bar.close()

    geometric = scheme is not None and scheme.convergence == "geometric"
    estimate = finest_estimate if geometric else _estimate
    if reference is not None:
        ref = RichardsonEstimate(None, reference, None, (), reason="given")
        ref_series = None
    else:
        usable = rows if reference_cells is None else \
            [r for r in rows if r.setting.cells in set(reference_cells)]
        ref_series, ref = _reference(usable, reference_series, specs, methods, rtols, order, estimate)
    _measure(rows, ref)
    return ConvergenceTable(
        quantity=qty.spec, label=qty.label, rows=rows, reference=ref, reference_series=ref_series,
        series=[] if geometric else _series_orders(rows), scene=base, provenance=provenance(plugins),
        budget_s=budget_s, study_budget_s=study_budget_s, stopped=stopped,
        rates=series_rates(rows, ref) if geometric else [],
    )


def _check(cells: list[int], rtols: list[float], ratio: float, repeat: int, budget_s: float | None) -> None:
    if not cells or cells[0] < 1:
        raise ValueError(f"cells must be positive integers, got {cells}")
    if not rtols or not all(0.0 < r < 1.0 for r in rtols):
        raise ValueError(f"rtols must lie in (0, 1), got {rtols}")
    if not ratio > 0.0:
        raise ValueError(f"atol_ratio must be > 0, got {ratio}")
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat}")
    if budget_s is not None and not budget_s > 0.0:
        raise ValueError(f"budget_s must be > 0 (seconds), got {budget_s}")


def _harder(s: Setting, timed_out: Setting) -> bool:
    """At least as expensive as a setting that timed out: same discretiser and method,
    no fewer cells, no looser tolerance."""
    return (s.discretiser, s.method) == (timed_out.discretiser, timed_out.method) and \
        s.cells >= timed_out.cells and s.rtol <= timed_out.rtol


def _run_setting(s: Setting, base: dict[str, Any], qty: Quantity, plugins: Plugins,
                 budget_s: float | None, repeat: int) -> Row:
    data = copy.deepcopy(base)
    data.setdefault("numerics", {}).update(
        discretiser=s.discretiser_spec, method=s.method, rtol=s.rtol, atol=s.atol, cells=s.cells,
    )
    data.setdefault("run", {}).pop("output", None)
    qty.prepare(data)
    try:
        scene = validate(data, plugins)
    except SceneError as exc:
        return Row(s, INVALID, str(exc).replace("\n", "; "))
    best: Row | None = None
    for _ in range(repeat):
        row = _run_once(s, scene, qty, budget_s)
        if not row.ok:
            return row
        if best is None or row.wall_s < best.wall_s:
            best = row
    return best


def _run_once(s: Setting, scene: Scene, qty: Quantity, budget_s: float | None) -> Row:
    start, cpu_start = time.perf_counter(), time.process_time()
    steps = 0

    def watch(t: float, x_minus: float, x_plus: float) -> None:
        nonlocal steps
        steps += 1
        if budget_s is not None and time.perf_counter() - start > budget_s:
            raise _OverBudget(t, steps)

    try:
        result = run_scene(scene, watchers=[Progress(watch)])
    except _OverBudget as over:
        spent = time.perf_counter() - start
        return Row(s, TIMEOUT, f"stopped after {spent:.1f} s > budget {budget_s:g} s, at t={over.t:.6g} "
                               f"after {over.steps} steps", wall_s=spent, total_s=spent,
                   cpu_s=time.process_time() - cpu_start)
    except SceneError as exc:  # a plugin refusing its parameters
        return Row(s, INVALID, str(exc).replace("\n", "; "))
    except (ValueError, ArithmeticError) as exc:  # a discretiser refusing the model, or blowing up
        return Row(s, ERROR, f"{type(exc).__name__}: {exc}")
    cost = {"wall_s": result.wall_s, "total_s": time.perf_counter() - start,
            "cpu_s": time.process_time() - cpu_start, "stats": dict(result.stats)}
    if result.status == Status.INTERRUPTED:  # Ctrl-C stops the study, not just this run
        raise KeyboardInterrupt
    if result.status == Status.FAILED:
        return Row(s, Status.FAILED.value, result.message, **cost)
    try:
        value = qty.extract(result)
    except QuantityUndefined as why:
        return Row(s, UNDEFINED, str(why), **cost)
    return Row(s, OK, result.status.value, value=value, summary=qty.summary(value), **cost)


def _reference(rows, chosen, specs, methods, rtols, order=None,
               estimate=None) -> tuple[tuple[str, str, float], RichardsonEstimate]:
    """The series the reference comes from, and its estimate.

    Unless chosen, the first discretiser and method at the tightest tolerance whose
    finest three cell counts give an estimate (a tight tolerance whose fine runs failed
    falls back to the next looser one); if none does, the tightest and its reason.
    ``estimate`` turns a series' rows into the estimate (default: Richardson).
    """
    _estimate_of = estimate or _estimate
    if chosen is not None:
        spec, method, rtol = chosen
        series = (discretiser_label(parse_discretiser(spec)), method, float(rtol))
        return series, _estimate_of([r for r in rows if r.setting.series == series], order)
    candidates = [(discretiser_label(specs[0]), methods[0], rtol) for rtol in sorted(rtols)]
    for series in candidates:
        found = _estimate_of([r for r in rows if r.setting.series == series], order)
        if found.limit is not None:
            return series, found
    return candidates[0], _estimate_of([r for r in rows if r.setting.series == candidates[0]], order)


def _estimate(rows: Iterable[Row], order: float | None = None) -> RichardsonEstimate:
    ok = sorted((r for r in rows if r.ok), key=lambda r: r.setting.cells)
    if not ok:
        return RichardsonEstimate(None, None, None, (), reason="no setting of the reference series succeeded")
    return richardson([1.0 / r.setting.cells for r in ok], [r.value for r in ok], order)


def _measure(rows: list[Row], ref: RichardsonEstimate) -> None:
    """Fill each successful row's error, relative error, digits and tolerance error."""
    tightest: dict[tuple[str, str, int], Row] = {}
    for r in rows:
        if r.ok:
            key = (r.setting.discretiser, r.setting.method, r.setting.cells)
            if key not in tightest or r.setting.rtol < tightest[key].setting.rtol:
                tightest[key] = r
    scale = magnitude(ref.limit) if ref.limit is not None else None
    for r in rows:
        if not r.ok:
            continue
        if ref.limit is not None:
            r.error = distance(r.value, ref.limit)
            r.relative_error = r.error / scale if scale else None
            r.digits = significant_digits(r.error, ref.limit) if scale else None
        tight = tightest[(r.setting.discretiser, r.setting.method, r.setting.cells)]
        if tight is not r:
            r.tol_error = distance(r.value, tight.value)


def _series_orders(rows: list[Row]) -> list[SeriesOrder]:
    groups: dict[tuple[str, str, float], list[Row]] = {}
    for r in rows:
        if r.ok:
            groups.setdefault(r.setting.series, []).append(r)
    out = []
    for (disc, method, rtol), members in groups.items():
        if len(members) < 3:
            continue
        members.sort(key=lambda r: r.setting.cells)
        h = [1.0 / r.setting.cells for r in members]
        q = [r.value for r in members]
        out.append(SeriesOrder(disc, method, rtol, tuple(r.setting.cells for r in members),
                               tuple(successive_orders(h, q)), richardson(h, q)))
    return out


__all__ = ["study"]
