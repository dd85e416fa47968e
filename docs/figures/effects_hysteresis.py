"""Figure: trapping by contact-angle hysteresis (docs/effects/hysteresis.md).

Left: x_+(t) for several windows theta_a - theta_r about 30 degrees, with the pinning
events marked. Right: where the front ends (x_+ = 1: it reached the end) against the window.
Run from the repository root: ``python docs/figures/effects_hysteresis.py``.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from effects_common import run as run_with
from effects_common import save

import bendoframe as bf

REF = 30.0


def run(window: float) -> bf.Result:
    law = {
        "name": "hysteresis",
        "theta_advancing": REF + window / 2,
        "theta_receding": REF - window / 2,
        "theta_ref": REF,
    }
    return run_with({"wetting": law}, t_end=50.0)


def main() -> Path:
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.5))
    for window in (0.0, 2.0, 6.0, 20.0):
        r = run(window)
        (line,) = left.plot(r.t, r.x_plus, label=f"{window:g}°: {r.status.value}")
        pins = [c["t"] for c in r.state_changes if c["side"] == "plus" and c["after"] == "pinned"]
        left.plot(pins, np.interp(pins, r.t, r.x_plus), "x", color=line.get_color())
    left.set(xlabel=r"$t$ / $\tau_c$", ylabel=r"$x_+$", title=r"front meniscus (x: front pins)")
    left.legend(fontsize=8)
    windows = np.linspace(0.0, 20.0, 11)
    ends = [run(w) for w in windows]
    right.plot(windows, [r.x_plus[-1] for r in ends], "o-")
    for w, r in zip(windows, ends):
        if r.status is bf.Status.PINNED:
            right.plot(w, r.x_plus[-1], "rs")
    right.set(
        xlabel=r"$\theta_a - \theta_r$ (degrees)",
        ylabel=r"final $x_+$",
        title=r"trapped (red) or at the end, $\nu$ = 5, $\hat V$ = 0.3",
    )
    return save(fig, __file__)


if __name__ == "__main__":
    print(main())
