"""Pinned menisci for the pressure scheme: what :mod:`bendoframe.pinning` asks of a system.

A pinned meniscus holds its position (its end row is the position, at zero rate) while its
pressure, an unknown of the scheme, is free; the tested balances, whose natural condition
is a vanishing flux relative to the meniscus, then make the flux there vanish. The pressure
that holds it still is that unknown end pressure itself.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import MeniscusMode, MeniscusState, PluginConfigError, Side
from bendoframe.pinning import initial_mode, pinning_switches


class PinnedMenisci:
    """Mixed into :class:`~plugins.spectral_pressure.system.SpectralPressureSystem`."""

    def _start_pinning(self) -> np.ndarray:
        """Each meniscus starts pinned if the pressure that holds it still is in its window;
        returns the initial state for the modes found."""
        if self.mobility == 0.0:
            raise PluginConfigError("physics.wetting: a pinning wetting law needs bendability != 0")
        self.modes = {Side.MINUS: MeniscusMode.PINNED, Side.PLUS: MeniscusMode.PINNED}
        held = self._initial_state()
        for side in Side:
            self.modes[side] = initial_mode(self.model.wetting, self.meniscus_state(side, 0.0, held),
                                            self.pinned_pressure(side, 0.0, held))
        self.initial_modes = dict(self.modes)
        return self._initial_state()

    def _pinned(self, side: Side) -> bool:
        return self.modes is not None and self.modes[side] is MeniscusMode.PINNED

    def meniscus_state(self, side: Side, t: float, y: np.ndarray) -> MeniscusState:
        """The wetting law's view of one meniscus (real), in its present mode."""
        g = self.gaps(y, t)
        k = 0 if side is Side.MINUS else 2
        return MeniscusState(side=side, x=float(y[self.N + 1 + k // 2]), h=float(g.ends[k]), h_x=float(g.ends[k + 1]),
                             t=t, bendability=self.model.bendability, mode=self.modes[side])

    def pinned_pressure(self, side: Side, t: float, y: np.ndarray) -> float:
        """w_xxxx at the meniscus: the unknown end pressure (while pinned, what holds it still)."""
        return float(np.real(y[0] if side is Side.MINUS else y[self.N]))

    def outward_velocity(self, side: Side, t: float, y: np.ndarray) -> float:
        """The meniscus speed out of the drop: -dx_-/dt at x_-, dx_+/dt at x_+."""
        minus, plus = self.meniscus_speeds(t, y)
        return -minus if side is Side.MINUS else plus

    def switches(self) -> list:
        return [] if self.modes is None else pinning_switches(self)
