"""Figures of docs/looking-at-a-run.md: the plot of the reference run and one animation frame.

The paper's reference scene (nu = 5, V_hat = 0.3, x_+(0) = 0.7; example:reference)
on the spectral pressure scheme at degree 8, a run of well under a second. Run from the
repository root::

    python docs/figures/looking_at_a_run.py

Writes ``looking_at_a_run.png`` (what ``bendoframe plot`` draws) and
``looking_at_a_run_frame.png`` (the middle frame of what ``bendoframe animate`` draws)
next to this script.
"""

from __future__ import annotations

from pathlib import Path

from PIL import Image

import bendoframe as bf
from bendoframe.results.plots.animation import frame_times, frames
from bendoframe.results.plots.run_figure import draw

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def main() -> None:
    result = bf.run("example:reference",
                    numerics__discretiser="spectral-pressure", numerics__cells=8)
    draw(result, HERE / "looking_at_a_run.png")
    times = frame_times(result, fps=10, duration=5)  # the animate command's defaults
    middle = times[len(times) // 2 : len(times) // 2 + 1]
    Image.fromarray(next(frames(result, middle))).save(HERE / "looking_at_a_run_frame.png")
    print(f"{result.status.value}: t_0.7 = {result.t_X(0.7):.6g}, {result.profile_t.size} profiles, "
          f"frame at t = {middle[0]:.4g}")


if __name__ == "__main__":
    main()
