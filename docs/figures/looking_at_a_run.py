"""Figures of docs/looking-at-a-run.md: what ``bendoframe plot`` and ``animate`` draw.

Run from the repository root::

    python docs/figures/looking_at_a_run.py

Writes next to this script:

* ``looking_at_a_run.png``: the plot of the paper's reference scene (nu = 5, V_hat = 0.3,
  x_+(0) = 0.7; example:reference) on the spectral pressure scheme at degree 8, a run of well
  under a second;
* ``looking_at_a_run_frame.png``: the middle frame of its animation;
* ``looking_at_a_run_clamped.png``: the same drop between doubly clamped strips to t = 20,
  whose deflection (0.7 % of the gap) is drawn as w = h - h0;
* ``looking_at_a_run_laboratory.png``: a 5 uL drop in the SLIPS channel
  (example:slips_prewetting), in seconds and millimetres, whose dash out of the channel runs
  off the speed axis.
"""

from __future__ import annotations

from pathlib import Path

from PIL import Image

import bendoframe as bf
from bendoframe.results.plots.animation import frame_times, frames
from bendoframe.results.plots.run_figure import draw

HERE = Path(__file__).resolve().parent
DEGREE_8 = {"name": "spectral-pressure", "degree": 8}


def main() -> None:
    result = bf.run("example:reference", numerics__discretiser=DEGREE_8)
    draw(result, HERE / "looking_at_a_run.png")
    times = frame_times(result, fps=10, duration=5)  # the animate command's defaults
    middle = times[len(times) // 2 : len(times) // 2 + 1]
    Image.fromarray(next(frames(result, middle))).save(HERE / "looking_at_a_run_frame.png")
    clamped = bf.run("example:reference", numerics__discretiser=DEGREE_8, channel__support="clamped-clamped",
                     run__t_end=20.0)
    draw(clamped, HERE / "looking_at_a_run_clamped.png")
    laboratory = bf.run("example:slips_prewetting", laboratory__drop_volume=5.0)
    draw(laboratory, HERE / "looking_at_a_run_laboratory.png")
    print(f"{result.status.value}: t_0.7 = {result.t_X(0.7):.6g}, {result.profile_t.size} profiles, "
          f"frame at t = {middle[0]:.4g}; clamped/clamped: {clamped.status.value}; "
          f"laboratory: {laboratory.status.value} at t = {laboratory.seconds(float(laboratory.t[-1])):.3g} s")


if __name__ == "__main__":
    main()
