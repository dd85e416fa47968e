"""The arrays of one run, declared once: the controller fills them, a result holds and saves them."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from bendoframe.interfaces import Status, System
from bendoframe.interfaces.resolution import SpatialError


@dataclass
class RunArrays:
    """What a run computed: one entry per recorded state (every accepted step, every state
    change), and the wall profiles h(profile_x) at the times ``profile_t`` beside the
    undeformed half-gap h0(profile_x) they deflect from (the geometry's).

    ``x_minus``, ``x_plus``, their speeds and ``volume`` are the drop's (a train's: its
    outermost menisci, and all its liquid); the ``drop_`` arrays hold every drop of the scene,
    one column each in the scene's order, NaN where a drop no longer exists (merged into the
    drop before it, or gone from the channel)."""

    t: np.ndarray
    x_minus: np.ndarray
    x_plus: np.ndarray
    dx_minus: np.ndarray
    dx_plus: np.ndarray
    volume: np.ndarray
    min_gap: np.ndarray
    min_gap_x: np.ndarray
    #: The deflection w = h - h0 where the gap is smallest (h0 the undeformed channel there).
    min_gap_deflection: np.ndarray
    #: The scheme's resolution at each state (NaN for a scheme without one), and its own
    #: estimate of its relative spatial error there, of the rates and of the narrowest gap
    #: (NaN where the scheme makes none).
    resolution: np.ndarray
    rate_error: np.ndarray
    gap_error: np.ndarray
    drop_x_minus: np.ndarray
    drop_x_plus: np.ndarray
    drop_dx_minus: np.ndarray
    drop_dx_plus: np.ndarray
    drop_volume: np.ndarray
    profile_t: np.ndarray
    profile_x: np.ndarray
    profile_h: np.ndarray
    #: The undeformed half-gap h0 at ``profile_x``: w = profile_h - profile_h0 is the deflection.
    profile_h0: np.ndarray = field(default_factory=lambda: np.empty(0))

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The array fields, in order (the keys a result file stores)."""
        return tuple(f.name for f in fields(RunArrays))

    def arrays(self) -> dict[str, np.ndarray]:
        """The array fields by name."""
        return {name: np.asarray(getattr(self, name)) for name in self.names()}


@dataclass
class Trajectory(RunArrays):
    """One run's arrays with how it ended: the status, why, the solver's work, the final
    state (the state changes of a pinning law in time order, the modes at t = 0 first)."""

    status: Status = Status.T_END
    message: str = ""
    stats: dict[str, int] = field(default_factory=dict)
    wall_s: float = 0.0
    state_changes: list[dict] = field(default_factory=list)
    y_final: np.ndarray | None = None
    #: Where the run went on in another system (a new resolution), in time order.
    transitions: list[dict] = field(default_factory=list)


_PATH = ("t", "x_minus", "x_plus", "dx_minus", "dx_plus", "volume", "min_gap", "min_gap_x",
         "min_gap_deflection", "resolution", "rate_error", "gap_error")
_DROPS = ("drop_x_minus", "drop_x_plus", "drop_dx_minus", "drop_dx_plus", "drop_volume")


@dataclass
class Recorder:
    """Collects the path of :class:`RunArrays` while a run goes on, for a scene of ``drops`` drops."""

    drops: int = 1
    columns: dict[str, list[float]] = field(default_factory=lambda: {name: [] for name in _PATH})
    per_drop: dict[str, list[np.ndarray]] = field(default_factory=lambda: {name: [] for name in _DROPS})

    def state(self, system: System, t: float, y: np.ndarray, error: SpatialError | None = None) -> None:
        """Record the state ``y`` of ``system`` at ``t``, with the system's estimate of its
        spatial error there (``error``, if it made one)."""
        xm, xp = system.menisci(y)
        gap, where = system.min_gap(y)
        back, front = (float(np.real(v)) for v in system.meniscus_speeds(t, y))
        resolution = math.nan if system.resolution is None else float(system.resolution)
        rates, gaps = (math.nan, math.nan) if error is None else (float(error.rates), float(error.gap))
        deflection = gap - float(system.model.geometry.h0(np.array([where]))[0])
        values = (float(t), xm, xp, back, front, system.volume(y), gap, where, deflection, resolution, rates, gaps)
        self.row(system, values, y)

    def row(self, system: System, values: tuple[float, ...], y: np.ndarray) -> None:
        """Record one state from its path values, in :data:`_PATH`'s order (the batched
        integrator evaluates them for many cases at once)."""
        c = self.columns
        for name, value in zip(_PATH, values):
            c[name].append(value)
        xm, xp, back, front = values[1:5]
        if self.drops == 1:  # the drop is the system: its columns are the path's
            for name, value in zip(_DROPS, (xm, xp, back, front, values[5])):
                self.per_drop[name].append((value,))
        elif len(system.labels) == 1:
            self._drops(system, [[xm], [xp], [back], [front], [values[5]]])
        else:
            menisci, speeds = system.drop_menisci(y), system.drop_speeds(values[0], y)
            self._drops(system, [menisci[:, 0], menisci[:, 1], speeds[:, 0], speeds[:, 1], system.drop_volumes(y)])

    def _drops(self, system: System, columns: list) -> None:
        """Every drop's menisci, speeds and volume, in its scene column (NaN for the others)."""
        here = list(system.labels)
        for name, values in zip(_DROPS, columns):
            row = np.full(self.drops, np.nan)
            row[here] = values
            self.per_drop[name].append(row)

    @property
    def steps(self) -> int:
        """States recorded after the initial one."""
        return len(self.columns["t"]) - 1

    def arrays(self, profile_t: np.ndarray, profile_x: np.ndarray, profile_h: np.ndarray,
               profile_h0: np.ndarray) -> RunArrays:
        """The recorded path, with the wall profiles kept beside it and the undeformed half-gap."""
        drops = {name: np.array(rows).reshape(len(rows), self.drops) for name, rows in self.per_drop.items()}
        return RunArrays(**{name: np.array(v) for name, v in self.columns.items()}, **drops,
                         profile_t=profile_t, profile_x=profile_x, profile_h=profile_h, profile_h0=profile_h0)
