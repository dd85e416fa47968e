"""``bendoframe fit SCENE TRACK --free KEY[=LO:HI][,...]``: which parameters explain a track."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from bendoframe.cli.fit_checks import chain_refusal, check_numbers, check_outputs, numbered
from bendoframe.extras import require
from bendoframe.host.manager import Plugins
from bendoframe.scenes.scene_io import SceneError, apply_overrides, read_mapping, validate

if TYPE_CHECKING:  # the fitting machinery loads only when a fit runs (see main)
    from bendoframe.studies.fit.fit_track import TrackFit
    from bendoframe.studies.fit.workers import Workers


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "fit", help="fit free scene parameters (and a time offset t0) to a measured meniscus track")
    p.add_argument("scene", help="scene file (.toml, .json, .yaml)")
    p.add_argument("track", help="CSV with columns t,x_plus[,x_minus][,sigma|sigma_plus,sigma_minus], "
                                 "or a folder of such files (one repetition each)")
    p.add_argument("--free", action="append", required=True, metavar="KEY[=LO:HI][,...]",
                   help="free parameters by dotted scene key, e.g. physics.bendability=1:20,t0 (repeatable)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field first (also sets a free parameter's start)")
    p.add_argument("--loss", default="linear", choices=["linear", "soft_l1", "huber", "cauchy", "arctan"],
                   help="robust loss of scipy.optimize.least_squares (default: linear, plain least squares)")
    p.add_argument("--f-scale", type=float, default=1.0,
                   help="residual size where a robust loss starts to discount (units of sigma, or of length)")
    p.add_argument("--starts", type=int, default=2, help="trust-region fits from the best coarse-grid points")
    p.add_argument("-j", "--jobs", type=int, default=None,
                   help="worker processes for the grid, starts, Jacobians, profiles and walkers (default: "
                        "this machine's cores, at most the independent runs a fit has at once; 1: here)")
    p.add_argument("--no-profile", action="store_true", help="skip the profile-likelihood intervals")
    p.add_argument("--plot", metavar="PNG", help="draw the data, the best fit and the residuals here")
    p.add_argument("--posterior", action="store_true",
                   help="also sample the posterior with emcee (fit extra): medians, 68%% and 95%% credible "
                        "intervals, and whether the chain is long enough")
    # the defaults are those of bendoframe.studies.fit.posterior (not imported here: it loads scipy)
    p.add_argument("--steps", type=int, default=None,
                   help="posterior: steps per walker (default: until the chain is long enough by emcee's "
                   "criterion, checked every 25 steps, at most 5000)")
    p.add_argument("--burn", type=int, default=None, help="posterior: steps discarded first (default 50)")
    p.add_argument("--walkers", type=int, default=None, help="posterior: walkers (default max(32, 4 k))")
    p.add_argument("--corner", metavar="PNG", help="posterior: draw a corner plot here (plots extra)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="posterior: show its progress and time left on stderr (default: when stderr is a "
                        "terminal; --progress also writes it to a log)")
    p.add_argument("--json", action="store_true", help="print the report as one JSON object")
    p.set_defaults(func=main)


def default_jobs(starts: int, n_free: int, walkers: int = 0) -> int:
    """The cores this process may use, capped at the independent pieces of one fit.

    At any time a fit has at most max(starts, 2 k) runs that do not wait for each other
    (the starts, the 2 k perturbed runs of the covariance's Jacobian, the 2 k sides of
    the profiles; the grid has more but is brief), or half the ``walkers`` with a
    posterior (emcee moves one half of the ensemble at a time): more workers than that
    would only start and idle.
    """
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return max(1, min(cores, max(starts, 2 * n_free, walkers // 2)))


def main(args: argparse.Namespace, plugins: Plugins) -> int:
    # The fitting machinery (scipy.optimize, scipy.interpolate) loads only when a fit runs:
    # every other command starts sooner.
    from bendoframe.studies.fit.errors import FitInputError

    try:
        return _run(args, plugins)
    except (FitInputError, SceneError) as exc:
        print(f"bendoframe fit: {'; '.join(str(exc).splitlines())}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace, plugins: Plugins) -> int:
    from bendoframe.studies.fit.errors import FitInputError
    from bendoframe.studies.fit.fit_track import fit_track, make_model, spread
    from bendoframe.studies.fit.model_track import fit_mapping
    from bendoframe.studies.fit.parameters import parse_free
    from bendoframe.studies.fit.report import spread_text, text, track_report
    from bendoframe.studies.fit.track import read_tracks
    from bendoframe.studies.fit.workers import Workers

    problem = check_numbers(args)
    if problem is not None:
        raise FitInputError(problem)
    _check_extras(args)
    free = parse_free(args.free)
    chain = _chain_options(args, len(free)) if args.posterior else {}
    raw = apply_overrides(read_mapping(args.scene), list(args.overrides))
    mapping = fit_mapping(raw, validate(raw, plugins))
    tracks = read_tracks(args.track)
    check_outputs(args, [t.name for t in tracks])
    models = [make_model(t, mapping, free, plugins, tuple(args.plugin)) for t in tracks]
    reports, fits, failed = [], [], 0
    try:
        with Workers(args.jobs or default_jobs(args.starts, len(free), chain.get("walkers", 0))) as workers:
            for model in models:
                fitted = fit_track(model, workers, loss=args.loss, f_scale=args.f_scale,
                                   starts=args.starts, profile=not args.no_profile)
                fits.append(fitted)
                reports.append(track_report(fitted))
                if _every_start_failed(fitted):  # its report's warnings say why; no posterior of a failed run
                    failed += 1
                elif args.posterior:
                    reports[-1]["posterior"] = _posterior(fitted, workers, chain, args, len(models))
    except KeyboardInterrupt as interrupt:
        return _interrupted(args, reports, interrupt, len(models), [k for k, _, _ in free])
    if failed == len(fits):
        _print_reports(args, reports)
        print("bendoframe fit: every start ended on a failed run or an invalid scene (see the warnings above); "
              "nothing was written", file=sys.stderr)
        return 1
    if failed:
        print(f"bendoframe fit: on {failed} of the {len(fits)} tracks every start failed", file=sys.stderr)
    out: dict = {"scene": str(args.scene), "free": [k for k, _, _ in free], "tracks": reports}
    if len(fits) > 1:
        out["spread"] = spread(fits)
    if args.plot:
        from bendoframe.studies.fit.plot import plot_fit

        Path(args.plot).parent.mkdir(parents=True, exist_ok=True)  # checked creatable before the fit
        out["plot"] = str(plot_fit(fits, args.plot))
    if args.json:
        print(json.dumps(out, default=_json_default))
    else:
        print("\n\n".join(text(r) for r in reports))
        if "spread" in out:
            print("\nacross repetitions\n" + spread_text(out["spread"]))
        if "plot" in out:
            print(f"\nplot {out['plot']}")
    return 0


def _print_reports(args: argparse.Namespace, reports: list[dict], **top) -> None:
    """The tracks' reports on standard output: JSON with ``--json``, else their tables."""
    from bendoframe.studies.fit.report import text

    print(json.dumps({"scene": str(args.scene), **top, "tracks": reports}, default=_json_default) if args.json
          else "\n\n".join(text(r) for r in reports))


def _interrupted(args: argparse.Namespace, reports: list[dict], interrupt: KeyboardInterrupt, n_tracks: int,
                 free: list[str]) -> int:
    """An interrupt (Ctrl-C, SIGTERM): the reports of the tracks fitted so far are printed,
    a posterior with the chain up to its last finished step; no plot is drawn."""
    from bendoframe.cli import interrupts
    from bendoframe.studies.fit.posterior import ChainInterrupted

    if not reports:
        return interrupts.report("nothing was computed or saved")
    where = "the fit"
    if isinstance(interrupt, ChainInterrupted):
        reports[-1]["posterior"] = interrupt.posterior.as_dict()
        where = f"the posterior, after {interrupt.posterior.steps} steps"
    _print_reports(args, reports, free=free, interrupted=True)
    fitted = f"{len(reports)} of the {n_tracks} tracks" if n_tracks > 1 else "the track"
    return interrupts.report(f"during {where}; the report of {fitted} fitted so far is printed, no plot was drawn")


def _every_start_failed(fitted: TrackFit) -> bool:
    """True, having said so on stderr, when every start of ``fitted`` ended on a failed run or
    an invalid scene; some of them: said, and False."""
    failed = sum(not start.ok for start in fitted.starts)
    if failed:
        print(f"bendoframe fit: {failed} of the {len(fitted.starts)} starts on track {fitted.track.name} ended on "
              "a failed run or an invalid scene", file=sys.stderr)
    return failed == len(fitted.starts)


def _check_extras(args: argparse.Namespace) -> None:
    """Refuse, before any run, what an option needs but is not installed or not asked for."""
    from bendoframe.studies.fit.errors import FitInputError

    if args.corner and not args.posterior:
        raise FitInputError("--corner draws the posterior's samples: add --posterior")
    if args.posterior:  # said now, not after the fit's minutes
        require("bendoframe fit --posterior", "emcee", extra="fit")
    for name in ("--plot", "--corner"):
        if getattr(args, name[2:]):
            require(f"bendoframe fit {name}", "matplotlib", extra="plots")


def _chain_options(args: argparse.Namespace, n_free: int) -> dict:
    """``--steps``, ``--burn`` and ``--walkers`` checked together, with the sampler's defaults."""
    from bendoframe.studies.fit.errors import FitInputError
    from bendoframe.studies.fit.posterior import BURN, MAX_STEPS, default_walkers, least_walkers

    steps = args.steps
    burn = BURN if args.burn is None else args.burn
    walkers = default_walkers(n_free) if args.walkers is None else args.walkers
    problem = chain_refusal(steps, burn, walkers, n_free, least_walkers(n_free), MAX_STEPS)
    if problem is not None:
        raise FitInputError(problem)
    return {"steps": steps, "burn": burn, "walkers": walkers}


def _posterior(fitted: TrackFit, workers: Workers, chain: dict, args: argparse.Namespace, n_tracks: int) -> dict:
    """Sample one track's posterior (with a progress bar) and draw its corner plot: its report."""
    from bendoframe.cli.chain_progress import ChainProgress
    from bendoframe.studies.fit.posterior import MAX_STEPS, sample_fit

    name = fitted.track.name
    progress = ChainProgress(chain["steps"] or MAX_STEPS, f"posterior {name}" if n_tracks > 1 else "posterior",
                             args.progress, until=chain["steps"] is None)
    try:
        post = sample_fit(fitted, workers, **chain, on_step=progress)
    finally:
        progress.close()
    out = post.as_dict()
    if args.corner:
        from bendoframe.studies.fit.plot import plot_corner

        corner = numbered(args.corner, name, n_tracks)
        corner.parent.mkdir(parents=True, exist_ok=True)  # checked creatable before the fit
        out["corner"] = str(plot_corner(post.samples, post.keys, corner,
                                        best=fitted.best.x))
    return out


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
