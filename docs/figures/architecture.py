"""The layers of bendoframe and the path of one run through them, for docs/architecture.md.

    python docs/figures/architecture.py

writes ``docs/figures/architecture.png``. The layers are read from the ``layers`` contract
in ``pyproject.toml`` (the one ``lint-imports`` checks), so the picture cannot drift from it.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from matplotlib.figure import Figure

HERE = Path(__file__).parent
ROOT = HERE.parents[1]

#: What each layer holds, and the step of a run it takes (None: no step of a single run).
ROLES = {
    "bendoframe.cli": ("the bendoframe command", "7. report"),
    "bendoframe.studies | bendoframe.testing": ("sweeps, convergence, figures; conformance kit", "7. many runs"),
    "bendoframe.scenes": ("scene_io, scene, runner, result", "1-3, 6: read, validate, build Model; Result"),
    "bendoframe.host": ("entry points, registries, provenance", "2. the plugin set a scene is validated against"),
    "bendoframe.solver": ("controller, events, switching, BDF steppers", "5. step, observers watch"),
    "bendoframe.toolkit": ("matching, effect terms, Jacobians", "4. used by the discretiser"),
    "bendoframe.interfaces": ("Plugin ABCs, systems, Capabilities, Model", "3-4. Model, the system"),
}


def layers() -> list[str]:
    """The layers of the checked contract, top to bottom."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    contract = next(c for c in config["contracts"] if c["type"] == "layers")
    return contract["layers"]


def draw(out: Path) -> Path:
    names = layers()
    fig = Figure(figsize=(9.0, 6.2))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_xlim(0.0, 10.0)
    ax.set_ylim(-1.6, len(names) + 0.2)
    ax.axis("off")
    for i, name in enumerate(names):
        y = len(names) - 1 - i
        holds, step = ROLES[name]
        ax.add_patch(_box(0.2, y + 0.1, 5.6, 0.8, "#dde8f3"))
        ax.text(0.4, y + 0.62, name.replace("bendoframe.", ""), fontsize=11, weight="bold", va="center")
        ax.text(0.4, y + 0.3, holds, fontsize=8.5, va="center", color="#333333")
        ax.text(6.2, y + 0.5, step, fontsize=8.5, va="center", color="#8a3b12")
        if i < len(names) - 1:
            ax.annotate("", xy=(3.0, y + 0.1 - 0.12), xytext=(3.0, y + 0.1), arrowprops={"arrowstyle": "-"})
    ax.add_patch(_box(0.2, -1.5, 5.6, 0.9, "#f3e6d0"))
    ax.text(0.4, -0.88, "built-in plugins  (plugins/ -> bendoframe_plugins)", fontsize=11, weight="bold", va="center")
    ax.text(0.4, -1.22, "import interfaces and toolkit only; never each other", fontsize=8.5, va="center")
    ax.text(6.2, -1.05, "4. the discretiser builds the system", fontsize=8.5, va="center", color="#8a3b12")
    ax.text(6.2, len(names) - 0.05, "a run:", fontsize=9, weight="bold", color="#8a3b12")
    ax.text(0.2, len(names) - 0.05, "each layer imports only those below it (lint-imports)", fontsize=9)
    fig.savefig(out, dpi=120)
    return out


def _box(x: float, y: float, w: float, h: float, colour: str):
    from matplotlib.patches import FancyBboxPatch

    return FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.02", facecolor=colour, edgecolor="#555555")


if __name__ == "__main__":
    print(draw(HERE / "architecture.png"))
