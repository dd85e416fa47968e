"""Figure: t_0.7 against the line-force ratio lambda = H0 tan(theta) / L (docs/effects/line-force.md).

Run from the repository root: ``python docs/figures/effects_line_force.py``.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from effects_common import X, run, save

CASES = ((5.0, 0.3, 25), (1.0, 0.1, 10))  # (nu, V, cells)


def t07(nu: float, volume: float, cells: int, ratio: float) -> float:
    numerics = {"discretiser": {"name": "finite-volume", "cells": cells}, "rtol": 1e-6, "atol": 1e-9}
    effects = [{"name": "line-force", "ratio": ratio}]
    return run({"effects": effects}, nu=nu, volume=volume, numerics=numerics).t_X(X)


def main() -> Path:
    lam = np.linspace(0.0, 0.05, 6)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for nu, volume, cells in CASES:
        t = np.array([t07(nu, volume, cells, v) for v in lam])
        (line,) = ax.plot(lam, t / t[0], "o-", label=rf"$\nu$ = {nu:g}, $\hat V$ = {volume:g}")
        ax.plot(lam, volume / (volume + 2 * lam), "--", color=line.get_color(), lw=1)
    ax.set(
        xlabel=r"$\lambda = H_0 \tan\theta / L$",
        ylabel=r"$t_{0.7}(\lambda) / t_{0.7}(0)$",
        title=r"Line force (dashed: $\hat V / (\hat V + 2\lambda)$, small drops)",
    )
    ax.legend()
    return save(fig, __file__)


if __name__ == "__main__":
    print(main())
