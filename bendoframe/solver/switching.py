"""State changes during a run: non-terminal events after which the run goes on.

A :class:`Switch` changes a discrete state of the system (a meniscus pinning or
unpinning) where its ``g(t, y)`` falls through zero. The right-hand side then changes
discontinuously, so the integrator is restarted from the event point when
``Switch.restart`` is true; a switch that leaves the right-hand side as it was (a
reversal with no hysteresis window) is recorded without touching the solver.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from bendoframe.interfaces.events import Switch
from bendoframe.toolkit.roots import bracketed_root

#: More state changes than this at one instant is chattering: the run fails, loudly.
MAX_SWITCHES_AT_ONE_TIME = 8
#: Steps after a state change before a switch that has not yet been positive may fire.
#: Restarting from an interpolated state excites the scheme's fast modes for a few tiny
#: steps; ``g`` (a meniscus speed, or a pressure from fourth differences) follows that
#: transient, so its sign right after a change says nothing about the new state.
SETTLE_STEPS = 3


@dataclass(frozen=True)
class StateChange:
    """One change of state: the time, which meniscus, the mode before (``None`` at t = 0) and after."""

    t: float
    side: str
    before: str | None
    after: str

    def as_dict(self) -> dict:
        return asdict(self)


class ChatteringError(RuntimeError):
    """The state changed back and forth at one instant without the run advancing."""


class Switching:
    """Watches a system's switches on each step's dense output and applies the first to fire.

    A switch is *armed* where its ``g`` is positive; it fires when ``g`` then falls to zero
    or below. A switch created by a state change starts near zero: if its ``g`` is still
    not positive after :data:`SETTLE_STEPS` steps (and some time), the new state was
    inconsistent from the start and the switch fires then.
    """

    def __init__(self, system) -> None:
        self.system = system
        self.switches: list[Switch] = system.switches()
        self._renew()
        self.changes: list[StateChange] = []
        self._last_t: float | None = None
        self._repeats = 0

    def first(self, dense, t_from: float, t_to: float) -> tuple[Switch, float] | None:
        """The earliest switch that fires in (t_from, t_to], with its time."""
        found = None
        y_from, y_to = dense(t_from), dense(t_to)
        self.age += 1
        for i, sw in enumerate(self.switches):
            g_to = sw.g(t_to, y_to)
            if g_to > 0.0:
                self.armed[i] = True
                continue
            if sw.g(t_from, y_from) > 0.0:
                g = lambda s, sw=sw: sw.g(s, dense(s))
                t = bracketed_root(g, t_from, t_to, xtol=1e-14)
            elif not self.armed[i] and self.age > SETTLE_STEPS and t_to > self.since:
                t = t_to
            else:
                continue
            if found is None or t < found[1]:
                found = (sw, t)
        return found

    def follow(self, system) -> None:
        """Watch ``system`` from here on: the same discrete state in another state layout (a
        new resolution), its switches armed as they were."""
        self.system = system
        self.switches = system.switches()

    def _renew(self, t: float = 0.0) -> None:
        self.armed = [False] * len(self.switches)
        self.age = 0
        self.since = t

    def apply(self, switch: Switch, t: float) -> bool:
        """Apply ``switch`` at ``t``, record it, and return whether the solver must restart."""
        self._repeats = self._repeats + 1 if t == self._last_t else 0
        if self._repeats >= MAX_SWITCHES_AT_ONE_TIME:
            raise ChatteringError(f"{self._repeats} state changes at t={t:.6g} without progress")
        self._last_t = t
        switch.apply()
        self.changes.append(StateChange(float(t), switch.side, switch.before, switch.after))
        self.switches = self.system.switches()
        self._renew(t)
        return switch.restart
