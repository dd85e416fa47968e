"""The outcome of a convergence study: one row per setting, the reference, the orders.

Every setting that was asked for has a row, including those that failed, timed out, were
invalid for the discretiser or gave no value of the quantity: their status and message
say why (the "omissions" of a work-precision study are part of its result).
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bendoframe.results.atomic_file import write_bytes_atomic
from bendoframe.studies.convergence.richardson import RichardsonEstimate, Value
from bendoframe.studies.convergence.settings import Setting

#: statuses of a run that gave a value of the quantity
OK = "ok"
#: why a setting has no value (besides the run statuses such as ``failed``)
INVALID = "invalid"  # the scene does not validate with this setting (e.g. a resolution below the least)
TIMEOUT = "timeout"  # the run exceeded the study's wall-time budget
SKIPPED = "skipped"  # not run: a cheaper setting of the same series already timed out
UNDEFINED = "undefined"  # the run ended normally but the quantity has no value
ERROR = "error"  # a plugin raised an exception


@dataclass
class Row:
    """What one setting gave and cost."""

    setting: Setting
    status: str
    message: str = ""
    value: Value | None = None
    summary: float | None = None  # the value as one number (a wall shape: its narrowest gap)
    wall_s: float | None = None  # integration, as Result.wall_s (fastest of the repeats)
    total_s: float | None = None  # building the system as well
    cpu_s: float | None = None  # process CPU time of the whole run (less sensitive to a busy machine)
    stats: dict[str, int] = field(default_factory=dict)
    error: float | None = None  # distance to the reference (max norm for a wall shape)
    relative_error: float | None = None
    digits: float | None = None  # significant digits, see richardson.significant_digits
    tol_error: float | None = None  # distance to the same resolution at the tightest rtol

    @property
    def ok(self) -> bool:
        return self.status == OK

    def record(self) -> dict[str, Any]:
        """The row as a flat mapping (CSV columns; JSON adds the full value)."""
        s = self.setting
        return {
            "discretiser": s.discretiser, "method": s.method, "rtol": s.rtol, "atol": s.atol,
            "resolution": s.resolution, "resolution_name": s.resolution_name,
            "status": self.status, "message": self.message,
            "value": self.summary, "error": self.error,
            "relative_error": self.relative_error, "digits": self.digits,
            "tol_error": self.tol_error, "wall_s": self.wall_s, "total_s": self.total_s, "cpu_s": self.cpu_s,
            "steps": self.stats.get("steps"), "rhs_evaluations": self.stats.get("rhs_evaluations"),
            "jacobian_evaluations": self.stats.get("jacobian_evaluations"),
            "lu_decompositions": self.stats.get("lu_decompositions"),
        }


@dataclass(frozen=True)
class SeriesOrder:
    """The spatial convergence of one line: a discretiser and integrator at one rtol, over
    the ``resolutions`` that gave a value."""

    discretiser: str
    method: str
    rtol: float
    resolutions: tuple[int, ...]
    orders: tuple[float | None, ...]  # of each consecutive triple, coarse to fine
    estimate: RichardsonEstimate


@dataclass
class ConvergenceTable:
    """A finished study.

    Attributes
    ----------
    quantity, label
        The quantity's spec (``"t_X:0.7"``) and label (``"t_0.7"``).
    rows
        Every setting, in the order run.
    reference
        The Richardson estimate the errors are measured against (``reference.limit``).
    reference_series
        The (discretiser, method, rtol) series it was extrapolated from; ``None`` if given.
    series
        The observed spatial order of every series with three or more values.
    """

    quantity: str
    label: str
    rows: list[Row]
    reference: RichardsonEstimate
    reference_series: tuple[str, str, float] | None
    series: list[SeriesOrder]
    scene: dict[str, Any]
    provenance: dict[str, Any]
    budget_s: float | None = None
    study_budget_s: float | None = None
    #: Why the study stopped before its last setting ("" when it ran them all).
    stopped: str = ""
    #: A geometrically converging scheme's rate of every series: ((discretiser, method,
    #: rtol), :class:`~bendoframe.studies.convergence.geometric.GeometricRate`).
    rates: list = field(default_factory=list)

    @property
    def observed_order(self) -> float | None:
        """The observed spatial order of the reference series' finest three levels."""
        return self.reference.observed

    @property
    def omissions(self) -> list[Row]:
        """The settings that gave no value, with why."""
        return [r for r in self.rows if not r.ok]

    def cheapest(self, digits: float, cost: str = "wall_s") -> Row | None:
        """The cheapest setting with at least ``digits`` significant digits.

        ``cost`` is ``wall_s``, ``cpu_s`` or ``total_s``. A loose tolerance can land close
        to the reference by a cancellation of its temporal and spatial errors: check
        that the answer lies on a series that converges (``series``) before relying on it.
        """
        good = [r for r in self.rows if r.ok and r.digits is not None and r.digits >= digits]
        return min(good, key=lambda r: getattr(r, cost), default=None)

    def resolution_name(self, series: tuple[str, str, float] | None = None) -> str:
        """What the rows of ``series`` (default: all) refine, by the scheme's own name
        (``"degree"``, ``"cells"``), or ``"resolution"`` where schemes naming it differently mix."""
        names = {r.setting.resolution_name for r in self.rows if series is None or r.setting.series == series}
        return names.pop() if len(names) == 1 else "resolution"

    # -- text ------------------------------------------------------------------------------

    def format(self) -> str:
        """The table a terminal shows: settings, values, errors, cost; then orders and omissions."""
        name = self.resolution_name()
        w = max(6, len(name))
        head = f"{'discretiser':<22} {'method':<6} {'rtol':>7} {name:>{w}} {'status':<9} " \
               f"{'value':>14} {'error':>9} {'digits':>6} {'wall s':>8} {'steps':>6}"
        lines = [f"quantity {self.label} ({self.quantity})", head, "-" * len(head)]
        for r in self.rows:
            s = r.setting
            # the row the reference is (a geometric scheme's finest) says so, not "error 0, inf digits"
            error, digits = ("ref".rjust(9), "-".rjust(6)) if self._is_reference(r) else \
                (_fmt(r.error, "9.2e"), _fmt(r.digits, "6.1f"))
            lines.append(
                f"{s.discretiser:<22} {s.method:<6} {s.rtol:>7.0e} {s.resolution:>{w}d} {r.status:<9} "
                f"{_fmt(r.summary, '14.10g')} {error} {digits} "
                f"{_fmt(r.wall_s, '8.3f')} {_fmt(r.stats.get('steps'), '6d')}"
            )
        lines += ["", self._reference_line()]
        for s in self.series:
            orders = ", ".join(_fmt(p, ".3f") for p in s.orders)
            name = self.resolution_name((s.discretiser, s.method, s.rtol))
            lines.append(f"  order {s.discretiser} {s.method} rtol={s.rtol:.0e}, {name} "
                         f"{'/'.join(map(str, s.resolutions))}: {orders}")
        for series, rate in self.rates:
            name = self.resolution_name(series)
            fit = "-" if rate.digits_per_unit is None else f"{rate.digits_per_unit:.2f} digits per {name}"
            over = f" (fitted over {name} = {'/'.join(map(str, rate.resolutions))})" if rate.resolutions else ""
            lines.append("  geometric rate {} {} rtol={:.0e}: ".format(*series) + fit + over
                         + (f" {rate.reason}" if rate.reason else ""))
        if self.stopped:
            lines.append(f"stopped early: {self.stopped}; the rows above are the finished ones")
        if self.omissions:
            lines.append(f"omitted ({len(self.omissions)} of {len(self.rows)} settings):")
            for r in self.omissions:
                s = r.setting
                lines.append(f"  {s.discretiser} {s.method} rtol={s.rtol:.0e} {s.resolution_label}: "
                             f"{r.status}: {r.message}")
        return "\n".join(lines)

    def _is_reference(self, row: Row) -> bool:
        """Whether ``row``'s value is the reference itself (not an extrapolation from it)."""
        return row.ok and row.error == 0.0 and row.setting.series == self.reference_series

    def _reference_line(self) -> str:
        """The reference, where it comes from and its observed order, in one line."""
        ref = self.reference
        if ref.limit is None:
            return f"reference: none ({ref.reason})"
        series = self.reference_series
        where = "given" if series is None else "{} {} rtol={:.0e}".format(*series)
        if series is not None:
            where = f"{ref.reason} of {where}" if ref.reason else f"Richardson from {where}"
        order = "" if ref.observed is None else f", observed order {ref.observed:.3f}"
        if ref.order is not None and ref.order != ref.observed:
            order += f", extrapolated with order {ref.order:g}"
        unc = "" if ref.uncertainty is None else f" +- {ref.uncertainty:.2e}"
        return f"reference {self.label} = {_describe(ref.limit)}{unc} ({where}{order})"

    # -- files -----------------------------------------------------------------------------

    def to_csv(self, path: str | Path) -> Path:
        """One line per setting (a wall shape's value column holds its narrowest gap)."""
        text = io.StringIO(newline="")
        _write_csv(text, [r.record() for r in self.rows])
        return write_bytes_atomic(path, text.getvalue().encode())

    def to_dict(self) -> dict[str, Any]:
        """Everything, JSON-ready: rows with full values, reference, orders, scene, versions."""
        ref = self.reference
        return _clean({
            "format": "bendoframe-convergence/1",
            "quantity": self.quantity,
            "label": self.label,
            "reference": {
                "value": _list(ref.limit), "uncertainty": ref.uncertainty, "order": ref.order,
                "observed_order": ref.observed,
                "monotone": ref.monotone, "reason": ref.reason,
                "series": list(self.reference_series) if self.reference_series else None,
                "resolutions": [round(1.0 / h) for h in ref.spacings],
                "resolution_name": self.resolution_name(self.reference_series),
            },
            "observed_order": self.observed_order,
            "series": [
                {"discretiser": s.discretiser, "method": s.method, "rtol": s.rtol,
                 "resolution_name": self.resolution_name((s.discretiser, s.method, s.rtol)),
                 "resolutions": list(s.resolutions), "orders": list(s.orders), "order": s.estimate.order,
                 "limit": _list(s.estimate.limit), "reason": s.estimate.reason}
                for s in self.series
            ],
            "rows": [{**r.record(), "value": _list(r.value),
                      "discretiser_spec": r.setting.discretiser_spec} for r in self.rows],
            "omissions": [{**r.record(), "value": None} for r in self.omissions],
            "budget_s": self.budget_s,
            "study_budget_s": self.study_budget_s,
            "stopped": self.stopped or None,
            "geometric_rates": [
                {"discretiser": d, "method": m, "rtol": r, "digits_per_unit": rate.digits_per_unit,
                 "resolutions": list(rate.resolutions), "resolution_name": self.resolution_name((d, m, r)),
                 "reason": rate.reason}
                for (d, m, r), rate in self.rates
            ],
            "scene": self.scene,
            "provenance": self.provenance,
        })

    def to_json(self, path: str | Path) -> Path:
        return write_bytes_atomic(path, json.dumps(self.to_dict(), indent=1, allow_nan=False).encode())


def _describe(value: Value) -> str:
    arr = np.asarray(value, dtype=float)
    return f"{float(arr):.10g}" if arr.ndim == 0 else f"a profile of {arr.size} points (min {arr.min():.10g})"


def _list(value: Value | None) -> Any:
    if value is None:
        return None
    arr = np.asarray(value, dtype=float)
    return float(arr) if arr.ndim == 0 else arr.tolist()


def _clean(obj: Any) -> Any:
    """NaN and infinities become ``null``: JSON has neither."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def _fmt(value: Any, spec: str) -> str:
    width = int("".join(c for c in spec.split(".")[0] if c.isdigit()) or 0)
    return "-".rjust(width) if value is None else format(value, spec)


def _write_csv(fh, records: list[dict[str, Any]]) -> None:
    writer = csv.DictWriter(fh, fieldnames=list(records[0]) if records else ["status"])
    writer.writeheader()
    for rec in records:
        writer.writerow({k: ("" if v is None else v) for k, v in _clean(rec).items()})

