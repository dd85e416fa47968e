"""The fit's report: one JSON-ready mapping per track, their spread, and a text table."""

from __future__ import annotations

import math
from typing import Any

from bendoframe.studies.fit.fit_track import TrackFit


def _num(v: float | None) -> float | None:
    """JSON has no inf or NaN: both become ``null``."""
    return None if v is None or not math.isfinite(v) else float(v)


def track_report(fitted: TrackFit) -> dict[str, Any]:
    """The numbers of one track's fit (``bendoframe fit --json``, one entry per track)."""
    keys = fitted.model.keys
    unc = fitted.uncertainty
    result = fitted.prediction.result
    t07 = result.t_X(0.7) if result is not None else None
    out: dict[str, Any] = {
        "track": fitted.track.name,
        "units": {"time": fitted.model.units[0], "length": fitted.model.units[1]},
        "points": int(fitted.track.t.size),
        "measured_positions": fitted.track.n_values,
        "values": fitted.values,
        "standard_errors": {k: _num(se) for k, se in zip(keys, unc.standard_errors)},
        "correlation": {k: {kk: _num(unc.correlation[i, j]) for j, kk in enumerate(keys)}
                        for i, k in enumerate(keys)},
        "chi2": fitted.chi2,
        "dof": unc.dof,
        "reduced_chi2": _num(fitted.reduced_chi2),
        # with stated sigmas chi^2 is dimensionless; without, a sum of squared lengths
        "chi2_units": "sigma^2" if fitted.track.has_uncertainties else f"{fitted.model.units[1]}^2",
        "residual_rms": math.sqrt(fitted.chi2 / max(fitted.residuals.size, 1)),
        "profile": {p.key: {"lower": _num(p.lower), "upper": _num(p.upper), "level": 0.683,
                            "stopped": list(p.stopped), "values": p.values, "rise": p.rise}
                    for p in fitted.profiles},
        "determined": fitted.determined,
        "reach": {
            "in_reach": fitted.reach.in_reach, "status": fitted.reach.status,
            "model_x_plus_max": _num(fitted.reach.model_x_plus_max),
            "model_end_t": _num(fitted.reach.model_end_t),
            "track_end_t": fitted.reach.track_end_t, "track_end_x_plus": fitted.reach.track_end_x_plus,
        },
        "model_t_07": _num(None if t07 is None else t07 * fitted.prediction.time_factor),
        "restarts": fitted.restarts,
        "numerics": None if fitted.numerical is None else _numerics(fitted.numerical.as_dict()),
        "starts": [{"start": dict(zip(keys, map(float, f.start))), "end": dict(zip(keys, map(float, f.x))),
                    "cost": f.cost, "evaluations": f.nfev} for f in fitted.starts],
        "warnings": fitted.warnings,
    }
    return out


def _numerics(entry: dict[str, Any]) -> dict[str, Any]:
    return {k: _num(v) if isinstance(v, float) else v for k, v in entry.items()}


def _setting_words(key: str, value: Any) -> str:
    """``discretiser spectral-pressure degree 8``, ``rtol 1e-07``: a setting as words."""
    if isinstance(value, dict):
        return " ".join([str(value.get("name", "")), *(f"{k} {v}" for k, v in value.items() if k != "name")])
    return f"{key} {value:g}" if isinstance(value, float) else f"{key} {value}"


def _fmt(v: float | None) -> str:
    return "unbounded" if v is None else f"{v:.6g}"


def text(report: dict[str, Any]) -> str:
    """The report of one track as a table a researcher reads in a terminal."""
    lines = [(f"track {report['track']}: {report['points']} points, "
              f"units {report['units']['time']} {report['units']['length']}")]
    width = max(len(k) for k in report["values"])
    lines.append(f"  {'parameter':<{width}}  {'value':>12}  {'std error':>10}  profile 68% interval")
    for key, value in report["values"].items():
        se = report["standard_errors"][key]
        prof = report["profile"].get(key)
        interval = f"[{_fmt(prof['lower'])}, {_fmt(prof['upper'])}]" if prof else "(not computed)"
        flag = "" if report["determined"][key] else "   NOT DETERMINED"
        lines.append(f"  {key:<{width}}  {value:12.6g}  {_fmt(se) if se is not None else 'inf':>10}  {interval}{flag}")
    keys = list(report["values"])
    if len(keys) > 1:
        lines.append("  correlation")
        for k in keys:
            row = " ".join("   nan" if report["correlation"][k][kk] is None else f"{report['correlation'][k][kk]:+6.3f}"
                           for kk in keys)
            lines.append(f"    {k:<{width}}  {row}")
    chi = f"chi^2 = {report['chi2']:.4g} on {report['dof']} dof"
    if report["reduced_chi2"] is not None:
        chi += f", reduced chi^2 = {report['reduced_chi2']:.3g}"
    if report["chi2_units"] != "sigma^2":
        chi += f" (no uncertainties: in {report['chi2_units']}, rms residual {report['residual_rms']:.3g})"
    lines.append("  " + chi)
    num = report.get("numerics")
    if num is not None:
        setting = ", ".join(_setting_words(k, v) for k, v in num["setting"].items() if v is not None)
        error = (num["message"] if num["error_over_noise"] is None else
                 f"numerical error {num['numerical_error']:.2g} = {num['error_over_noise']:.2g} of the noise")
        lines.append(f"  model setting: {setting}; {error}")
    lines.append(f"  best fit: the lowest point seen, after {report['restarts']} restart(s) from a profile point")
    reach = report["reach"]
    lines.append(f"  model run ends {reach['status']}; track end "
                 f"{'in' if reach['in_reach'] else 'OUT OF'} the model's reach")
    if report["model_t_07"] is not None:
        lines.append(f"  best-fit model t_0.7 = {report['model_t_07']:.4g} {report['units']['time']}")
    lines += [f"  warning: {w}" for w in report["warnings"]]
    if "posterior" in report:
        lines += posterior_lines(report["posterior"])
    return "\n".join(lines)


def posterior_lines(post: dict[str, Any]) -> list[str]:
    """The posterior's part of the table: per parameter the median, the equal-tailed 68 % and
    95 % credible intervals and the autocorrelation time; then whether the chain is long enough."""
    chain = post["chain"]
    run = "interrupted after" if chain["interrupted"] else "x"
    lines = [(f"  posterior (emcee): {post['walkers']} walkers {run} {post['steps']} steps, the first "
              f"{post['burn']} discarded: {post['samples']} samples, {post['evaluations']} evaluations "
              f"in {post['wall_s']:.0f} s (CPU {post['cpu_s']:.0f} s)")]
    width = max(len(k) for k in post["parameters"])
    lines.append(f"  {'parameter':<{width}}  {'median':>12}  {'68% credible interval':<27}  "
                 f"{'95% credible interval':<27}  tau (steps)")
    for key, p in post["parameters"].items():
        i68, i95 = (f"[{_g(lo)}, {_g(hi)}]" for lo, hi in (p["interval_68"], p["interval_95"]))
        tau = "nan" if p["autocorrelation_time"] is None else f"{p['autocorrelation_time']:.3g}"
        lines.append(f"  {key:<{width}}  {_g(p['median']):>12}  {i68:<27}  {i95:<27}  {tau}")
    if post["acceptance"] is not None:
        lines.append(f"  acceptance fraction {post['acceptance']:.3f} (mean over walkers)")
    needed = "an autocorrelation time that is not finite" if chain["steps_needed"] is None else \
        f"{chain['tol']} tau = {chain['steps_needed']}"
    if chain["interrupted"] and chain["steps_kept"] <= 0:
        lines.append(f"  chain interrupted in its burn-in ({post['steps']} of {post['burn']} steps): no samples kept")
    elif chain["interrupted"]:
        lines.append(f"  chain interrupted: {chain['steps_kept']} steps after the burn-in, the numbers above "
                     "are those of the steps finished (not a chain long enough by emcee's criterion: run it again)")
    elif chain["long_enough"]:
        lines.append(f"  chain long enough: {chain['steps_kept']} steps after the burn-in >= {needed}")
    else:
        more = "" if chain["steps_needed"] is None else f" --steps {chain['steps_needed'] + post['burn']} or more"
        lines.append(f"  chain too short: {chain['steps_kept']} steps after the burn-in, need >= {needed} "
                     f"(emcee's criterion; tau is estimated anyway from this chain, so take it as a "
                     f"rough guide: run{more or ' a longer chain'})")
    lines += _chain_numerics(post.get("numerics") or {})
    if "corner" in post:
        lines.append(f"  corner plot {post['corner']}")
    return lines


def _g(value: float | None) -> str:
    """A posterior number to six digits; ``nan`` where there is none (no samples)."""
    return "nan" if value is None else f"{value:.6g}"


def _chain_numerics(num: dict[str, Any]) -> list[str]:
    """The line that says which setting the chain's runs used and its error at the best fit."""
    setting = num.get("setting")
    if not setting:
        return []
    disc = setting["discretiser"]
    scheme = ", ".join([disc["name"], *(f"{k} {v}" for k, v in disc.items() if k != "name")])
    where = "the fit's setting" if num.get("sampling_ladder_level") is None else \
        f"sampling step {num['sampling_ladder_level']}"
    error = "" if num.get("numerical_error") is None else \
        f"; error at the best fit {num['numerical_error']:.2g} = {num['error_over_noise']:.2g} of the noise"
    return [f"  chain's runs: {scheme}, {setting['method']} rtol {setting['rtol']:g} ({where}{error})"]


def spread_text(spread: dict[str, dict[str, float]]) -> str:
    """The repetitions' spread, one line per parameter."""
    lines = [f"{'parameter':<24} {'mean':>12} {'std':>10} {'sem':>10} {'mean fit SE':>11}  n"]
    for key, s in spread.items():
        lines.append(f"{key:<24} {s['mean']:12.6g} {s['std']:10.3g} {s['standard_error_of_mean']:10.3g} "
                     f"{s['mean_fit_standard_error']:11.3g}  {s['n']}")
    return "\n".join(lines)

