"""One track fitted: search, uncertainty, profiles and whether the model reaches its end.

:func:`fit_track` is the whole analysis of one repetition: the search, the model's
numerical setting chosen from the track's noise (:mod:`.model_setting`), and the
profiles, after which any profile point below the best fit restarts the search from
there, so that the reported best fit is the lowest point the analysis has seen.
:func:`spread` summarises several repetitions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins
from bendoframe.studies.fit.derivatives import jacobian
from bendoframe.studies.fit.least_squares import LocalFit, _Task, fit, solve
from bendoframe.studies.fit.model_setting import NOISE_FRACTION, NumericalError, finer, measure
from bendoframe.studies.fit.model_track import ModelTrack, Prediction
from bendoframe.studies.fit.parameters import free_parameters
from bendoframe.studies.fit.profile import Profile, lowest, profiles
from bendoframe.studies.fit.track import Track, check_enough_points, check_in_channel
from bendoframe.studies.fit.uncertainty import Uncertainty, uncertainty
from bendoframe.studies.fit.workers import Workers

#: Without profiles, a correlation this close to +/-1 is taken to say that two parameters are
#: determined only as a combination (with profiles, their profiles decide: ``TrackFit.determined``).
#: An exactly degenerate pair (E and b, which enter only as E b^3) measures 0.99995 here:
#: the finite differences of the two (steps that change E b^3 by 0.2 % and 0.6 %) differ
#: by the runs' noise and truncation error, and that alone keeps the correlation off -1.
DEGENERATE_CORRELATION = 0.999
#: A profile point lower than the best fit by more than this (in units of the one-sigma
#: threshold s^2) restarts the search from it. The searches stop within ~1e-4 of the
#: threshold of their minimum (least_squares.FTOL), so a point lower by 0.02 lies in
#: another basin of the cost (or the search stopped early), not in its noise: the
#: objective's own noise floor is ~1e-8 of the threshold (docs/fitting.md).
RESTART_BELOW = 0.02
#: Restarts at most (each is a search, a covariance and the profiles again).
MAX_RESTARTS = 5


@dataclass
class Reach:
    """Whether the best-fit model's drop gets as far as the track's last measured position.

    The model is out of reach when its run stops (walls touching, or failing) or ends
    short of the last measured x_+ by more than two of the fit's residual deviations.
    """

    in_reach: bool
    status: str
    model_x_plus_max: float
    model_end_t: float | None
    track_end_t: float
    track_end_x_plus: float


@dataclass
class TrackFit:
    """Everything measured about one track's fit (values in the scene's and track's units)."""

    track: Track
    model: ModelTrack
    best: LocalFit
    starts: list[LocalFit]
    prediction: Prediction
    residuals: np.ndarray
    uncertainty: Uncertainty
    profiles: list[Profile]
    reach: Reach
    warnings: list[str] = field(default_factory=list)
    #: the model's numerical error at the best fit against the track's noise
    numerical: NumericalError | None = None
    #: searches restarted from a profile point below the best fit
    restarts: int = 0

    @property
    def values(self) -> dict[str, float]:
        return {k: float(v) for k, v in zip(self.model.keys, self.best.x)}

    @property
    def chi2(self) -> float:
        return float(self.residuals @ self.residuals)

    @property
    def reduced_chi2(self) -> float | None:
        """chi^2 / (n - k), with chi^2 the sum of the squared weighted residuals.

        With stated uncertainties it is dimensionless (near 1 when model and sigmas
        agree); without them it is the residual variance s^2 in the track's length unit
        squared. Undefined (``None``) when n = k or the best fit is a failed run (its
        residuals are the search's penalty, not a model's).
        """
        dof = self.uncertainty.dof
        return self.chi2 / dof if dof > 0 and self.prediction.ok else None

    @property
    def determined(self) -> dict[str, bool]:
        """Whether the track determines each parameter.

        Determined: its standard error is finite and smaller than the parameter's size
        (its start's magnitude; a tenth of the track's duration for t0), and, where
        profiles were computed, its profile rises by the one-sigma threshold on both sides;
        without profiles, it is also not correlated with another by more than
        ``DEGENERATE_CORRELATION``.

        The linearised errors cannot tell a strong correlation from a degeneracy: the
        finite-difference noise gives an exactly degenerate pair (E, b) errors of 2-7 %,
        as small as those of the well-determined (nu, V_hat) at correlation -0.9996. The
        profile, which re-fits the others at each value, can: it stays flat along a
        degeneracy and rises on both sides of a determined value.
        """
        out = {}
        corr = np.abs(np.nan_to_num(self.uncertainty.correlation, nan=1.0))
        np.fill_diagonal(corr, 0.0)
        for k, p in enumerate(self.model.free):
            se = self.uncertainty.standard_errors[k]
            if self.profiles:
                separate = self.profiles[k].bounded
            else:
                separate = not np.any(corr[k] > DEGENERATE_CORRELATION)
            out[p.key] = bool(math.isfinite(se) and se < p.scale and separate)
        return out


def _reach(model: ModelTrack, prediction: Prediction, s: float) -> Reach:
    track = model.track
    result = prediction.result
    end = float(track.x_plus[-1])
    if result is None:
        top = float(np.max(prediction.x_plus)) if prediction.ok else math.nan
        return Reach(prediction.ok and top >= end, prediction.status, top, None, float(track.t[-1]), end)
    top = float(np.max(result.x_plus)) * prediction.length_factor
    sigma_end = s if track.sigma_plus is None else max(s * float(track.sigma_plus[-1]), 0.0)
    ok = prediction.ok and top >= end - 2.0 * sigma_end
    return Reach(ok, prediction.status, top, float(prediction.track_time(result.t[-1])),
                 float(track.t[-1]), end)


def _warnings(fitted: TrackFit) -> list[str]:
    out = []
    keys = fitted.model.keys
    corr = fitted.uncertainty.correlation
    determined = fitted.determined
    for i in range(len(keys)):
        for j in range(i + 1, len(keys)):
            if abs(corr[i, j]) > DEGENERATE_CORRELATION:
                if determined[keys[i]] and determined[keys[j]]:  # their profiles are bounded
                    out.append(f"{keys[i]} and {keys[j]} are correlated by {corr[i, j]:+.4f}: each is "
                               "determined (bounded profiles), but their errors are not independent")
                else:
                    out.append(f"{keys[i]} and {keys[j]} are correlated by {corr[i, j]:+.4f}: the track "
                               "determines a combination of them, not each")
    for direction in fitted.uncertainty.degenerate:
        names = [k for k, w in zip(keys, direction) if abs(w) > 0.1]
        out.append(f"{', '.join(names)} enter the track only through one combination (degenerate)")
    for key, ok in determined.items():
        if not ok:
            out.append(f"{key} is not determined by the track (standard error above its size, a "
                       "degenerate partner, or a profile that does not rise on both sides)")
    if not fitted.reach.in_reach:
        out.append(f"the model's drop does not reach the track's last position x_+ = "
                   f"{fitted.reach.track_end_x_plus:g} (run ended {fitted.reach.status}, "
                   f"furthest x_+ = {fitted.reach.model_x_plus_max:g})")
    if not fitted.prediction.ok:
        out.append(f"the best fit is a failed run: {fitted.prediction.message}")
    out += _numerics_warnings(fitted)
    costs = sorted(f.cost for f in fitted.starts)
    if len(costs) > 1 and costs[-1] > 1.5 * costs[0] + 1e-300:
        out.append(f"the {len(costs)} starts ended at different minima (costs {costs[0]:.4g} .. "
                   f"{costs[-1]:.4g}); the best is reported")
    return out


def make_model(
    track: Track,
    mapping: dict[str, Any],
    free: list[tuple[str, float, float]],
    plugins: Plugins,
    plugin_modules: tuple[str, ...] = (),
) -> ModelTrack:
    """Check a track against the scene and the free keys, and pair them (inputs -> ModelTrack)."""
    parameters = free_parameters(free, mapping, plugins, t0_scale=0.1 * float(track.t[-1] - track.t[0]) or 1.0)
    check_enough_points(track, len(parameters))
    model = ModelTrack(mapping, tuple(parameters), track, plugin_modules)
    check_in_channel(track, model.length)
    return model


def _numerics_warnings(fitted: TrackFit) -> list[str]:
    out = []
    num = fitted.numerical
    if num is not None and num.ratio is None:
        out.append(f"the model's numerical error was {num.message}")
    elif num is not None and not num.below:
        where = "the scene's own numerics" if num.level is None else "the finest setting of the fit"
        out.append(f"the model's numerical error ({num.error:.3g}) is {num.ratio:.3g} of the track's noise "
                   f"with {where}, above the {NOISE_FRACTION:g} the fit asks for")
    low = lowest(fitted.profiles)
    if low is not None and low[0] < -RESTART_BELOW:
        out.append(f"a profile point lies {-low[0]:.3g} thresholds below the best fit after "
                   f"{fitted.restarts} restarts: the best fit is not the lowest point seen")
    return out


def _analysed(model: ModelTrack, best: LocalFit, fits: list[LocalFit], workers: Workers,
              profile: bool) -> TrackFit:
    """Covariance, profiles and reach at ``best``."""
    prediction = best.prediction if best.prediction is not None else model.predict(best.x)
    r = model.residuals_of(prediction)
    J = jacobian(model, best.x, workers=workers)  # central: 2 k runs, side by side
    unc = uncertainty(J, r, np.array([p.scale for p in model.free]))
    prof = []
    if profile:
        prof = profiles(model, best.x, best.cost, unc.covariance, unc.standard_errors,
                        unc.residual_variance, workers)
    reach = _reach(model, prediction, math.sqrt(unc.residual_variance) if unc.dof > 0 else 0.0)
    return TrackFit(model.track, model, best, fits, prediction, r, unc, prof, reach)


def _refit(model: ModelTrack, x: np.ndarray, workers: Workers, loss: str, f_scale: float) -> LocalFit:
    return solve(_Task(model, x, loss=loss, f_scale=f_scale), workers if workers.jobs > 1 else None)


def _with_setting(model: ModelTrack, best: LocalFit, workers: Workers, loss: str,
                  f_scale: float) -> tuple[ModelTrack, LocalFit, NumericalError]:
    """The model at the cheapest setting whose error at the best fit is below the rule
    (``model_setting``), and the best fit searched again with it where it changed."""
    r = model.residuals_of(best.prediction if best.prediction is not None else model.predict(best.x))
    dof = r.size - model.n_free
    measured = measure(model, best.x, r, dof)
    if measured.level is None or measured.ratio is None or measured.below:
        return model, best, measured
    refined, measured = finer(model, best.x, measured, r, dof)
    if refined is model:  # already the finest step
        return model, best, measured
    model = refined
    best = _refit(model, best.x, workers, loss, f_scale)
    r = model.residuals_of(best.prediction)
    return model, best, measure(model, best.x, r, dof)


def fit_track(
    model: ModelTrack,
    workers: Workers,
    *,
    loss: str = "linear",
    f_scale: float = 1.0,
    starts: int = 2,
    profile: bool = True,
) -> TrackFit:
    """Fit one track: multi-start least squares, the model's setting, covariance, profiles
    (restarting the search from any profile point below the best fit) and reach."""
    best, fits = fit(model, workers, loss=loss, f_scale=f_scale, starts=starts)
    restarts = 0
    while True:
        model, best, numerical = _with_setting(model, best, workers, loss, f_scale)
        fitted = _analysed(model, best, fits if not restarts else [*fits, best], workers, profile)
        low = lowest(fitted.profiles)
        if low is None or low[0] >= -RESTART_BELOW or restarts == MAX_RESTARTS:
            break
        restarts += 1
        best = _refit(model, low[1], workers, loss, f_scale)
    fitted.numerical, fitted.restarts = numerical, restarts
    fitted.warnings = _warnings(fitted)
    return fitted


def spread(fits: list[TrackFit]) -> dict[str, dict[str, float]]:
    """Across repetitions: mean, standard deviation and the mean standard error per parameter.

    The standard deviation of the best-fit values is the repetitions' own measure of the
    uncertainty; it should match the typical single-fit standard error if the scatter
    between experiments is the same as the scatter along one track.
    """
    out = {}
    keys = fits[0].model.keys
    for k, key in enumerate(keys):
        values = np.array([f.best.x[k] for f in fits])
        ses = np.array([f.uncertainty.standard_errors[k] for f in fits])
        out[key] = {
            "mean": float(values.mean()),
            "std": float(values.std(ddof=1)) if values.size > 1 else math.nan,
            "standard_error_of_mean": float(values.std(ddof=1) / math.sqrt(values.size)) if values.size > 1 else math.nan,
            "mean_fit_standard_error": float(np.mean(ses)),
            "n": int(values.size),
        }
    return out
