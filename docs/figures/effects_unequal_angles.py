"""Figure: t_0.7 against the difference of the two contact angles (docs/effects/unequal-angles.md).

Run from the repository root: ``python docs/figures/effects_unequal_angles.py``.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from effects_common import NU, X, save
from effects_common import run as run_with

import bendoframe as bf

REF = 30.0


def run(delta: float) -> bf.Result:
    """theta_- = REF + delta / 2, theta_+ = REF - delta / 2 (delta > 0: the front wets more)."""
    law = {
        "name": "unequal-angles",
        "theta_minus": REF + delta / 2,
        "theta_plus": REF - delta / 2,
        "theta_ref": REF,
    }
    return run_with({"wetting": law}, t_end=20.0)


def main() -> Path:
    deltas = np.linspace(-6.0, 10.0, 9)
    results = [run(d) for d in deltas]
    t = [np.nan if r.t_X(X) is None else r.t_X(X) for r in results]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(deltas, t, "o-")
    for d, r in zip(deltas, results):
        if r.t_X(X) is None:
            ax.annotate(r.status.value, (d, ax.get_ylim()[0]), rotation=90, fontsize=7, va="bottom")
    ax.set(
        xlabel=r"$\theta_- - \theta_+$ (degrees)",
        ylabel=r"$t_{0.7}$ / $\tau_c$",
        title=rf"Unequal angles about $\theta_{{ref}}$ = {REF:g}°, $\nu$ = {NU:g}",
    )
    return save(fig, __file__)


if __name__ == "__main__":
    print(main())
