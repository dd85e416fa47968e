"""Systems whose menisci can pin: what a discretiser provides for a :class:`PinningLaw`.

For a :class:`~bendoframe.interfaces.pinning.PinningLaw`, each meniscus is in one mode at a
time (advancing, receding or pinned) and the discretiser imposes that mode's condition: the
law's pressure (eq. S17) at a moving meniscus, dx_m/dt = 0 at a pinned one. The switches out
of the present modes are integrator events, never branches inside the right-hand side:

* a moving meniscus stops: its outward speed ``v`` (dx_+/dt at x_+, -dx_-/dt at x_-)
  falls to zero; it pins, or, with no window (p_r = p_a), turns round at once;
* a pinned meniscus unpins: the pressure ``p`` the drop needs there to hold it still
  rises above p_a (it advances) or falls below p_r (it recedes);
* both pinned, the drop is at rest (trapped, status ``pinned``) once the two pressures that
  hold it agree to ``rest_tolerance * |nu|``: a pinned drop relaxes to a uniform pressure.

The trapping this produces is the phenomenon of Bradley, Hewitt & Vella, Phys. Rev.
Fluids 6, 114003 (2021); these switching rules are this package's formulation of it, not
taken from that paper. A scheme implements :meth:`PinnableSystem.meniscus_state` and
:meth:`PinnableSystem.pinned_pressure`, calls :meth:`PinnableSystem.start_pinning` when it
is built for a pinning law, and imposes :attr:`PinnableSystem.modes`; the rules here do the rest.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from functools import partial

import numpy as np

from bendoframe.interfaces.events import Event, Switch
from bendoframe.interfaces.params import PluginConfigError
from bendoframe.interfaces.pinning import PinningLaw
from bendoframe.interfaces.status import Status
from bendoframe.interfaces.system import System
from bendoframe.interfaces.wetting import MeniscusMode, MeniscusState, Side

ADVANCING, RECEDING, PINNED = MeniscusMode.ADVANCING, MeniscusMode.RECEDING, MeniscusMode.PINNED


class PinnableSystem(System):
    """A system that can hold either meniscus pinned (a mixin beside the system's form).

    The system's ``model.wetting`` is the pinning law.

    Attributes
    ----------
    modes : dict[Side, MeniscusMode] or None
        The present mode of each meniscus, which the right-hand side imposes; ``None`` when
        the wetting law does not pin (the system then has no switches and runs the paper's
        equations untouched). The switches change it during a run.
    initial_modes : Mapping[Side, MeniscusMode]
        The modes at t = 0 (empty unless the law pins), recorded as the first state changes.
    """

    modes: dict[Side, MeniscusMode] | None = None

    @abstractmethod
    def meniscus_state(self, side: Side, t: float, y: np.ndarray) -> MeniscusState:
        """The wetting law's (real) view of the meniscus ``side`` in its present mode."""

    @abstractmethod
    def pinned_pressure(self, side: Side, t: float, y: np.ndarray) -> float:
        """The pressure w_xxxx at the meniscus ``side``: while it is pinned, the pressure
        that holds it still (the window test compares it with (p_r, p_a))."""

    def outward_velocity(self, side: Side, t: float, y: np.ndarray) -> float:
        """The meniscus speed out of the drop: -dx_-/dt at x_-, dx_+/dt at x_+."""
        minus, plus = self.meniscus_speeds(t, y)
        return float(np.real(-minus if side is Side.MINUS else plus))

    def is_pinned(self, side: Side) -> bool:
        """True when the meniscus ``side`` is pinned now."""
        return self.modes is not None and self.modes[side] is PINNED

    def rest_status(self) -> Status:
        """``pinned`` when the drop comes to rest with a meniscus pinned (trapped by hysteresis;
        the other meniscus has crept to its own pinning pressure), else ``equilibrium``."""
        if self.modes is not None and any(mode is PINNED for mode in self.modes.values()):
            return Status.PINNED
        return Status.EQUILIBRIUM

    def start_pinning(self, initial_state: Callable[[], np.ndarray]) -> np.ndarray:
        """Choose each meniscus's mode at t = 0 and return the initial state for them.

        Each meniscus starts pinned if the pressure that holds it still, with both held,
        lies in the law's window; else it advances (above p_a) or recedes (below p_r).
        ``initial_state()`` is the state at t = 0 for the present :attr:`modes`.
        """
        if self.model.bendability == 0.0:
            raise PluginConfigError("physics.wetting: a pinning wetting law needs bendability != 0")
        law: PinningLaw = self.model.wetting
        self.modes = {Side.MINUS: PINNED, Side.PLUS: PINNED}
        held = initial_state()
        found = {
            side: _initial_mode(law, self.meniscus_state(side, 0.0, held), self.pinned_pressure(side, 0.0, held))
            for side in Side
        }
        self.modes = found
        self.initial_modes = dict(found)
        return initial_state()

    def switches(self) -> list[Switch]:
        """The switches out of the present meniscus modes (none unless the law pins)."""
        if self.modes is None:
            return []
        window = self.model.wetting.has_window()
        out: list[Switch] = []
        for side in Side:
            mode = self.modes[side]
            if mode is PINNED:
                for after, index, sign in ((ADVANCING, 1, -1.0), (RECEDING, 0, 1.0)):
                    out.append(Switch(side.value, mode.value, after.value,
                                      partial(self._window_margin, side, index, sign),
                                      partial(self._set_mode, side, after)))
            else:
                after = PINNED if window else (RECEDING if mode is ADVANCING else ADVANCING)
                sign = 1.0 if mode is ADVANCING else -1.0
                out.append(Switch(side.value, mode.value, after.value,
                                  partial(self._outward, side, sign),
                                  partial(self._set_mode, side, after), restart=window))
        return out

    def extra_events(self) -> list[Event]:
        """``pinned`` while both menisci are pinned: the drop is trapped once at rest."""
        if self.modes is None or not all(m is PINNED for m in self.modes.values()):
            return []
        tol = self.model.wetting.rest_tolerance * abs(self.model.bendability)

        def at_rest(t: float, y: np.ndarray) -> float:
            gap = self.pinned_pressure(Side.PLUS, t, y) - self.pinned_pressure(Side.MINUS, t, y)
            return gap * gap - tol * tol

        return [Event(Status.PINNED, at_rest)]

    # -- the event functions -------------------------------------------------------------

    def _set_mode(self, side: Side, mode: MeniscusMode) -> None:
        self.modes[side] = mode

    def _window_margin(self, side: Side, index: int, sign: float, t: float, y: np.ndarray) -> float:
        """``sign * (p_pinned - window[index])``: positive while a pinned meniscus stays put."""
        window = self.model.wetting.window(self.meniscus_state(side, t, y))
        return sign * (self.pinned_pressure(side, t, y) - float(window[index].real))

    def _outward(self, side: Side, sign: float, t: float, y: np.ndarray) -> float:
        return sign * self.outward_velocity(side, t, y)


def _initial_mode(law: PinningLaw, state: MeniscusState, pinned_pressure: float) -> MeniscusMode:
    """The mode at t = 0: pinned if the pressure that holds the meniscus still is in the window."""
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
