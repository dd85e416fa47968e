"""Wetting laws whose menisci can pin (contact-angle hysteresis).

A meniscus with advancing angle theta_a and receding angle theta_r <= theta_a has three
modes (:class:`~bendoframe.interfaces.wetting.MeniscusMode`):

* advancing (moving out of the drop): the pressure is the advancing one, p_a;
* receding (moving into the drop): the pressure is the receding one, p_r;
* pinned: the meniscus holds still (dx_m/dt = 0 replaces the pressure condition, eq. S17)
  while the pressure the drop then needs there stays in the window p_r <= p <= p_a.

Physically p = -gamma cos(theta) / h, and theta_a >= theta_r gives p_a >= p_r whatever
the wettability. The discretiser imposes the mode's condition; the switches between modes
are integrator events (:mod:`bendoframe.interfaces.pinnable`), never branches inside the right-hand side.
"""

from __future__ import annotations

from abc import abstractmethod

from bendoframe.interfaces.wetting import MeniscusMode, MeniscusState, WettingLaw


class PinningLaw(WettingLaw):
    """A wetting law with a pinned mode and a pressure window (p_r, p_a) at each meniscus."""

    #: With both menisci pinned, the drop is at rest (trapped, status ``pinned``) once
    #: |p_+ - p_-| < rest_tolerance * |nu|: a pinned drop relaxes to a uniform pressure.
    rest_tolerance: float = 1e-4

    @abstractmethod
    def window(self, state: MeniscusState) -> tuple[complex, complex]:
        """The receding and advancing pressures ``(p_r, p_a)``, ``p_r <= p_a``, at this meniscus."""

    def pressure(self, state: MeniscusState) -> complex:
        """The moving meniscus's pressure: p_a when advancing, p_r when receding."""
        if state.mode is MeniscusMode.ADVANCING:
            return self.window(state)[1]
        if state.mode is MeniscusMode.RECEDING:
            return self.window(state)[0]
        raise ValueError(
            f"a {state.mode.value if state.mode else 'mode-less'} meniscus has no imposed "
            "pressure: the discretiser must impose dx/dt = 0 there"
        )

    def has_window(self) -> bool:
        """False when p_r = p_a identically (no hysteresis): a meniscus then never pins."""
        return True
