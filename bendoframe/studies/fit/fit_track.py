"""One track fitted: search, uncertainty, profiles and whether the model reaches its end.

:func:`fit_track` is the whole analysis of one repetition; :func:`fit_tracks` runs it on
each track of a folder and on their spread.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins
from bendoframe.studies.fit.derivatives import jacobian
from bendoframe.studies.fit.least_squares import LocalFit, fit
from bendoframe.studies.fit.model_track import ModelTrack, Prediction
from bendoframe.studies.fit.parameters import free_parameters
from bendoframe.studies.fit.profile import Profile, profiles
from bendoframe.studies.fit.track import Track, check_enough_points, check_in_channel
from bendoframe.studies.fit.uncertainty import Uncertainty, uncertainty
from bendoframe.studies.fit.workers import Workers

#: Without profiles, a correlation this close to +/-1 is taken to say that two parameters are
#: determined only as a combination (with profiles, their profiles decide: ``TrackFit.determined``).
#: An exactly degenerate pair (E and b, which enter only as E b^3) measures 0.99995 here:
#: the finite differences of the two (steps that change E b^3 by 0.2 % and 0.6 %) differ
#: by the runs' noise and truncation error, and that alone keeps the correlation off -1.
DEGENERATE_CORRELATION = 0.999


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

    @property
    def values(self) -> dict[str, float]:
        return {k: float(v) for k, v in zip(self.model.keys, self.best.x)}

    @property
    def chi2(self) -> float:
        return float(self.residuals @ self.residuals)

    @property
    def reduced_chi2(self) -> float | None:
        """chi^2 / (n - k) when the track gives uncertainties (else it is not a chi^2)."""
        return self.uncertainty.residual_variance if self.track.has_uncertainties else None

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


def fit_track(
    model: ModelTrack,
    workers: Workers,
    *,
    loss: str = "linear",
    f_scale: float = 1.0,
    starts: int = 2,
    profile: bool = True,
) -> TrackFit:
    """Fit one track: multi-start least squares, covariance, profiles and reach."""
    best, fits = fit(model, workers, loss=loss, f_scale=f_scale, starts=starts)
    prediction = best.prediction if best.prediction is not None else model.predict(best.x)
    r = model.residuals_of(prediction)
    J = jacobian(model, best.x, workers=workers)  # central: 2 k runs, side by side
    unc = uncertainty(J, r, np.array([p.scale for p in model.free]))
    prof = []
    if profile:
        prof = profiles(model, best.x, best.cost, unc.covariance, unc.standard_errors,
                        unc.residual_variance, workers)
    reach = _reach(model, prediction, math.sqrt(unc.residual_variance) if unc.dof > 0 else 0.0)
    fitted = TrackFit(model.track, model, best, fits, prediction, r, unc, prof, reach)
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
