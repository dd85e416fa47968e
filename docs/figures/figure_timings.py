"""The timings table of docs/figures.md and what the runs show, from the figures' own files.

``python docs/figures/figure_timings.py --run`` makes every figure of docs/figures.md at its
defaults (``bendoframe figure NAME -o docs/figures -j 2``, fresh sweep records in a temporary
directory, one BLAS thread a worker), timing each command with its start-up and noting the machine's load average
before and after in ``docs/figures/timings.json``. Without ``--run`` it only writes the
table, built from ``NAME.json`` (cases, how they ended, the figure's wall time, the sum over
its cases) and ``timings.json``, and the numbers of what the runs show, read from the CSV
files, between the markers of docs/figures.md (``--check``: exit 1 if the page differs;
tests/docs/test_figure_timings.py does the same).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PAGE = HERE.parent / "figures.md"
TIMINGS = HERE / "timings.json"
FIGURES = ("fig3", "fig4", "small-volume", "trapping", "train")
JOBS = 2
#: Each worker's BLAS on one thread: two workers on two cores, not two times the cores.
ONE_BLAS_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
BEGIN = "<!-- timings: written by docs/figures/figure_timings.py from the figures' JSON notes -->"
END = "<!-- end of timings -->"


def _load() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def run_all() -> None:
    """Make each figure with fresh sweep records and note its command's wall time and the load."""
    notes: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="bf-figure-sweeps-") as work:
        for name in FIGURES:
            command = ["bendoframe", "figure", name, "-o", str(HERE), "--work", work, "-j", str(JOBS), "--no-progress"]
            before, start = _load(), time.perf_counter()
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env={**os.environ, **ONE_BLAS_THREAD})
            notes[name] = {"command_s": round(time.perf_counter() - start, 1), "load_before": before,
                           "load_after": _load(), "cores": os.cpu_count(), "jobs": JOBS}
            print(f"{name}: {notes[name]}", file=sys.stderr)
    TIMINGS.write_text(json.dumps(notes, indent=1) + "\n")


def _settings(note: dict) -> str:
    """The scheme the cases ran: a figure's own (trapping's, the authors') or the settings'."""
    settings = note["settings"]
    if "degree" in note:  # a figure with settings of its own
        return f"{note['discretiser']}, degree {note['degree']}, rtol {_tol(note['rtol_used'])}"
    scheme = "spectral-pressure" if settings.get("discretiser", "default") == "default" else settings["discretiser"]
    resolution = settings.get("resolution", "default")
    size = "degree by error control" if resolution == "default" else f"{settings['resolution_name']} {resolution}"
    rtol = "its rtol" if settings.get("rtol", "default") == "default" else f"rtol {_tol(settings['rtol'])}"
    return f"{scheme}, {size}, {rtol}"


def _tol(value: float) -> str:
    return f"{value:g}".replace("e-0", "e-")


def _ended(statuses: dict[str, int]) -> str:
    return ", ".join(f"{n} `{status}`" for status, n in sorted(statuses.items(), key=lambda item: -item[1]))


def _cases(note: dict) -> str:
    cases = f"{note['cases']} ({_ended(note['statuses'])})"
    if "touch_cases" in note:
        cases += f" + {note['touch_cases']} bisection"
    if "clamped_statuses" in note:
        cases += f" + {sum(note['clamped_statuses'].values())} clamped ({_ended(note['clamped_statuses'])})"
    return cases


def table() -> str:
    """The Markdown between the page's markers."""
    timings = json.loads(TIMINGS.read_text())
    head = ("| figure | settings | cases (how they ended) | figure's wall time | command, with start-up | "
            "sum over cases | load average before, after |")
    rows = [head, "|---|---|---|---|---|---|---|"]
    cores = set()
    for name in FIGURES:
        note, timing = json.loads((HERE / f"{name}.json").read_text()), timings[name]
        cores.add(timing["cores"])
        total = note.get("case_wall_s_total")
        rows.append(
            f"| {name} | {_settings(note)}, `-j {timing['jobs']}` | {_cases(note)} | "
            f"{note['wall_s']:.1f} s | {timing['command_s']:.1f} s | "
            f"{'' if total is None else f'{total:.1f} s'} | "
            f"{timing['load_before'][0]:.1f}, {timing['load_after'][0]:.1f} |")
    said = (f"Made with `python docs/figures/figure_timings.py --run` on {'/'.join(map(str, sorted(cores)))} "
            f"cores, each figure from fresh sweep records and one BLAS thread a worker; the load average (one minute) includes the "
            f"figure's own {JOBS} workers, and anything above that was other work sharing the machine.")
    return "\n".join([BEGIN, said, "", *rows, "", findings(), END])


def findings() -> str:
    """What the full runs show, with its numbers read from the figures' CSV files."""
    import pandas as pd

    touch = pd.read_csv(HERE / "fig4-touch.csv").dropna(subset=["nu_touch"])
    least = touch.loc[touch["nu_touch"].idxmin()]
    free = pd.read_csv(HERE / "fig4-touch.csv")
    untouched = ", ".join(f"{v:g}" for v in free[free["nu_touch"].isna()]["V_hat"])
    fig4 = json.loads((HERE / "fig4.json").read_text())
    grid = pd.read_csv(HERE / "fig4.csv")
    touched = grid[grid["status"] == "walls_touch"].groupby("nu")["V_hat"].agg(["min", "max", "size"])
    blank = "; ".join(f"ν = {nu:g} for {int(r['size'])} V̂ from {r['min']:g} to {r['max']:g}"
                      for nu, r in touched.iterrows())
    small = pd.read_csv(HERE / "small-volume.csv")
    smallest = small[(small["nu"] == small["nu"].min()) & (small["V_hat"] == small["V_hat"].min())].iloc[0]
    asymptote = json.loads((HERE / "small-volume.json").read_text())["asymptote"]
    return (
        f"What the full runs show: in the map of fig. 4 (x₊(0) = {fig4['x_plus0']:g}) the walls touch at "
        f"{blank}. For x₊(0) = {fig4['touch_x_plus0']:g} they touch above ν* = "
        f"{touch['nu_touch'].min():.2f}–{touch['nu_touch'].max():.2f} ({touch['V_hat'].min():g} ≤ V̂ ≤ "
        f"{touch['V_hat'].max():g}, bisection to ±{fig4['touch_bracket_width'] / 2:.3f}; least at V̂ = "
        f"{least['V_hat']:g}), and not for ν ≤ {fig4['nu_max']:g} at V̂ = {untouched}. ν V̂ t₀.₇ "
        f"approaches {asymptote:.4f} as V̂ → 0 (ν = {smallest['nu']:g}: {smallest['nu_V_t_07']:.3f} at "
        f"V̂ = {smallest['V_hat']:g}, {100 * (1 - smallest['nu_V_t_07'] / asymptote):.0f} % below), "
        f"more slowly the larger ν."
    )


def write(check: bool) -> int:
    text = PAGE.read_text()
    start, end = text.index(BEGIN), text.index(END) + len(END)
    new = text[:start] + table() + text[end:]
    if check:
        return int(new != text)
    PAGE.write_text(new)
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", action="store_true", help="make the figures first (minutes)")
    p.add_argument("--check", action="store_true", help="exit 1 if docs/figures.md's table is not the notes'")
    args = p.parse_args(argv)
    if args.run:
        run_all()
    return write(args.check)


if __name__ == "__main__":
    sys.exit(main())
