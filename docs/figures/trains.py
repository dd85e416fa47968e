"""Figures of docs/trains.md: the plot of a two-drop train and the animation frame after its merge.

The example scene two_drops (nu = 5 on the paper's strip, drops of V_hat = 0.2 with fronts
at 0.45 and 0.75; example:two_drops) on its default scheme, a run of under a second. Run
from the repository root::

    python docs/figures/trains.py

Writes ``trains.png`` (what ``bendoframe plot`` draws) and ``trains_frame.png`` (the first
frame of ``bendoframe animate`` after the drops merge, with its note) next to this script.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

import bendoframe as bf
from bendoframe.results.plots.animation import frame_times, frames
from bendoframe.results.plots.run_figure import draw

HERE = Path(__file__).resolve().parent


def main() -> None:
    result = bf.run("example:two_drops")
    draw(result, HERE / "trains.png")
    merge = next(e["t"] for e in result.events() if e["kind"] == "merged")
    times = frame_times(result, fps=10, duration=5)  # the animate command's defaults
    k = int(np.searchsorted(times, merge))
    # drawn with the frame before it: the note's window is ten frames of the animation's spacing
    _, after = frames(result, times[k - 1 : k + 1])
    Image.fromarray(after).save(HERE / "trains_frame.png")
    print(f"{result.status.value}: merged at t = {merge:.4g}, left at t = {result.t[-1]:.4g}, "
          f"frame at t = {times[k]:.4g}")


if __name__ == "__main__":
    main()
