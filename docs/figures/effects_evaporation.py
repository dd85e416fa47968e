"""Figure: the drop's volume and front under evaporation at several rates (docs/effects/evaporation.md).

Run from the repository root: ``python docs/figures/effects_evaporation.py``.
"""

from pathlib import Path

import matplotlib.pyplot as plt
from effects_common import V, save
from effects_common import run as run_with

import bendoframe as bf

RATES = (0.0, 0.05, 0.1, 0.2)


def run(rate: float) -> bf.Result:
    effect = {"name": "evaporation", "rate": rate, "end_fraction": 0.3}
    return run_with({"effects": [effect]})


def main() -> Path:
    fig, (left, right) = plt.subplots(1, 2, figsize=(8, 3.5))
    for rate in RATES:
        r = run(rate)
        label = f"E = {rate:g}: {r.status.value}"
        left.plot(r.t, r.x_plus, label=label)
        right.plot(r.t, r.volume, label=label)
        right.plot(r.t, V - rate * r.t, "k:", lw=0.8)
    left.set(xlabel=r"$t$ / $\tau_c$", ylabel=r"$x_+$", title="front meniscus")
    right.set(
        xlabel=r"$t$ / $\tau_c$", ylabel=r"$\hat V$", title=r"volume (dotted: $\hat V_0 - E t$)"
    )
    left.legend(fontsize=8)
    return save(fig, __file__)


if __name__ == "__main__":
    print(main())
