"""Convergence and work-precision studies for any registered discretiser and integrator.

``study(scene, resolutions=[...], rtols=[...])`` runs the scene at every combination of
discretiser, integrator, tolerance and resolution, one run at a time (so the wall times
are not distorted by runs competing for the cores), and measures each setting's error
in the quantity of interest against a Richardson-extrapolated reference. The resolution
is the scheme's own parameter, whatever it is called
(:attr:`~bendoframe.interfaces.Discretiser.settings` names it: ``degree`` for
spectral-pressure, ``cells`` for finite volume), set in each setting's scene as
``numerics.discretiser.<name>``; a scheme without one (point-force) is refused. Without
``resolutions`` and ``rtols`` a study climbs the first discretiser's own ladder
(``settings.ladder``: its ``resolutions`` at its ``rtols``; ``quick``: the ``quick``
resolutions at the tightest tolerance). A study stops cleanly, keeping the rows it has,
when its wall-clock budget ``study_budget_s`` is spent or on Ctrl-C: the table says so
(``stopped``) and lists the settings not run.

A scheme whose ladder converges geometrically (``convergence = "geometric"``, e.g.
``spectral-pressure``) is measured against its finest resolution and reports its rate in
digits per unit of resolution (:mod:`.geometric`), not an algebraic order.

The reference is extrapolated from the finest three resolutions of one series - by
default the first discretiser and method at the tightest tolerance whose fine runs
succeeded - so it carries that series' temporal error: make that tolerance tight enough
that the differences between resolutions dominate (``tol_error`` in the table shows how
much the tolerance changes each value).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from bendoframe.extras import needs
from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.host.provenance import provenance
from bendoframe.interfaces.discretiser import Discretiser
from bendoframe.interfaces.status import Status
from bendoframe.scenes.dotted import set_dotted
from bendoframe.scenes.plugin_spec import PluginSpec
from bendoframe.scenes.runner import run_scene
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.solver.observers import Progress
from bendoframe.studies.convergence.geometric import finest_estimate, series_rates
from bendoframe.studies.convergence.quantities import Quantity, QuantityUndefined, parse_quantity
from bendoframe.studies.convergence.reference import (
    choose_reference,
    measure,
    richardson_estimate,
    series_orders,
)
from bendoframe.studies.convergence.richardson import RichardsonEstimate, Value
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
)

with needs("bendoframe.studies.convergence.study", "convergence"):
    from tqdm import tqdm


class _OverBudget(Exception):
    """Raised from the step callback to stop a run that has used up its wall-time budget."""

    def __init__(self, t: float, steps: int) -> None:
        super().__init__(t, steps)
        self.t, self.steps = t, steps


def study(
    scene: Scene | Mapping[str, Any],
    *,
    resolutions: Sequence[int] | None = None,
    rtols: Sequence[float] | None = None,
    quick: bool = False,
    study_budget_s: float | None = None,
    quantity: str | Quantity = "t_X:0.7",
    discretisers: Sequence[DiscretiserSpec] | None = None,
    methods: Sequence[str] | None = None,
    atol_ratio: float | None = None,
    reference_series: tuple[DiscretiserSpec, str, float] | None = None,
    reference_resolutions: Sequence[int] | None = None,
    order: float | None = None,
    reference: Value | None = None,
    budget_s: float | None = None,
    repeat: int = 1,
    plugins: Plugins | None = None,
    progress: bool = True,
    on_row: Callable[[Row], None] | None = None,
) -> ConvergenceTable:
    """Refine a scene in resolution and tolerance; return errors, observed orders and costs.

    Parameters
    ----------
    scene
        A validated :class:`Scene` or a scene mapping; its numerics are the defaults.
    resolutions
        Values of the scheme's resolution parameter to run (cells for finite volume, e.g.
        doubling 25, 50, ..., 1600; the degree for spectral-pressure). Default: the first
        discretiser's ladder, ``settings.ladder.resolutions`` (``quick``: ``ladder.quick``).
    rtols
        Integrator relative tolerances (default: the first discretiser's
        ``settings.ladder.rtols``; with ``quick`` only the tightest of them).
    quick
        The short ladder (see ``resolutions`` and ``rtols``).
    study_budget_s
        Wall-clock budget of the whole study: once spent, the run under way is stopped
        (``timeout``) and the settings left are ``skipped``, and the table says so.
    quantity
        A :class:`Quantity` or its spec: ``t_X:0.7``, ``x_plus_final``, ``touch_time``,
        ``wall_shape:T``.
    discretisers
        Registered discretiser names, ``name:key=value`` strings or mappings (default:
        the scene's). Any plugin's discretiser with a resolution can be studied; the study
        sets the resolution itself, so a spec may not give it.
    methods
        Integrators, ``BDF`` and/or ``Radau`` (default: the scene's).
    atol_ratio
        atol = atol_ratio * rtol (default: the scene's atol / rtol).
    reference_series
        (discretiser, method, rtol) to extrapolate the reference from; default the
        first discretiser and method at the tightest tolerance that gives an estimate.
    reference_resolutions
        Extrapolate from these resolutions only (default: all; the finest three that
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
        the same discretiser and method at no coarser a resolution and at most that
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

    Raises
    ------
    ValueError
        For arguments out of range, and for a discretiser without a resolution to refine
        (point-force), or one whose spec gives the resolution the study sets.
    """
    plugins = plugins or (scene.plugins if isinstance(scene, Scene) else default_plugins())
    base_scene = scene if isinstance(scene, Scene) else validate(dict(scene), plugins)
    qty = quantity if isinstance(quantity, Quantity) else parse_quantity(quantity)
    num = base_scene.numerics
    schemes = _schemes(discretisers, num.discretiser, plugins)
    specs = [spec for spec, _ in schemes]
    ladder = schemes[0][1].settings.ladder
    methods = list(methods or [num.method])
    if rtols is None:
        rtols = ladder.rtols[:1] if quick else ladder.rtols
    if resolutions is None:
        resolutions = ladder.quick if quick else ladder.resolutions
    rtols = sorted(set(rtols), reverse=True)  # loose to tight
    resolutions = sorted({int(n) for n in resolutions})
    ratio = atol_ratio if atol_ratio is not None else num.atol / num.rtol
    _check(resolutions, rtols, ratio, repeat, budget_s, study_budget_s)

    settings = [
        Setting(discretiser_label(spec), method, rtol, float(f"{ratio * rtol:.12g}"), n,
                scheme.settings.resolution, spec)
        for spec, scheme in schemes for method in methods for rtol in rtols for n in resolutions
    ]
    base = base_scene.model_dump(mode="json", exclude_none=True)
    runner = _SettingRunner(base, qty, plugins, repeat)
    rows, stopped = _run_all(settings, runner, budget_s, study_budget_s, progress, on_row)

    geometric = ladder.convergence == "geometric"
    if reference is not None:
        ref_series, ref = None, RichardsonEstimate(None, reference, None, (), reason="given")
    else:
        usable = rows if reference_resolutions is None else \
            [r for r in rows if r.setting.resolution in set(reference_resolutions)]
        ref_series, ref = choose_reference(usable, reference_series, specs, methods, rtols, order,
                                           finest_estimate if geometric else richardson_estimate)
    measure(rows, ref)
    return ConvergenceTable(
        quantity=qty.spec, label=qty.label, rows=rows, reference=ref, reference_series=ref_series,
        series=[] if geometric else series_orders(rows), scene=base, provenance=provenance(plugins),
        budget_s=budget_s, study_budget_s=study_budget_s, stopped=stopped,
        rates=series_rates(rows, ref) if geometric else [],
    )


def _schemes(discretisers: Sequence[DiscretiserSpec] | None, own: PluginSpec,
             plugins: Plugins) -> list[tuple[dict[str, Any], type[Discretiser]]]:
    """Each discretiser to study, as its spec without the resolution (which each setting
    sets), with its class. The default is the scene's own discretiser, whose resolution
    the study replaces as it would a given one."""
    given = discretisers is not None
    specs = [parse_discretiser(d) for d in discretisers] if given else [{"name": own.name, **own.params}]
    out = []
    for spec in specs:
        scheme = plugins["discretiser"].get(spec["name"])  # UnknownPluginError names the registered ones
        name = scheme.settings.resolution
        if name is None:
            raise ValueError(f"discretiser {spec['name']!r} has no resolution to refine: a convergence "
                             "study needs a scheme with one (spectral-pressure's degree, finite-volume's cells)")
        if given and name in spec:
            raise ValueError(f"discretiser {discretiser_label(spec)!r}: the study sets its {name} itself "
                             "(resolutions=..., --resolutions)")
        out.append(({k: v for k, v in spec.items() if k != name}, scheme))
    return out


def _check(resolutions: list[int], rtols: list[float], ratio: float, repeat: int,
           budget_s: float | None, study_budget_s: float | None) -> None:
    """``ValueError`` naming the first argument out of range."""
    if not resolutions or resolutions[0] < 1:
        raise ValueError(f"resolutions must be positive integers, got {resolutions}")
    if not rtols or not all(0.0 < r < 1.0 for r in rtols):
        raise ValueError(f"rtols must lie in (0, 1), got {rtols}")
    if not ratio > 0.0:
        raise ValueError(f"atol_ratio must be > 0, got {ratio}")
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat}")
    if budget_s is not None and not budget_s > 0.0:
        raise ValueError(f"budget_s must be > 0 (seconds), got {budget_s}")
    if study_budget_s is not None and not study_budget_s > 0.0:
        raise ValueError(f"study_budget_s must be > 0 (seconds), got {study_budget_s}")


def _run_all(settings: list[Setting], runner: _SettingRunner, budget_s: float | None,
             study_budget_s: float | None, progress: bool,
             on_row: Callable[[Row], None] | None) -> tuple[list[Row], str]:
    """Run the settings in order, a row for each: (the rows, why the study stopped early or "").

    A setting at least as hard as one that exceeded ``budget_s`` is skipped; once the
    study's own budget is spent, or on Ctrl-C, every setting left is.
    """
    rows: list[Row] = []
    timeouts: list[Setting] = []
    stopped = ""
    deadline = None if study_budget_s is None else time.perf_counter() + study_budget_s
    bar = tqdm(total=len(settings), desc=f"convergence {runner.quantity.label}", unit="run",
               disable=not progress)
    try:
        for s in settings:
            if stopped:
                rows.append(Row(s, SKIPPED, f"not run: {stopped}"))
                continue
            bar.set_postfix_str(f"{s.discretiser} {s.method} rtol={s.rtol:.0e} {s.resolution_label}")
            blocker = next((b for b in timeouts if _harder(s, b)), None)
            if blocker is not None:
                row = Row(s, SKIPPED, f"not run: {blocker.resolution_label} at rtol={blocker.rtol:.0e} "
                                      f"already exceeded the {budget_s:g} s budget")
            else:
                left = None if deadline is None else max(deadline - time.perf_counter(), 0.0)
                run_budget = budget_s if left is None else min(left, budget_s or left)
                try:
                    row = runner.run(s, run_budget)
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
    return rows, stopped


def _harder(s: Setting, timed_out: Setting) -> bool:
    """At least as expensive as a setting that timed out: same discretiser and method,
    no coarser resolution, no looser tolerance."""
    return (s.discretiser, s.method) == (timed_out.discretiser, timed_out.method) and \
        s.resolution >= timed_out.resolution and s.rtol <= timed_out.rtol


class _SettingRunner:
    """Runs one setting of a study: the base scene at the setting's discretiser, resolution,
    integrator and tolerances, ``repeat`` times (the fastest is kept)."""

    def __init__(self, base: dict[str, Any], quantity: Quantity, plugins: Plugins, repeat: int) -> None:
        self.base, self.quantity, self.plugins, self.repeat = base, quantity, plugins, repeat

    def scene_data(self, s: Setting) -> dict[str, Any]:
        """The scene mapping of ``s``: the resolution as ``numerics.discretiser.<name>``."""
        data = copy.deepcopy(self.base)
        data.setdefault("numerics", {}).update(
            discretiser=dict(s.discretiser_spec), method=s.method, rtol=s.rtol, atol=s.atol,
        )
        set_dotted(data, f"numerics.discretiser.{s.resolution_name}", s.resolution)
        data.setdefault("run", {}).pop("output", None)
        return self.quantity.prepare(data)

    def run(self, s: Setting, budget_s: float | None) -> Row:
        """The row of ``s``: its value and cost, or why it has none."""
        try:
            scene = validate(self.scene_data(s), self.plugins)
        except SceneError as exc:
            return Row(s, INVALID, str(exc).replace("\n", "; "))
        best: Row | None = None
        for _ in range(self.repeat):
            row = _run_once(s, scene, self.quantity, budget_s)
            if not row.ok:
                return row
            if best is None or row.wall_s < best.wall_s:
                best = row
        return best


def _run_once(s: Setting, scene: Scene, qty: Quantity, budget_s: float | None) -> Row:
    """One run of ``s``'s validated scene: its row, or a ``timeout`` past ``budget_s`` seconds."""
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


__all__ = ["study"]
