"""Pinned menisci for the pressure scheme: its side of :class:`~bendoframe.interfaces.PinnableSystem`.

A pinned meniscus holds its position (its end row is the position, at zero rate) while its
pressure, an unknown of the scheme, is free; the tested balances, whose natural condition
is a vanishing flux relative to the meniscus, then make the flux there vanish. The pressure
that holds it still is that unknown end pressure itself.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces import MeniscusState, PinnableSystem, Side


class PinnedMenisci(PinnableSystem):
    """Mixed into :class:`~bendoframe_plugins.spectral_pressure.system.SpectralPressureSystem`."""

    def meniscus_state(self, side: Side, t: float, y: np.ndarray) -> MeniscusState:
        """The wetting law's view of one meniscus (real), in its present mode."""
        g = self.gaps(y, t)
        k = 0 if side is Side.MINUS else 2
        return MeniscusState(side=side, x=float(y[self.N + 1 + k // 2]), h=float(g.ends[k]), h_x=float(g.ends[k + 1]),
                             t=t, bendability=self.model.bendability, mode=self.modes[side])

    def pinned_pressure(self, side: Side, t: float, y: np.ndarray) -> float:
        """w_xxxx at the meniscus: the unknown end pressure (while pinned, what holds it still)."""
        return float(np.real(y[0] if side is Side.MINUS else y[self.N]))
