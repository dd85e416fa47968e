"""The trapping paper's set-up (Bradley, Hewitt & Vella, PRF 6, 114003, 2021) as scenes.

A meniscus advances at p_a = -nu / h and recedes at p_r = -nu (1 + lambda) / h (eq. S17
with a window of angles): in the ``hysteresis`` plugin, theta_r = 0 and
theta_a = theta_ref = arccos(1 / (1 + lambda)). Their examples are drops of V_hat = 0.2
released from rest on a clamped/free strip.
"""

from __future__ import annotations

import copy
import math
from typing import Any

VOLUME = 0.2
#: The spectral-pressure setting of the anchor runs: the trapped position agrees with
#: finite volumes at 100 cells to 1e-6 (docs/trapping.md), about a second a run.
NUMERICS = {"discretiser": {"name": "spectral-pressure", "degree": 12}, "rtol": 1e-6, "atol": 1e-9}


def authors_law(lam: float) -> dict[str, Any]:
    """The ``hysteresis`` plugin's parameters for the authors' hysteresis parameter lambda."""
    theta = math.degrees(math.acos(1.0 / (1.0 + lam)))
    return {"name": "hysteresis", "theta_advancing": theta, "theta_receding": 0.0, "theta_ref": theta}


def authors_scene(x_plus: float, nu: float, lam: float, t_end: float,
                  numerics: dict[str, Any] | None = None) -> dict[str, Any]:
    """A drop of their volume released at ``x_plus`` with their law (a raw scene mapping)."""
    return {
        "drop": {"volume": VOLUME, "x_plus": x_plus},
        "physics": {"bendability": nu, "wetting": authors_law(lam)},
        "numerics": copy.deepcopy(NUMERICS if numerics is None else numerics),
        "run": {"t_end": t_end},
    }
