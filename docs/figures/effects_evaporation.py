"""Figure: the drop's volume and front under evaporation at several rates (docs/effects/evaporation.md).

Run from the repository root: ``python docs/figures/effects_evaporation.py``.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import bendoframe as bf

NU, V, X = 5.0, 0.3, 0.7
RATES = (0.0, 0.05, 0.1, 0.2)


def run(rate: float) -> bf.Result:
    effect = {"name": "evaporation", "rate": rate, "end_fraction": 0.3}
    scene = {
        "drop": {"volume": V, "x_plus": X},
        "numerics": {"cells": 25, "rtol": 1e-5, "atol": 1e-9},
        "physics": {"bendability": NU, "effects": [effect]},
    }
    return bf.run_scene(bf.validate(scene))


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
    fig.tight_layout()
    out = Path(__file__).with_name("effects_evaporation.png")
    fig.savefig(out, dpi=120)
    return out


if __name__ == "__main__":
    print(main())
