"""Each drop of a run read back: what happened to it (merges, departures), its path, its way out.

A run records every drop of its scene in the ``drop_`` arrays, one column each, NaN where
the drop no longer exists, and logs each merge and departure among its ``transitions``
(:mod:`bendoframe.solver.record`). Drops are named by their place in the scene, the one
nearest x = 0 first. When drops i < j meet, the merged drop keeps the label i: drop i's
column goes on as the merged drop's (its front jumps to drop j's), drop j's ends. The last
drop on the strip leaves by ending the run (status ``reached_x1`` or ``reached_x0``); its
departure is not a transition, and :func:`events` adds it.

A drop's path (:func:`drop_path`) is its recorded states while it is on the strip; at each
merge that it survives, the merged drop's state at that time follows its own, both at the
merge time, so that the path shows the jump of the front where it happens.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from bendoframe.results.result import Result

#: The kinds of transition that are events for a user (the others, degree changes, are not).
EVENT_KINDS = ("merged", "left")


@dataclass(frozen=True)
class DropPath:
    """One drop's recorded states: the times (a merge's twice) and its menisci with their speeds."""

    t: np.ndarray
    x_minus: np.ndarray
    x_plus: np.ndarray
    dx_minus: np.ndarray
    dx_plus: np.ndarray


def events(result: Result) -> list[dict[str, Any]]:
    """The merges and departures of the run, in time order: ``{"t", "kind": "merged", "drops":
    [i, j]}`` (the merged drop is i) and ``{"t", "kind": "left", "drops": [i], "end": 0 | 1}``,
    the last departure, which ended the run, included."""
    out = [dict(change) for change in result.transitions if change.get("kind") in EVENT_KINDS]
    end = result.status.end
    if end is not None:
        last = _nearest_end(result, end)
        if last is not None and not any(e["kind"] == "left" and e["drops"] == [last] for e in out):
            out.append({"t": float(result.t[-1]), "kind": "left", "drops": [last], "end": end})
    return out


def _nearest_end(result: Result, end: int) -> int | None:
    """The drop on the strip at the run's end that is nearest the end ``end`` (the one that reached it)."""
    here = on_strip_at_end(result)
    if not here:
        return None
    ends = result.drop_x_plus[-1] if end == 1 else -result.drop_x_minus[-1]
    return max(here, key=lambda i: float(ends[i]))


def on_strip_at_end(result: Result) -> list[int]:
    """The drops that exist in the run's last recorded state (the one whose departure ended
    the run included, at the end it reached)."""
    return [int(i) for i in np.nonzero(np.isfinite(result.drop_x_plus[-1]))[0]]


def merged_away(result: Result, drop: int) -> bool:
    """True when drop ``drop`` merged into the drop before it (its label ended there)."""
    return any(e["kind"] == "merged" and e["drops"][1] == drop for e in events(result))


def departure(result: Result, drop: int) -> tuple[float, int] | None:
    """``(t, end)``: when drop ``drop`` left the strip and by which end; ``None`` if it did not
    (it merged into another, or was on the strip when the run ended otherwise)."""
    for event in events(result):
        if event["kind"] == "left" and event["drops"] == [drop]:
            return float(event["t"]), int(event["end"])
    return None


def drop_path(result: Result, drop: int) -> DropPath:
    """Drop ``drop``'s states from t = 0 while it is on the strip; after a merge into it, the
    merged drop's (see the module's notes).

    Raises
    ------
    ValueError
        If the scene had no drop ``drop``.
    """
    count = result.drop_x_plus.shape[1]
    if not 0 <= drop < count:
        raise ValueError(f"drop {drop}: the scene had drops 0 to {count - 1}")
    columns = [np.asarray(a[:, drop], dtype=float) for a in
               (result.drop_x_minus, result.drop_x_plus, result.drop_dx_minus, result.drop_dx_plus)]
    there = np.nonzero(np.isfinite(columns[1]))[0]
    rows = np.arange(int(there[-1]) + 1 if there.size else 0)
    t = np.asarray(result.t, dtype=float)[rows]
    xm, xp, vm, vp = (c[rows] for c in columns)
    for at, other in reversed(_merges_into(result, drop, rows.size)):
        # the merged drop at the merge time: this drop's rear, the other's front
        merged = (result.drop_x_minus[at, drop], result.drop_x_plus[at, other],
                  result.drop_dx_minus[at, drop], result.drop_dx_plus[at, other])
        t = np.insert(t, at + 1, t[at])
        xm, xp, vm, vp = (np.insert(a, at + 1, value) for a, value in zip((xm, xp, vm, vp), merged))
    return DropPath(t, xm, xp, vm, vp)


def _merges_into(result: Result, drop: int, rows: int) -> list[tuple[int, int]]:
    """``(row, j)`` for each merge of drop j into ``drop``: the row recorded at the merge time
    (both drops still there), in time order."""
    found = []
    for event in events(result):
        if event["kind"] != "merged" or event["drops"][0] != drop:
            continue
        other = int(event["drops"][1])
        at = int(np.searchsorted(result.t, event["t"], side="right")) - 1
        if 0 <= at < rows - 1 and np.isfinite(result.drop_x_plus[at, other]):
            found.append((at, other))
    return found


def volume_drift(result: Result) -> float:
    """The largest relative change of any drop's volume over the run, each drop measured
    against the liquid it holds: its own at t = 0 with that of the drops merged into it (a drop
    that leaves takes its liquid with it, which is no drift)."""
    volumes = np.asarray(result.drop_volume, dtype=float)
    held = np.tile(volumes[0], (volumes.shape[0], 1))
    for event in events(result):
        if event["kind"] != "merged":
            continue
        i, j = event["drops"]
        row = int(np.searchsorted(result.t, event["t"], side="left"))
        while row < result.t.size and result.t[row] == event["t"] and np.isfinite(volumes[row, j]):
            row += 1  # the state at the merge time, before it
        held[row:, i] += held[row:, j]
    here = np.isfinite(volumes)
    return float(np.max(np.abs(volumes[here] / held[here] - 1.0)))
