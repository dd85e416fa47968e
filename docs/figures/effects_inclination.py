"""Figure: t_0.7 against the along-channel gravity Bo sin(beta) (docs/effects/inclination.md).

Run from the repository root: ``python docs/figures/effects_inclination.py``.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from effects_common import NU, NUMERICS, V, X, run, save
from scipy.integrate import quad


def t07(gravity: float) -> float | None:
    """t_0.7 with Bo sin(beta) = gravity (beta = +-30 degrees)."""
    effect = {
        "name": "inclination",
        "bond": abs(gravity) / 0.5,
        "angle": 30.0 if gravity >= 0 else -30.0,
    }
    return run({"effects": [effect]}, t_end=50.0).t_X(X)


def small_drop(gravity: float) -> float:
    """The supplement's small-drop law with gravity: dx/dt = |nu| V x^2 / 6 + Bo sin(beta) / 3."""
    speed = lambda x: abs(NU) * V * x * x / 6.0 + gravity / 3.0
    if speed(X) <= 0.0:
        return np.nan
    return quad(lambda x: 1.0 / speed(x), X, 1.0)[0]


def main() -> Path:
    g = np.linspace(-0.3, 0.6, 10)
    numeric = np.array([np.nan if (t := t07(v)) is None else t for v in g])
    fine = np.linspace(g[0], g[-1], 200)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(g, numeric, "o-", label=f"finite volume ({NUMERICS['discretiser']['cells']} cells)")
    ax.plot(fine, [small_drop(v) for v in fine], "k--", label="small-drop law (V << 1)")
    ax.set(
        xlabel=r"Bo sin$\beta$",
        ylabel=r"$t_{0.7}$ / $\tau_c$",
        yscale="log",
        title=rf"Inclination, $\nu$ = {NU:g}, $\hat V$ = {V:g}",
    )
    ax.legend()
    return save(fig, __file__)


if __name__ == "__main__":
    print(main())
