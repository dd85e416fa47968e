"""Reading a run back: the channel at any time, the paths as a table, laboratory scales.

A :class:`~bendoframe.results.result.Result` keeps the meniscus paths at every accepted step and
the wall h(x) at up to ``run.profiles`` times evenly spaced over the run plus its end
(:mod:`bendoframe.solver.profile_record`). :func:`wall` draws the channel at any time from them:
the profile is interpolated linearly in time between the two kept profiles around t
(exact at those times, at t = 0 and at the end), the menisci (every drop's, each on its own
path: :mod:`.drop_paths`) by the cubic through the two recorded states around t with their
recorded speeds (the model's, eq. S18), accurate to the fourth power of the step.

Why profiles and not states: a state means nothing without the discretised system that
made it, and a result read from file would have to rebuild that system from its scene
through the same plugins, at the same versions. A profile is a plain array; the file is
self-describing and can be drawn years later by anyone with numpy. The profiles are
spread over the run as it goes, not over ``t_end``, so a run that stops early at an
event is covered as finely as one that runs to ``t_end``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bendoframe.extras import needs
from bendoframe.results import drop_paths

if TYPE_CHECKING:
    import pandas as pd

    from bendoframe.results.result import Result


@dataclass(frozen=True)
class Wall:
    """The channel at one time: the strips at +-h(x) and the drop on x_- < x < x_+ (a train's
    drops each on its own interval, :attr:`drops`).

    Lengths along the channel are in units of L, the half-gap in units of H0 (the
    channel is symmetric about its centre line: the upper strip is at +h, the lower at -h).
    ``x_minus`` and ``x_plus`` are the drop's menisci, a train's outermost ones.
    """

    t: float
    x: np.ndarray
    h: np.ndarray
    x_minus: float
    x_plus: float
    #: Every drop on the strip at t, in order along it: ``(drop, x_-, x_+)``, the drop named by
    #: its place in the scene (one entry, ``(0, x_minus, x_plus)``, for a single drop).
    drops: tuple[tuple[int, float, float], ...] = ()

    @property
    def wetted(self) -> np.ndarray:
        """True on the points of :attr:`x` that lie inside a drop."""
        inside = np.zeros(self.x.shape, dtype=bool)
        for _, x_minus, x_plus in self.drops or ((0, self.x_minus, self.x_plus),):
            inside |= (self.x >= x_minus) & (self.x <= x_plus)
        return inside


def wall(result: Result, t: float) -> Wall:
    """The strips and the drop (every drop of a train) at time ``t`` (units of tau_c),
    0 <= t <= the run's end.

    Raises
    ------
    ValueError
        If ``t`` lies outside the run, or the run kept no profiles (``run.profiles = 0``).
    """
    t_run = result.t
    if not t_run[0] <= t <= t_run[-1]:
        raise ValueError(f"t = {t:g} lies outside the run, {t_run[0]:g} <= t <= {t_run[-1]:g}")
    pt, ph = result.profile_t, result.profile_h
    if pt.size == 0:
        raise ValueError("this run kept no wall profiles (run.profiles = 0)")
    k = int(np.clip(np.searchsorted(pt, t, side="right") - 1, 0, pt.size - 1))
    if k == pt.size - 1 or t <= pt[k]:
        h = ph[k].copy()
    else:
        s = (t - pt[k]) / (pt[k + 1] - pt[k])
        h = (1.0 - s) * ph[k] + s * ph[k + 1]
    if result.drop_x_plus.shape[1] == 1:  # one drop: its own path
        x_minus = on_path(t, t_run, result.x_minus, result.dx_minus)
        x_plus = on_path(t, t_run, result.x_plus, result.dx_plus)
        drops = ((0, x_minus, x_plus),)
    else:
        drops = tuple(drop_intervals(result, t))
        x_minus, x_plus = min(d[1] for d in drops), max(d[2] for d in drops)
    return Wall(t=float(t), x=result.profile_x, h=h, x_minus=x_minus, x_plus=x_plus, drops=drops)


def drop_intervals(result: Result, t: float) -> list[tuple[int, float, float]]:
    """``(drop, x_-, x_+)`` of every drop on the strip at ``t``, each meniscus on the Hermite
    cubic of the drop's two recorded states around t (:func:`~.drop_paths.drop_path`). A drop
    that merged into the one before it is there up to the merge, not at it; at the merge the
    merged drop spans the rear of one and the front of the other."""
    out = []
    for drop in range(result.drop_x_plus.shape[1]):
        path = drop_paths.drop_path(result, drop)
        if path.t.size == 0 or t > path.t[-1] or (t == path.t[-1] and drop_paths.merged_away(result, drop)):
            continue
        if path.t.size == 1:
            out.append((drop, float(path.x_minus[0]), float(path.x_plus[0])))
        else:
            out.append((drop, on_path(t, path.t, path.x_minus, path.dx_minus),
                        on_path(t, path.t, path.x_plus, path.dx_plus)))
    return out


def widest_gap(result: Result) -> dict[str, float | None]:
    """The largest half-gap h among the kept wall profiles, where and when: the number to
    read for a drop that does not wet (nu < 0), whose pressure pushes the strips apart, so
    that the smallest gap is the undeformed one at the clamp, or a start-up transient just
    below it. ``None`` each when the run kept no profiles."""
    if result.profile_t.size == 0:
        return {"max_gap": None, "max_gap_x": None, "max_gap_t": None}
    k, j = np.unravel_index(int(np.argmax(result.profile_h)), result.profile_h.shape)
    return {"max_gap": float(result.profile_h[k, j]), "max_gap_x": float(result.profile_x[j]),
            "max_gap_t": float(result.profile_t[k])}


def hermite(t, t0, t1, x0, x1, v0, v1) -> float:
    """The cubic through (t0, x0) and (t1, x1) with slopes v0 and v1, at t."""
    dt = t1 - t0
    s = (t - t0) / dt
    return ((2 * s**3 - 3 * s**2 + 1) * x0 + (s**3 - 2 * s**2 + s) * dt * v0
            + (-2 * s**3 + 3 * s**2) * x1 + (s**3 - s**2) * dt * v1)


def on_path(t: float, times: np.ndarray, x: np.ndarray, v: np.ndarray) -> float:
    """A recorded position at ``t``: the Hermite cubic of the two recorded states around it."""
    k = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2))
    if times[k + 1] <= times[k]:  # a state change recorded twice at one time
        return float(x[k + 1])
    return float(hermite(t, times[k], times[k + 1], x[k], x[k + 1], v[k], v[k + 1]))


def speeds(result: Result) -> tuple[np.ndarray, np.ndarray]:
    """(dx_-/dt, dx_+/dt) at every accepted step: the model's own meniscus speeds (the
    kinematic condition, eq. S18, E:KBC), recorded by the integrator."""
    return np.asarray(result.dx_minus, dtype=float), np.asarray(result.dx_plus, dtype=float)


def differenced(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """dx/dt as the second-order finite difference of x(t) on the step times (for result
    files written before the back meniscus's speed was recorded)."""
    keep = np.concatenate([[True], np.diff(t) > 0.0])  # a state change on a step end repeats a time
    if keep.sum() < 2:
        return np.zeros_like(t)
    order = 2 if keep.sum() >= 3 else 1
    return np.interp(t, t[keep], np.gradient(x[keep], t[keep], edge_order=order))


def to_dataframe(result: Result) -> pd.DataFrame:
    """The paths as a table, one row per accepted step (pandas, the ``sweep`` extra).

    Columns: ``t``, ``x_minus``, ``x_plus``, ``dx_minus``, ``dx_plus``, ``volume``,
    ``min_gap``, ``min_gap_x``; for a laboratory run also ``t_s`` (seconds) and
    ``x_minus_mm``, ``x_plus_mm``.
    """
    with needs("Result.to_dataframe", "sweep"):
        import pandas as pd
    back, front = speeds(result)
    table = pd.DataFrame(
        {
            "t": result.t, "x_minus": result.x_minus, "x_plus": result.x_plus,
            "dx_minus": back, "dx_plus": front, "volume": result.volume,
            "min_gap": result.min_gap, "min_gap_x": result.min_gap_x,
        }
    )
    lab = laboratory_scales(result)
    if lab is not None:
        table["t_s"] = table["t"] * lab.tau_s
        table["x_minus_mm"] = table["x_minus"] * lab.length_mm
        table["x_plus_mm"] = table["x_plus"] * lab.length_mm
    return table


@dataclass(frozen=True)
class Scales:
    """A laboratory run's scales: tau_c in seconds, L and H0 in millimetres."""

    tau_s: float
    length_mm: float
    half_gap_mm: float


def laboratory_scales(result: Result) -> Scales | None:
    """The scales of a laboratory run, ``None`` for a dimensionless one."""
    lab = result.scene.get("laboratory")
    tau = result.derived.get("capillary_time_s")
    if not lab or tau is None:
        return None
    return Scales(tau_s=float(tau), length_mm=1e3 * float(lab["length"]),
                  half_gap_mm=0.5e3 * float(lab["wall_separation"]))
