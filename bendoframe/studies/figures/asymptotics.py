"""The small-drop limit the figures are compared with (supplement, "Asymptotics for small
droplets").

For V_hat << 1 the drop acts on the strips as a point force at x_+, the strips bend as a
cantilever (eq. E:solutionf) and the front obeys dx_+/dt = |nu| V_hat x_+^2 / 6, so

    t_X = 6 (1 - X) / (|nu| V_hat X)                    (eq. E:asy_result; main text eq. 7)

which for X = 0.7 is t_0.7 = 2.5714... / (|nu| V_hat).
"""

from __future__ import annotations

import numpy as np


def small_volume_prefactor(X: float) -> float:
    """6 (1 - X) / X: the limit of |nu| V_hat t_X as V_hat -> 0 (2.5714 for X = 0.7)."""
    if not 0.0 < X < 1.0:
        raise ValueError(f"X must lie in 0 < X < 1 (got {X})")
    return 6.0 * (1.0 - X) / X


def small_volume_t_X(X: float, nu, volume):
    """t_X = 6 (1 - X) / (|nu| V_hat X) for V_hat << 1 (eq. E:asy_result)."""
    return small_volume_prefactor(X) / (np.abs(nu) * np.asarray(volume, dtype=float))
