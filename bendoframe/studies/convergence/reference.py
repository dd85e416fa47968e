"""The reference a convergence study measures against, and what each row is measured as.

The reference comes from one series (a discretiser and integrator at one tolerance):
Richardson's extrapolation of its finest three resolutions (:func:`richardson_estimate`)
or, for a scheme that converges geometrically, its finest resolution
(:func:`~bendoframe.studies.convergence.geometric.finest_estimate`). Each successful row
then gets its error, relative error and significant digits against that reference, and
its ``tol_error``, the distance to the same resolution at the tightest tolerance.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

from bendoframe.studies.convergence.richardson import (
    RichardsonEstimate,
    distance,
    magnitude,
    richardson,
    significant_digits,
    successive_orders,
)
from bendoframe.studies.convergence.settings import (
    DiscretiserSpec,
    discretiser_label,
    parse_discretiser,
)
from bendoframe.studies.convergence.table import Row, SeriesOrder

#: How a series' rows become its estimate of the exact value: (rows, assumed order) -> estimate.
Estimate = Callable[[Iterable[Row], float | None], RichardsonEstimate]


def choose_reference(
    rows: list[Row],
    chosen: tuple[DiscretiserSpec, str, float] | None,
    specs: Sequence[dict],
    methods: Sequence[str],
    rtols: Sequence[float],
    order: float | None = None,
    estimate: Estimate | None = None,
) -> tuple[tuple[str, str, float], RichardsonEstimate]:
    """The series the reference comes from, and its estimate.

    Unless chosen, the first discretiser and method at the tightest tolerance whose
    finest three resolutions give an estimate (a tight tolerance whose fine runs failed
    falls back to the next looser one); if none does, the tightest and its reason.
    ``estimate`` turns a series' rows into the estimate (default: Richardson).
    """
    _estimate_of = estimate or richardson_estimate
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


def richardson_estimate(rows: Iterable[Row], order: float | None = None) -> RichardsonEstimate:
    """Richardson's estimate from a series' rows, with spacings 1 / resolution."""
    ok = sorted((r for r in rows if r.ok), key=lambda r: r.setting.resolution)
    if not ok:
        return RichardsonEstimate(None, None, None, (), reason="no setting of the reference series succeeded")
    return richardson([1.0 / r.setting.resolution for r in ok], [r.value for r in ok], order)


def measure(rows: list[Row], ref: RichardsonEstimate) -> None:
    """Fill each successful row's error, relative error, digits and tolerance error."""
    tightest: dict[tuple[str, str, int], Row] = {}
    for r in rows:
        if r.ok:
            key = (r.setting.discretiser, r.setting.method, r.setting.resolution)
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
        tight = tightest[(r.setting.discretiser, r.setting.method, r.setting.resolution)]
        if tight is not r:
            r.tol_error = distance(r.value, tight.value)


def series_orders(rows: list[Row]) -> list[SeriesOrder]:
    """The successive observed orders and Richardson's estimate of every series of three or more values."""
    groups: dict[tuple[str, str, float], list[Row]] = {}
    for r in rows:
        if r.ok:
            groups.setdefault(r.setting.series, []).append(r)
    out = []
    for (disc, method, rtol), members in groups.items():
        if len(members) < 3:
            continue
        members.sort(key=lambda r: r.setting.resolution)
        h = [1.0 / r.setting.resolution for r in members]
        q = [r.value for r in members]
        out.append(SeriesOrder(disc, method, rtol, tuple(r.setting.resolution for r in members),
                               tuple(successive_orders(h, q)), richardson(h, q)))
    return out
