"""How a run ends."""

from __future__ import annotations

from enum import Enum


class Status(str, Enum):
    """The named end of a run; ``failed`` carries the solver's message in the result.

    A drop that reaches an end of the channel ends the run with the end it reached, x = 0 or
    x = 1, whichever end the support leaves free: the statuses name positions, not roles.
    """

    REACHED_X1 = "reached_x1"  # a meniscus reached x = 1 (on the paper's strip, its free end)
    REACHED_X0 = "reached_x0"  # a meniscus reached x = 0 (on the paper's strip, its clamp)
    WALLS_TOUCH = "walls_touch"  # the smallest half-gap fell below the scene's threshold
    EQUILIBRIUM = "equilibrium"  # the menisci stopped moving: the drop is at rest
    T_END = "t_end"  # the requested end time
    EVAPORATED = "evaporated"  # the drop shrank to the evaporation effect's end volume
    PINNED = "pinned"  # the drop at rest with a meniscus pinned: trapped by hysteresis
    FAILED = "failed"  # the integrator gave up, or the state left the physical range
    INTERRUPTED = "interrupted"  # stopped by the user (Ctrl-C, SIGTERM): the path so far is kept

    @property
    def end(self) -> int | None:
        """The end of the channel this status says a drop reached (0 or 1), else ``None``."""
        return {Status.REACHED_X0: 0, Status.REACHED_X1: 1}.get(self)

    @classmethod
    def read(cls, value: str) -> Status:
        """The status written as ``value``, including the names files written before the
        statuses named the end they reached used (``reached_end`` for x = 1,
        ``reached_clamp`` for x = 0)."""
        return cls(_FORMER_NAMES.get(value, value))


#: Statuses as result files and sweep records wrote them before they named positions.
_FORMER_NAMES = {"reached_end": "reached_x1", "reached_clamp": "reached_x0"}
