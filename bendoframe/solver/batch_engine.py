"""What the batched integrators share: the layout's rows, and evaluations guarded case by case.

A batched integrator (:class:`~bendoframe.solver.batch_radau.BatchRadau`,
:class:`~bendoframe.solver.batch_bdf.BatchBDF`) advances the cases of one layout by one
accepted step each (:meth:`BatchEngine.step`: its own tries, until each case's step is
accepted or is below the spacing of the floating-point numbers), so the rows
its norms read (the differential ones and ``system.measured``) and the volume's rows are the
layout's, read once from its first system. Its evaluations of many cases are one call of a
``cases_*`` method; a numerical error there (an overflow, a plugin that fails) is found by
evaluating the same rows case by case, so that only the case that raised fails.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.solver.overflow import TOO_SMALL
from bendoframe.solver.volume_hold import moved_by_complex_step

NUMERICAL = (ArithmeticError, np.linalg.LinAlgError)


class BatchEngine:
    """The rows of the layout of ``system`` (its first case, which evaluates every case)."""

    def __init__(self, system: BalanceSystem) -> None:
        self.system = system
        self.algebraic = np.asarray(system.algebraic, dtype=bool)
        self.rows = np.flatnonzero(~self.algebraic)
        self.measured = np.asarray(system.measured, dtype=int)
        self.norm_size = self.rows.size + self.measured.size
        self.differential = (~self.algebraic).astype(float)
        rows = system.volume_rows
        self.volume_rows = self.rows if rows is None else np.asarray(rows)
        self.conserves = system.conserves_volume

    def step(self, c, systems: list) -> dict[int, str]:
        """Advance every case of ``c`` by one accepted step (in place); ``{row: why}`` for the
        cases that could not take one, as the single run's stepper would say it."""
        failed: dict[int, str] = {}
        spacing = 10.0 * np.spacing(np.abs(c.t))
        self._to_bound(c, c.h > c.t_bound - c.t)
        pending = np.arange(len(c))
        while pending.size:
            small = c.h[pending] < spacing[pending]
            for b in pending[small]:
                reason = c.overflow[b]
                message = TOO_SMALL + "." if reason is None else \
                    f"{TOO_SMALL}: the balances overflow at every step tried ({reason})"
                failed[int(b)] = f"{message} (t={c.t[b]:.6g})"
            pending = pending[~small]
            if pending.size:
                pending = self._attempt(c, systems, pending, spacing, failed)
        return failed

    def _evaluate(self, method: str, systems, *arrays):
        """``system.<method>(systems, *arrays)``, or, if it raises a numerical error, the same
        case by case: ``(values, {row: the exception})``, NaN in the rows that raised."""
        try:
            return getattr(self.system, method)(systems, *arrays), {}
        except NUMERICAL:
            pass
        parts, raised = [], {}
        for b, s in enumerate(systems):
            try:
                parts.append(getattr(s, method)([s], *(a[b : b + 1] for a in arrays)))
            except NUMERICAL as exc:
                raised[b] = exc
                parts.append(None)
        good = next((p for p in parts if p is not None), None)
        if good is None:
            return None, raised
        if isinstance(good, np.ndarray):  # a method of one array (cases_masses)
            return np.concatenate([p if p is not None else np.full_like(good, np.nan) for p in parts]), raised
        filled = [p if p is not None else tuple(np.full_like(g, np.nan) for g in good) for p in parts]
        return tuple(np.concatenate(part) for part in zip(*filled)), raised

    def _hold(self, systems, t: np.ndarray, y: np.ndarray, volume: np.ndarray):
        """Each case's state with its volume put back, and its masses there, as
        :meth:`HoldsVolume._restore_volume` alone: the system's closed form
        (``cases_holding``), or where it has none (it returns ``None`` without raising: a shear
        jump in spectral-pressure), ``system.volume_coordinate`` moved by one complex step of
        ``cases_masses`` for all the cases at once. ``(values, {row: the exception})``."""
        held, raised = self._evaluate("cases_holding", systems, t, y, volume)
        if held is not None or raised:
            return held, raised
        system, k = self.system, self.system.volume_coordinate
        if k is None:
            masses, raised = self._evaluate("cases_masses", systems, t, y)
            return (None if masses is None else (y, masses)), raised
        if not system.complex_step:
            raise TypeError(f"{type(system).__name__} gives a batch layout, but holds no volume in closed form and "
                            "takes no complex step: a batch cannot put its volume back")
        raised = {}

        def masses(t, yc):
            values, raised_here = self._evaluate("cases_masses", systems, t, yc)
            raised.update(raised_here)
            return values

        return moved_by_complex_step(masses, k, lambda phi: phi[:, self.volume_rows].sum(axis=1), t, y, volume), raised

    def _mass_scale(self, c, P, phi) -> np.ndarray:
        """:meth:`BalanceNorms._mass_scale` of each case ``P``: one scale for its balanced rows."""
        return c.atol[P] + c.rtol[P] * np.abs(phi[:, self.rows]).sum(axis=1) / self.rows.size
