"""The variable-order BDF's state of many cases of one layout, one row per case.

Every array of :class:`~bendoframe.solver.balance_bdf.BalanceBDF`'s state with a leading
case axis: the backward differences of y and of Phi (one table, as the single run keeps
them), each case's order, its steps at that order, its matrices and the c = h / alpha_k
their inverse was made for, Newton's last contraction rate, and its last step's
interpolant (order, step, differences) for the events and the record.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.solver.batch_cases import COUNTS as RADAU_COUNTS
from bendoframe.solver.batch_cases import Rows, _volume_rows
from bendoframe.solver.ndf import MAX_ORDER

#: The work counted per case, as :meth:`BalanceBDF.counts` names it.
COUNTS = (*RADAU_COUNTS, *(f"steps_at_order_{k}" for k in range(1, MAX_ORDER + 1)))


@dataclass
class BDFRows(Rows):
    """Row b of every array is case b's. ``table[b]`` holds the backward differences of y
    (columns ``:n``) and of Phi (columns ``n:``), rows ``0 .. order + 2`` in use; ``lu_c``
    is the c its Newton matrix's inverse ``inv`` was made for (NaN: none), ``rate`` Newton's
    last rate (NaN: none), ``started`` whether a step was accepted (the first is backward
    Euler), ``last_*`` the last accepted step's interpolant (``has_last``)."""

    t: np.ndarray
    t_bound: np.ndarray
    y: np.ndarray
    h: np.ndarray
    order: np.ndarray
    n_equal: np.ndarray
    started: np.ndarray
    table: np.ndarray
    volume: np.ndarray
    rtol: np.ndarray
    atol: np.ndarray
    newton_tol: np.ndarray
    phi_y: np.ndarray
    force_y: np.ndarray
    has_jac: np.ndarray
    fresh: np.ndarray
    lu_c: np.ndarray
    inv: np.ndarray
    rate: np.ndarray
    has_last: np.ndarray
    last_t: np.ndarray
    last_h: np.ndarray
    last_order: np.ndarray
    last_D: np.ndarray
    counts: np.ndarray
    #: what overflowed last in each case's Newton iterations (``None``: nothing)
    overflow: np.ndarray

    COUNTS: ClassVar[tuple[str, ...]] = COUNTS

    @classmethod
    def empty(cls, n: int) -> BDFRows:
        """No case, for states of ``n`` entries."""
        shapes = {"y": (n,), "table": (MAX_ORDER + 3, 2 * n), "phi_y": (n, n), "force_y": (n, n), "inv": (n, n),
                  "last_D": (MAX_ORDER + 1, n), "counts": (len(COUNTS),)}
        kinds = {"order": np.int64, "n_equal": np.int64, "started": bool, "has_jac": bool, "fresh": bool,
                 "has_last": bool, "last_order": np.int64, "counts": np.int64, "overflow": object}
        return cls._empty(shapes, kinds)


def fresh_bdf_rows(system: BalanceSystem, systems: list[BalanceSystem], t: np.ndarray, y: np.ndarray,
                   t_bound: np.ndarray, rtol: np.ndarray, atol: np.ndarray, newton_tol) -> BDFRows:
    """The rows of cases starting at ``(t, y)`` as a fresh :class:`BalanceBDF` starts them: at
    order 1 with the step over which the initial balance changes Phi by one tolerance unit,
    the table's first row the state and its balanced quantities, the volume of those."""
    B, n = y.shape
    phi, _, force = (part[:, 0] for part in system.cases_balances(systems, t[:, None], y[:, None]))
    algebraic = np.asarray(system.algebraic, dtype=bool)
    differential = np.flatnonzero(~algebraic)
    scale = atol + rtol * np.abs(phi[:, differential]).sum(axis=1) / differential.size
    rate = np.sqrt(np.mean((force[:, differential] / scale[:, None]) ** 2, axis=1))
    span = np.abs(t_bound - t)
    with np.errstate(divide="ignore"):
        h = np.where(rate == 0.0, span, np.minimum(span, 1.0 / rate))
    table = np.zeros((B, MAX_ORDER + 3, 2 * n))
    table[:, 0, :n], table[:, 0, n:] = y, phi
    zeros = np.zeros((B, n, n))
    counts = np.zeros((B, len(COUNTS)), dtype=np.int64)
    counts[:, 0] = 2  # the balance for the first step, and the table's first row
    nan = np.full(B, np.nan)
    return BDFRows(
        t=t.copy(), t_bound=t_bound.copy(), y=y.copy(), h=h, order=np.ones(B, np.int64),
        n_equal=np.zeros(B, np.int64), started=np.zeros(B, bool), table=table,
        volume=phi[:, _volume_rows(system, algebraic)].sum(axis=1), rtol=rtol.copy(), atol=atol.copy(),
        newton_tol=newton_tol(rtol), phi_y=zeros, force_y=zeros.copy(), has_jac=np.zeros(B, bool),
        fresh=np.zeros(B, bool), lu_c=nan.copy(), inv=zeros.copy(), rate=nan.copy(), has_last=np.zeros(B, bool),
        last_t=nan.copy(), last_h=nan.copy(), last_order=np.ones(B, np.int64), last_D=np.zeros((B, MAX_ORDER + 1, n)),
        counts=counts, overflow=np.full(B, None, dtype=object))
