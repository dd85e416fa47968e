"""``bendoframe fit``'s options checked before any run: their ranges and the files it writes.

The posterior's sampler is emcee's ensemble (its red-blue moves: the ensemble is split in
two halves, each moved using the other), which needs at least twice as many walkers as free
parameters and a pair in each half for the differential-evolution move
(:func:`~bendoframe.studies.fit.posterior.least_walkers`); emcee 3 splits an odd ensemble
into unequal halves, so an odd count is accepted. A chain keeps steps x walkers x k values.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bendoframe.results.arguments import JOBS, Range

#: Trust-region fits from the best coarse-grid points: each is a few dozen runs.
STARTS = Range(1, 1000)
#: The robust loss's scale, in units of sigma (or of length): positive and finite.
F_SCALE = Range(0.0, None, integer=False, open_low=True)
#: Steps per walker, and those discarded first: a chain of 10^6 steps is days of runs.
STEPS = Range(1, 1_000_000)
BURN = Range(0, 999_999)
#: Walkers: from twice the free parameters (emcee's moves) to 10^4.
MOST_WALKERS = 10_000


def check_numbers(args: argparse.Namespace) -> str | None:
    """What is wrong with ``--jobs``, ``--starts``, ``--f-scale``, ``--steps`` and ``--burn``, or
    a posterior's option without ``--posterior``; ``None`` if nothing."""
    for name, value, limit in (("--jobs", args.jobs, JOBS), ("--starts", args.starts, STARTS),
                               ("--f-scale", args.f_scale, F_SCALE), ("--steps", args.steps, STEPS),
                               ("--burn", args.burn, BURN)):  # --walkers: its range needs k (chain_refusal)
        if value is not None and (problem := limit.refusal(value, name)) is not None:
            return problem
    if not args.posterior:
        given = [name for name in ("steps", "burn", "walkers") if getattr(args, name) is not None]
        if given:
            return f"--{given[0]} sets the posterior's chain: add --posterior"
    return None


def chain_refusal(steps: int | None, burn: int, walkers: int, n_free: int, least: int, most_steps: int) -> str | None:
    """Why a chain of ``steps`` (``burn`` discarded; ``None``: until it is long enough, at most
    ``most_steps``) with ``walkers`` cannot sample ``n_free`` parameters (``least``: the fewest
    walkers the moves work with), or ``None``."""
    if steps is not None and not steps > burn:
        return (f"--steps must be > --burn, to keep a chain after the burn-in (got --steps {steps}, "
                f"--burn {burn})")
    if steps is None and not burn < most_steps:
        return (f"--burn must be < {most_steps}, the most steps a chain runs until it is long enough, "
                f"or give --steps (got --burn {burn})")
    if not least <= walkers <= MOST_WALKERS:
        return (f"--walkers must lie in {least} <= --walkers <= {MOST_WALKERS} for {n_free} free parameter(s): "
                f"emcee's moves need twice the parameters and at least 4 (got {walkers})")
    return None


def check_outputs(args: argparse.Namespace, track_names: list[str]) -> None:
    """``--plot`` and ``--corner`` (one per track of several: ``corner-NAME.png``) checked
    writable, not an input and of a format matplotlib writes
    (:func:`~bendoframe.results.plots.figure_path.check_figure_output`)."""
    if not (args.plot or args.corner):
        return
    # matplotlib (the plots extra) loads only when a figure is asked for
    from bendoframe.results.plots.figure_path import check_figure_output

    track = Path(args.track)
    reads = [args.scene, *(sorted(track.iterdir()) if track.is_dir() else [track])]
    if args.plot:
        check_figure_output(args.plot, "--plot", reads)
    if args.corner:
        for name in track_names:
            check_figure_output(numbered(args.corner, name, len(track_names)), "--corner", reads)


def numbered(path: str, name: str, count: int) -> Path:
    """``corner.png`` for one track; ``corner-NAME.png`` for each of several."""
    p = Path(path)
    return p if count == 1 else p.with_name(f"{p.stem}-{Path(name).stem}{p.suffix}")
