"""Convergence and work-precision studies for any registered discretiser and integrator.

``study(scene, cells=[...], rtols=[...])`` runs the scene at every combination of
discretiser, integrator, tolerance and cell count, one run at a time (so the wall times
are not distorted by runs competing for the cores), and measures each setting's error
in the quantity of interest against a Richardson-extrapolated reference.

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

from ..plugin_manager import Plugins, default_plugins
from ..provenance import provenance
from ..runner import run_scene
from ..scene import Scene
from ..scene_io import SceneError, validate
from ..status import Status
from .quantities import Quantity, QuantityUndefined, parse_quantity
from .richardson import (
    RichardsonEstimate,
    Value,
    distance,
    magnitude,
    richardson,
    significant_digits,
    successive_orders,
)
from .settings import DiscretiserSpec, Setting, discretiser_label, parse_discretiser
from .table import (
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
    cells: Sequence[int] = (25, 50, 100, 200),
    rtols: Sequence[float] | None = None,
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
        Cell counts to run, e.g. doubling 25, 50, ..., 1600.
    rtols
        Integrator relative tolerances (default: the scene's).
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
        The registries (default: the installed plugins).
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
    plugins = plugins or default_plugins()
    base_scene = scene if isinstance(scene, Scene) else validate(dict(scene), plugins)
    base = base_scene.model_dump(mode="json", exclude_none=True)
    qty = quantity if isinstance(quantity, Quantity) else parse_quantity(quantity)
    num = base_scene.numerics
    specs = [parse_discretiser(d) for d in (discretisers or [{"name": num.discretiser.name,
                                                               **num.discretiser.params}])]
    methods = list(methods or [num.method])
    rtols = sorted(set(rtols or [num.rtol]), reverse=True)  # loose to tight
    cells = sorted({int(n) for n in cells})
    ratio = atol_ratio if atol_ratio is not None else num.atol / num.rtol
    _check(cells, rtols, ratio, repeat, budget_s)

    settings = [
        Setting(discretiser_label(spec), method, rtol, float(f"{ratio * rtol:.12g}"), n, spec)
        for spec in specs for method in methods for rtol in rtols for n in cells
    ]
    rows: list[Row] = []
    timeouts: list[Setting] = []
    bar = tqdm(total=len(settings), desc=f"convergence {qty.label}", unit="run", disable=not progress)
    try:
        for s in settings:
            bar.set_postfix_str(f"{s.discretiser} {s.method} rtol={s.rtol:.0e} cells={s.cells}")
            blocker = next((b for b in timeouts if _harder(s, b)), None)
            if blocker is not None:
                row = Row(s, SKIPPED, f"not run: {blocker.cells} cells at rtol={blocker.rtol:.0e} "
                                      f"already exceeded the {budget_s:g} s budget")
            else:
                row = _run_setting(s, base, qty, plugins, budget_s, repeat)
                if row.status == TIMEOUT:
                    timeouts.append(s)
            rows.append(row)
            bar.update(1)
            if on_row is not None:
                on_row(row)
    finally:
        bar.close()

    if reference is not None:
        ref = RichardsonEstimate(None, reference, None, (), reason="given")
        ref_series = None
    else:
        usable = rows if reference_cells is None else \
            [r for r in rows if r.setting.cells in set(reference_cells)]
        ref_series, ref = _reference(usable, reference_series, specs, methods, rtols, order)
    _measure(rows, ref)
    return ConvergenceTable(
        quantity=qty.spec, label=qty.label, rows=rows, reference=ref, reference_series=ref_series,
        series=_series_orders(rows), scene=base, provenance=provenance(plugins), budget_s=budget_s,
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
        row = _run_once(s, scene, qty, plugins, budget_s)
        if not row.ok:
            return row
        if best is None or row.wall_s < best.wall_s:
            best = row
    return best


def _run_once(s: Setting, scene: Scene, qty: Quantity, plugins: Plugins, budget_s: float | None) -> Row:
    start, cpu_start = time.perf_counter(), time.process_time()
    steps = 0

    def watch(t: float) -> None:
        nonlocal steps
        steps += 1
        if budget_s is not None and time.perf_counter() - start > budget_s:
            raise _OverBudget(t, steps)

    try:
        result = run_scene(scene, plugins, on_step=watch)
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
    if result.status == Status.FAILED:
        return Row(s, Status.FAILED.value, result.message, **cost)
    try:
        value = qty.extract(result)
    except QuantityUndefined as why:
        return Row(s, UNDEFINED, str(why), **cost)
    return Row(s, OK, result.status.value, value=value, summary=qty.summary(value), **cost)


def _reference(rows, chosen, specs, methods, rtols, order=None) -> tuple[tuple[str, str, float], RichardsonEstimate]:
    """The series the reference comes from, and its estimate.

    Unless chosen, the first discretiser and method at the tightest tolerance whose
    finest three cell counts give an estimate (a tight tolerance whose fine runs failed
    falls back to the next looser one); if none does, the tightest and its reason.
    """
    if chosen is not None:
        spec, method, rtol = chosen
        series = (discretiser_label(parse_discretiser(spec)), method, float(rtol))
        return series, _estimate([r for r in rows if r.setting.series == series], order)
    candidates = [(discretiser_label(specs[0]), methods[0], rtol) for rtol in sorted(rtols)]
    for series in candidates:
        estimate = _estimate([r for r in rows if r.setting.series == series], order)
        if estimate.limit is not None:
            return series, estimate
    return candidates[0], _estimate([r for r in rows if r.setting.series == candidates[0]], order)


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
