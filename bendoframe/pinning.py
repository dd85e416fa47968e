"""Contact-angle hysteresis as integrator events: when a meniscus pins, unpins or turns.

For a :class:`~bendoframe.interfaces.PinningLaw`, each meniscus is in one mode at a time
(advancing, receding or pinned) and the discretiser imposes that mode's condition. The
switches out of the present modes are

* a moving meniscus stops: its outward speed ``v`` (dx_+/dt at x_+, -dx_-/dt at x_-)
  falls to zero; it pins, or, with no window, turns round at once;
* a pinned meniscus unpins: the pressure ``p`` the drop needs there to hold it still
  rises above p_a (it advances) or falls below p_r (it recedes).

The trapping this produces is the phenomenon of Bradley, Hewitt & Vella, Phys. Rev.
Fluids 6, 114003 (2021); these switching rules are this package's formulation of it, not
taken from that paper. The system must provide ``modes`` (a dict Side -> MeniscusMode),
``outward_velocity(side, t, y)``, ``pinned_pressure(side, t, y)`` and
``meniscus_state(side, t, y)``.
"""

from __future__ import annotations

from functools import partial

from .events import Event
from .interfaces import MeniscusMode, PinningLaw, PluginConfigError, Side
from .status import Status
from .switching import Switch

ADVANCING, RECEDING, PINNED = MeniscusMode.ADVANCING, MeniscusMode.RECEDING, MeniscusMode.PINNED


def initial_mode(law: PinningLaw, state, pinned_pressure: float) -> MeniscusMode:
    """The mode at t = 0: pinned if the pressure that holds it still lies in the window."""
    p_r, p_a = (float(p.real) for p in law.window(state))
    if p_r > p_a:
        raise PluginConfigError(
            "physics.wetting: the receding pressure exceeds the advancing one; "
            "physics.bendability and cos(theta_ref) must have the same sign"
        )
    if pinned_pressure > p_a:
        return ADVANCING
    if pinned_pressure < p_r:
        return RECEDING
    return PINNED


def _set(system, side: Side, mode: MeniscusMode) -> None:
    system.modes[side] = mode


def _window_margin(system, side: Side, index: int, sign: float, t: float, y) -> float:
    """``sign * (p_pinned - window[index])``: positive while a pinned meniscus stays put."""
    window = system.model.wetting.window(system.meniscus_state(side, t, y))
    return sign * (system.pinned_pressure(side, t, y) - float(window[index].real))


def _outward(system, side: Side, sign: float, t: float, y) -> float:
    return sign * system.outward_velocity(side, t, y)


def pinning_switches(system) -> list[Switch]:
    """The switches out of ``system``'s present meniscus modes."""
    law: PinningLaw = system.model.wetting
    window = law.has_window()
    out: list[Switch] = []
    for side in (Side.MINUS, Side.PLUS):
        mode = system.modes[side]
        if mode is PINNED:
            targets = ((ADVANCING, 1, -1.0), (RECEDING, 0, 1.0))
            for after, index, sign in targets:
                out.append(
                    Switch(
                        side.value,
                        mode.value,
                        after.value,
                        partial(_window_margin, system, side, index, sign),
                        partial(_set, system, side, after),
                    )
                )
        else:
            after = PINNED if window else (RECEDING if mode is ADVANCING else ADVANCING)
            out.append(
                Switch(
                    side.value,
                    mode.value,
                    after.value,
                    partial(_outward, system, side, 1.0 if mode is ADVANCING else -1.0),
                    partial(_set, system, side, after),
                    restart=window,
                )
            )
    return out


def at_rest_event(system) -> Event:
    """``pinned``: both menisci pinned and the pressures that hold them equal to
    ``rest_tolerance * |nu|`` (a pinned drop relaxes to a uniform pressure: trapped)."""
    tol = system.model.wetting.rest_tolerance * abs(system.model.bendability)

    def at_rest(y, t):
        gap = system.pinned_pressure(Side.PLUS, t, y) - system.pinned_pressure(Side.MINUS, t, y)
        return gap * gap - tol * tol

    return Event(Status.PINNED, at_rest, uses_time=True)
