"""Checks of wetting laws: finite, real and holomorphic pressures."""

from __future__ import annotations

from itertools import product
from typing import Any

import numpy as np

from bendoframe.interfaces import MeniscusState, Side, WettingLaw
from bendoframe.interfaces.pinning import PinningLaw
from bendoframe.interfaces.wetting import MeniscusMode
from bendoframe.testing.params import instance


def _meniscus_states(law: WettingLaw) -> list[MeniscusState]:
    modes = (
        (MeniscusMode.ADVANCING, MeniscusMode.RECEDING) if isinstance(law, PinningLaw) else (None,)
    )
    return [
        MeniscusState(side=side, x=x, h=h, h_x=h_x, t=t, bendability=nu, mode=mode)
        for side, (x, h, h_x), t, nu, mode in product(
            Side,
            [(0.4, 0.8, -0.3), (0.7, 1.1, 0.2), (0.95, 0.05, 0.0)],
            (0.0, 3.0),
            (5.0, -0.5),
            modes,
        )
    ]


def pressures(law: WettingLaw) -> np.ndarray:
    return np.array([complex(law.pressure(s)) for s in _meniscus_states(law)])


def check_wetting_law(cls: type[WettingLaw], params: dict[str, Any] | None = None) -> None:
    """Finite, real pressures on a spread of meniscus states; holomorphic in h.

    The finite-volume scheme differentiates its right-hand side by complex step, so a
    wetting law must accept a complex gap ``h`` and be analytic in it: the imaginary part
    of ``p(h + i e)`` / e must be dp/dh (compared with a central difference).
    """
    law = instance(cls, params)
    p = pressures(law)
    assert np.all(np.isfinite(p)) and np.all(p.imag == 0.0), (
        f"{cls.name}: pressures must be finite and real"
    )
    eps, dh = 1e-20, 1e-6
    for state in _meniscus_states(law)[::3]:
        complex_step = complex(law.pressure(_with_h(state, state.h + 1j * eps))).imag / eps
        central = (
            complex(law.pressure(_with_h(state, state.h + dh))).real
            - complex(law.pressure(_with_h(state, state.h - dh))).real
        ) / (2 * dh)
        # central differences: O(dh^2 p''') ~ 1e-12 / h^4 relative; 1e-6 is far above that
        assert abs(complex_step - central) <= 1e-6 * (1.0 + abs(central)), (
            f"{cls.name}: pressure is not holomorphic in h (complex step {complex_step:.6g}, "
            f"central difference {central:.6g}); avoid abs, float() and branches on h"
        )
    _check_pressures_together(cls, law, eps)
    if isinstance(law, PinningLaw):
        # A law with angles ties the sign of nu to cos(theta_ref); examples are wetting.
        for state in (s for s in _meniscus_states(law) if s.bendability > 0.0):
            p_r, p_a = law.window(state)
            assert p_r.real <= p_a.real, f"{cls.name}: window (p_r, p_a) must have p_r <= p_a"


def _check_pressures_together(cls: type[WettingLaw], law: WettingLaw, eps: float) -> None:
    """``pressures`` on arrays (a law's own, or the default loop) is ``pressure`` state by
    state, in its value and in its complex-step slope."""
    states = _meniscus_states(law)
    for key in dict.fromkeys((s.side, s.mode, s.bendability) for s in states):
        group = [s for s in states if (s.side, s.mode, s.bendability) == key]
        t, x, h, h_x = (np.array([getattr(s, name) for s in group]) for name in ("t", "x", "h", "h_x"))
        side, mode, nu = key
        together = np.asarray(law.pressures(side, t, x, h + 1j * eps, h_x, nu, mode), dtype=complex)
        alone = np.array([complex(law.pressure(_with_h(s, s.h + 1j * eps))) for s in group])
        for part, scale in ((np.real, 1.0), (np.imag, 1.0 / eps)):  # the value, then dp/dh
            a, b = part(together) * scale, part(alone) * scale
            # the same formula evaluated on arrays: they differ by rounding only, ~1e-16 relative
            assert together.shape == alone.shape and np.all(np.abs(a - b) <= 1e-13 * (1.0 + np.abs(b))), (
                f"{cls.name}: pressures({side.value}, ...) on arrays differs from pressure() state by state"
            )


def _with_h(state: MeniscusState, h: complex) -> MeniscusState:
    return MeniscusState(
        state.side, state.x, h, state.h_x, state.t, state.bendability, state.mode
    )
