"""What each row of a batch evaluates with: its case's nu, initial volume and plugins.

The cases of one layout (:meth:`.cases.CaseAxis.batch_layout`) share the scheme's maps (the
degree, and the support with its parameters) and the kinds of their geometry, wetting law
and effects, but each case keeps its own parameters of those: a sweep over a taper, a
contact angle or a tilt is one layout. So the rows of cases whose geometry, law and effects
are equal, which in most batches is all of them, go through one call of each term
(:attr:`RowCases.groups`), each group with its own cases' plugin instances, and each term's
values are put back in the rows' order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from bendoframe.interfaces import DropState, Side

#: All the rows, where one group holds them: a view, not a copy.
ALL = slice(None)


@dataclass(frozen=True)
class RowCases:
    """Per row: the mobility 1 / (3 |nu|) (eq. S13), nu and the initial volume of its case;
    per case its system (``per_case`` consecutive rows each); per group of cases with equal
    plugin parameters, one of their systems and the group's rows (:data:`ALL` for one group)."""

    mobility: np.ndarray
    bendability: np.ndarray
    initial: np.ndarray
    systems: tuple
    per_case: int
    groups: tuple[tuple[Any, Any], ...]

    @classmethod
    def of(cls, systems: Sequence, per_case: int = 1) -> RowCases:
        """The rows of ``systems``' cases, ``per_case`` consecutive rows each."""
        mobility = np.repeat(np.array([s.mobility for s in systems], dtype=float), per_case)
        bendability = np.repeat(np.array([s.model.bendability for s in systems], dtype=float), per_case)
        initial = np.repeat(np.array([s.model.volume for s in systems], dtype=float), per_case)
        keys = [s.plugin_key for s in systems]
        if all(key == keys[0] for key in keys):
            groups: tuple = ((systems[0], ALL),)
        else:
            members: dict = {}
            for b, key in enumerate(keys):
                members.setdefault(key, []).append(b)
            groups = tuple((systems[cases[0]], (np.array(cases)[:, None] * per_case + np.arange(per_case)).ravel())
                           for cases in members.values())
        return cls(mobility, bendability, initial, tuple(systems), per_case, groups)

    def repeat(self, k: int) -> RowCases:
        """Each row ``k`` times in a row (``numpy.repeat``): the rows of the Jacobian's complex steps."""
        groups = tuple((s, rows if isinstance(rows, slice) else (rows[:, None] * k + np.arange(k)).ravel())
                       for s, rows in self.groups)
        return RowCases(np.repeat(self.mobility, k), np.repeat(self.bendability, k), np.repeat(self.initial, k),
                        self.systems, self.per_case * k, groups)

    def h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Each row's undeformed half-gap h0 (or its ``derivative``) at its positions ``x`` (R, m)."""
        return _gathered(x.shape, [(rows, system._h0(x[rows].ravel(), derivative).reshape(x[rows].shape))
                                   for system, rows in self.groups])

    def pressures(self, s, side: Side, t, x, h, h_x) -> np.ndarray:
        """The wetting law's pressure (eq. S17) at each row, with its case's law and nu: one
        call per group where the law is ``batched``, else one per case; checked by ``s``."""
        if type(s.model.wetting).batched:
            parts = [(rows, system.model.wetting.pressures(side, t[rows], x[rows], h[rows], h_x[rows],
                                                           self.bendability[rows], None))
                     for system, rows in self.groups]
        else:
            n = self.per_case
            parts = [(slice(b * n, (b + 1) * n),
                      np.asarray(system.model.wetting.pressures(side, t[b * n : (b + 1) * n], x[b * n : (b + 1) * n],
                                                                h[b * n : (b + 1) * n], h_x[b * n : (b + 1) * n],
                                                                float(self.bendability[b * n]), None)))
                     for b, system in enumerate(self.systems)]
        return s._finite(_gathered(x.shape, parts), side, t, x, h, h_x)

    def body_force(self, state: DropState, x: np.ndarray) -> np.ndarray:
        """Each row's summed body-force gradient G at its positions ``x`` (R, m)."""
        return _gathered(x.shape, [(rows, system.effects.body_force(_rows_of(state, rows), x[rows]))
                                   for system, rows in self.groups])

    def losses(self, state: DropState) -> tuple[np.ndarray, np.ndarray]:
        """Each row's summed volume losses ``(e_-, e_+)`` at its menisci."""
        return self._pair(state, lambda effects, sub: effects.losses(sub))

    def jumps(self, state: DropState) -> tuple[np.ndarray, np.ndarray]:
        """Each row's summed shear jumps ``([w_xxx] at x_-, [w_xxx] at x_+)``."""
        return self._pair(state, lambda effects, sub: effects.jumps(sub))

    def _pair(self, state: DropState, term) -> tuple[np.ndarray, np.ndarray]:
        shape = np.shape(state.x_minus)
        parts = [(rows, term(system.effects, _rows_of(state, rows))) for system, rows in self.groups]
        if len(parts) == 1:
            return parts[0][1]
        return (_gathered(shape, [(rows, pair[0]) for rows, pair in parts]),
                _gathered(shape, [(rows, pair[1]) for rows, pair in parts]))


def _rows_of(state: DropState, rows) -> DropState:
    """The ``rows`` of a state whose numbers are arrays, one entry per row."""
    if rows is ALL:
        return state
    return DropState(**{f.name: np.asarray(getattr(state, f.name))[rows] for f in fields(DropState)})


def _gathered(shape: tuple, parts: list) -> np.ndarray:
    """The values of each group at its rows, in the rows' order (one group's: as it gave them)."""
    if len(parts) == 1 and parts[0][0] is ALL:
        return parts[0][1]
    out = np.empty(shape, dtype=np.result_type(*(np.asarray(value) for _, value in parts)))
    for rows, value in parts:
        out[rows] = value
    return out
