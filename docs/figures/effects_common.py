"""What the effects figures share: the reference drop, one run of it, and writing the PNG.

The scripts beside this file import it (``python docs/figures/effects_*.py`` puts this
folder on the path).
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import bendoframe as bf

NU, V, X = 5.0, 0.3, 0.7
NUMERICS = {"discretiser": {"name": "finite-volume", "cells": 25}, "rtol": 1e-5, "atol": 1e-9}


def run(physics: dict, *, nu: float = NU, volume: float = V, numerics: dict = NUMERICS,
        t_end: float | None = None) -> bf.Result:
    """One run of the drop from x_+ = X with ``physics`` (wetting law, effects) added."""
    scene = {
        "drop": {"volume": volume, "x_plus": X},
        "numerics": numerics,
        "physics": {"bendability": nu, **physics},
    }
    if t_end is not None:
        scene["run"] = {"t_end": t_end}
    return bf.run_scene(bf.validate(scene))


def save(fig, script: str) -> Path:
    """Write ``fig`` as the PNG named after ``script``; return its path."""
    fig.tight_layout()
    out = Path(script).with_suffix(".png")
    fig.savefig(out, dpi=120)
    return out
