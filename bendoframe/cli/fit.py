"""``bendoframe fit SCENE TRACK --free KEY[=LO:HI][,...]``: which parameters explain a track."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

from bendoframe.extras import require
from bendoframe.host.manager import Plugins
from bendoframe.scenes.scene_io import SceneError, apply_overrides, read_mapping, validate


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
    p.add_argument("--posterior", action="store_true", help="also sample the posterior with emcee (fit extra)")
    p.add_argument("--steps", type=int, default=300, help="posterior: steps per walker (default 300)")
    p.add_argument("--burn", type=int, default=100, help="posterior: steps discarded first (default 100)")
    p.add_argument("--walkers", type=int, default=None, help="posterior: walkers (default max(8, 4 k))")
    p.add_argument("--corner", metavar="PNG", help="posterior: draw a corner plot here")
    p.add_argument("--json", action="store_true", help="print the report as one JSON object")
    p.set_defaults(func=main)


def default_jobs(starts: int, n_free: int, walkers: int = 0) -> int:
    """The cores this process may use, capped at the independent pieces of one fit.

    At any time a fit has at most max(starts, 2 k) runs that do not wait for each other
    (the starts, the 2 k perturbed runs of the covariance's Jacobian, the 2 k sides of
    the profiles; the grid has more but is brief), or ``walkers`` with a posterior: more
    workers than that would only start and idle.
    """
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return max(1, min(cores, max(starts, 2 * n_free, walkers)))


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

    for name, value, minimum in (("--jobs", args.jobs, 1), ("--starts", args.starts, 1),
                                 ("--steps", args.steps, 2), ("--f-scale", args.f_scale, 1e-300)):
        if value is not None and not value >= minimum:
            raise FitInputError(f"{name} must be >= {minimum:g} (got {value})")
    if args.posterior:  # said now, not after the fit's minutes
        require("bendoframe fit --posterior", "emcee", extra="fit")
    if args.plot or args.corner:
        require(f"bendoframe fit {'--plot' if args.plot else '--corner'}", "matplotlib", extra="plots")
    raw = apply_overrides(read_mapping(args.scene), list(args.overrides))
    mapping = fit_mapping(raw, validate(raw, plugins))
    free = parse_free(args.free)
    tracks = read_tracks(args.track)
    models = [make_model(t, mapping, free, plugins, tuple(args.plugin)) for t in tracks]
    reports, fits = [], []
    walkers = (args.walkers or max(8, 4 * len(free))) if args.posterior else 0
    with Workers(args.jobs or default_jobs(args.starts, len(free), walkers)) as workers:
        for model in models:
            fitted = fit_track(model, workers, loss=args.loss, f_scale=args.f_scale,
                               starts=args.starts, profile=not args.no_profile)
            report = track_report(fitted)
            if args.posterior:
                from bendoframe.studies.fit.posterior import sample

                variance = 1.0 if model.track.has_uncertainties else fitted.uncertainty.residual_variance
                post = sample(model, fitted.best.x, fitted.uncertainty.standard_errors, variance, workers,
                              steps=args.steps, burn=args.burn, walkers=args.walkers)
                report["posterior"] = post.as_dict()
                if args.corner:
                    from bendoframe.studies.fit.plot import plot_corner

                    corner = _numbered(args.corner, model.track.name, len(models))
                    plot_corner(post.samples, post.keys, corner, truths=fitted.best.x)
                    report["posterior"]["corner"] = str(corner)
            fits.append(fitted)
            reports.append(report)
    out: dict = {"scene": str(args.scene), "free": [k for k, _, _ in free], "tracks": reports}
    if len(fits) > 1:
        out["spread"] = spread(fits)
    if args.plot:
        from bendoframe.studies.fit.plot import plot_fit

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


def _numbered(path: str, name: str, count: int) -> Path:
    """``corner.png`` for one track; ``corner-NAME.png`` for each of several."""
    p = Path(path)
    return p if count == 1 else p.with_name(f"{p.stem}-{Path(name).stem}{p.suffix}")


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
