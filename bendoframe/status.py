"""How a run ends."""

from enum import Enum


class Status(str, Enum):
    """The named end of a run; ``failed`` carries the solver's message in the result."""

    REACHED_END = "reached_end"  # x_+ = 1: the drop reached the free end
    WALLS_TOUCH = "walls_touch"  # the smallest half-gap fell below the scene's threshold
    REACHED_CLAMP = "reached_clamp"  # x_- = 0
    EQUILIBRIUM = "equilibrium"  # the menisci stopped moving (a support without a free end)
    T_END = "t_end"  # the requested end time
    EVAPORATED = "evaporated"  # the drop shrank to the evaporation effect's end volume
    PINNED = "pinned"  # both menisci pinned and the drop at rest: trapped by hysteresis
    FAILED = "failed"  # the integrator gave up, or the state left the physical range
    INTERRUPTED = "interrupted"  # stopped by the user (Ctrl-C, SIGTERM): the path so far is kept
