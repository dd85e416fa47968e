"""The integrator's state of many cases of one layout, one row per case.

A batch advances B runs whose systems share a layout (the same scheme, resolution and
plugins; any parameter values, drop and t_end: :meth:`BalanceSystem.batch_layout`), so
every array of an integrator's state gains a leading case axis: :class:`Rows` is what the
rows of any integrator share, :class:`CaseRows` those of
:class:`~bendoframe.solver.balance_radau.BalanceRadau` (the BDF's are in
:mod:`~bendoframe.solver.batch_bdf_rows`). A case joins with the state a fresh stepper
starts from, and leaves (it ended, or goes on at another resolution) by being dropped from
every row.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import ClassVar, Self

import numpy as np

from bendoframe.interfaces.balance import BalanceSystem

#: The work counted per case, as :meth:`BalanceRadau.counts` names it.
COUNTS = ("rhs_evaluations", "jacobian_evaluations", "lu_decompositions", "newton_iterations",
          "newton_failures", "rejected_steps")


class Rows:
    """A dataclass of arrays whose first axis is the case: ``t``, ``y``, ``h``, ``t_bound``,
    ``volume``, the tolerances ``rtol``, ``atol``, ``newton_tol``, and the work ``counts``,
    one column per name of ``COUNTS``, at least (what the batch reads and sets of every
    integrator)."""

    COUNTS: ClassVar[tuple[str, ...]]
    t: np.ndarray
    counts: np.ndarray

    def __len__(self) -> int:
        return self.t.size

    def take(self, rows: np.ndarray) -> Self:
        """The cases at ``rows``, in that order."""
        return type(self)(**{f.name: getattr(self, f.name)[rows] for f in fields(self)})

    def joined(self, other: Self) -> Self:
        """These cases, then ``other``'s."""
        return type(self)(**{f.name: np.concatenate([getattr(self, f.name), getattr(other, f.name)])
                             for f in fields(self)})

    @classmethod
    def _empty(cls, shapes: dict[str, tuple], kinds: dict[str, type]) -> Self:
        """No case: every field of zero rows, of its shape per case (``shapes``; default a
        number) and its dtype (``kinds``; default float)."""
        return cls(**{f.name: np.zeros((0, *shapes.get(f.name, ())), dtype=kinds.get(f.name, float))
                      for f in fields(cls)})

    def count(self, name: str, rows, amount=1) -> None:
        """Add ``amount`` to the count ``name`` of the cases at ``rows`` (distinct rows)."""
        self.counts[rows, self.COUNTS.index(name)] += amount


@dataclass
class CaseRows(Rows):
    """Row b of every array is case b's: its time, state, step, tolerances, matrices (with
    ``has_jac`` and ``lu_h``, the step their inverses were made for, NaN for none), Newton's
    last rate (NaN: none), the last step's collocation polynomial (``has_last``), the
    controller's last step and error (NaN: none) and its work."""

    t: np.ndarray
    t_bound: np.ndarray
    y: np.ndarray
    h: np.ndarray
    phi: np.ndarray
    frame: np.ndarray
    force: np.ndarray
    volume: np.ndarray
    rtol: np.ndarray
    atol: np.ndarray
    newton_tol: np.ndarray
    mass: np.ndarray
    phi_y: np.ndarray
    force_y: np.ndarray
    has_jac: np.ndarray
    fresh: np.ndarray
    lu_h: np.ndarray
    inv_real: np.ndarray
    inv_cplx: np.ndarray
    rate: np.ndarray
    has_last: np.ndarray
    last_t: np.ndarray
    last_h: np.ndarray
    last_y: np.ndarray
    last_powers: np.ndarray
    last_Z: np.ndarray
    h_old: np.ndarray
    error_old: np.ndarray
    counts: np.ndarray
    #: what overflowed last in each case's Newton iterations (``None``: nothing)
    overflow: np.ndarray

    COUNTS: ClassVar[tuple[str, ...]] = COUNTS

    @classmethod
    def empty(cls, n: int) -> CaseRows:
        """No case, for states of ``n`` entries."""
        shapes = {"y": (n,), "phi": (n,), "frame": (n, n), "force": (n,), "mass": (n, n), "phi_y": (n, n), "force_y": (n, n),
                  "inv_real": (n, n), "inv_cplx": (n, n), "last_y": (n,), "last_powers": (3, n),
                  "last_Z": (3, n), "counts": (len(COUNTS),)}
        kinds = {"has_jac": bool, "fresh": bool, "has_last": bool, "inv_cplx": complex, "counts": np.int64,
                 "overflow": object}
        return cls._empty(shapes, kinds)


def fresh_rows(system: BalanceSystem, systems: list[BalanceSystem], t: np.ndarray, y: np.ndarray,
               t_bound: np.ndarray, rtol: np.ndarray, atol: np.ndarray, first_step: np.ndarray,
               newton_tol) -> CaseRows:
    """The rows of cases starting at ``(t, y)`` as a fresh :class:`BalanceRadau` starts them:
    the balance there, its volume, and the first step (``first_step``, NaN where the stepper
    chooses: the step over which the initial balance changes Phi by one tolerance unit)."""
    B, n = y.shape
    phi, frame, force = (part[:, 0] for part in system.cases_balances(systems, t[:, None], y[:, None]))
    algebraic = np.asarray(system.algebraic, dtype=bool)
    differential = np.flatnonzero(~algebraic)
    volume = phi[:, _volume_rows(system, algebraic)].sum(axis=1)
    scale = atol + rtol * np.abs(phi[:, differential]).sum(axis=1) / differential.size
    rate = np.sqrt(np.mean((force[:, differential] / scale[:, None]) ** 2, axis=1))
    span = np.abs(t_bound - t)
    with np.errstate(divide="ignore"):
        chosen = np.where(rate == 0.0, span, np.minimum(span, 1.0 / rate))
    h = np.where(np.isnan(first_step), chosen, np.minimum(first_step, t_bound - t))
    nan = np.full(B, np.nan)
    zeros = np.zeros((B, n, n))
    counts = np.zeros((B, len(COUNTS)), dtype=np.int64)
    counts[:, 0] = np.where(np.isnan(first_step), 2, 1)  # the balance at the start, and the first step's
    return CaseRows(
        t=t.copy(), t_bound=t_bound.copy(), y=y.copy(), h=h, phi=phi, frame=frame, force=force, volume=volume,
        rtol=rtol.copy(), atol=atol.copy(), newton_tol=newton_tol(rtol), mass=zeros, phi_y=zeros.copy(), force_y=zeros.copy(),
        has_jac=np.zeros(B, bool), fresh=np.zeros(B, bool), lu_h=nan.copy(), inv_real=zeros.copy(),
        inv_cplx=zeros.astype(complex), rate=nan.copy(), has_last=np.zeros(B, bool), last_t=nan.copy(),
        last_h=nan.copy(), last_y=np.zeros((B, n)), last_powers=np.zeros((B, 3, n)), last_Z=np.zeros((B, 3, n)),
        h_old=nan.copy(), error_old=nan.copy(), counts=counts, overflow=np.full(B, None, dtype=object))


def _volume_rows(system: BalanceSystem, algebraic: np.ndarray) -> np.ndarray:
    rows = system.volume_rows
    return np.flatnonzero(~algebraic) if rows is None else np.asarray(rows)
