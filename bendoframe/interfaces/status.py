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

    def words(self, end_0: str = "x = 0", end_1: str = "x = 1", drop: str = "the drop") -> str:
        """How the run ended, in words: the one wording every report uses (the run's text
        summary, the figures' titles). ``end_0`` and ``end_1`` name the ends (e.g. "the free
        end x = L"), ``drop`` the drop that left (e.g. "the last drop" of a train)."""
        return _WORDS[self].format(end_0=end_0, end_1=end_1, drop=drop)

    @classmethod
    def read(cls, value: str) -> Status:
        """The status written as ``value``, including the names files written before the
        statuses named the end they reached used (``reached_end`` for x = 1,
        ``reached_clamp`` for x = 0)."""
        return cls(_FORMER_NAMES.get(value, value))


#: Each status in words (:meth:`Status.words`).
_WORDS = {
    Status.REACHED_X1: "{drop} left by {end_1}",
    Status.REACHED_X0: "{drop} left by {end_0}",
    Status.WALLS_TOUCH: "the walls touched",
    Status.EQUILIBRIUM: "the menisci came to rest",
    Status.T_END: "the run reached run.t_end",
    Status.EVAPORATED: "the drop evaporated to its end volume",
    Status.PINNED: "the drop came to rest with a meniscus pinned",
    Status.FAILED: "the run failed",
    Status.INTERRUPTED: "the run was interrupted",
}

#: Statuses as result files and sweep records wrote them before they named positions.
_FORMER_NAMES = {"reached_end": "reached_x1", "reached_clamp": "reached_x0"}
