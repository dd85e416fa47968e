"""Held-out synthetic tracks fitted twice: is the reported best fit the minimum?

Shared by the slow test (tests/studies/test_fit_minimum.py) and the script that writes
the evidence (tests/benchmarks/fit_minimum_study.py).

Each track is a scene drawn over nu in [-8, -1] and [1, 8] (a drop at |nu| < 1 takes
over 6 / (|nu| V_hat) tau_c, so its track would be many times longer than the others),
V_hat in [0.1, 0.4], x_+(0) in [0.5, 0.7], a clock offset t0 within 3 % of the time the
drop takes to the free end, and Gaussian noise of 0.001-0.005 L, stated as no sigma (the
fit estimates it). Its positions come from a converged run that is not the fit's
setting (``model_setting.REFERENCE``: spectral-pressure choosing its degree at accuracy
1e-10, with the gap-following tolerances, against the fit's fixed degree and BDF: its
x_+ agrees with degree 16 at rtol 1e-10 to 4e-7 L, below a twentieth of the smallest
noise's tenth). 40 times from the clock's 0 to 97 % of the exit time: with t0 > 0 the
first points precede the release, as when a camera runs before the walls are freed.
A scene whose drop does not reach the free end (its walls touch) is drawn again, and
counted. Each track is fitted with nu and t0 free (no bounds, as ``--free
physics.bendability,t0``) from two starts, nu at 0.8 and at 1.25 times the truth.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit import fit_mapping, fit_track, make_model, synthetic_track
from bendoframe.studies.fit.model_setting import REFERENCE
from bendoframe.studies.fit.profile import lowest
from bendoframe.studies.fit.track import Track
from bendoframe.studies.fit.workers import Workers

POINTS = 40
STARTS = (0.8, 1.25)  # nu's start as a multiple of the truth


def draw(seed: int, count: int) -> tuple[list[dict], int]:
    """``count`` track specifications (the scene's parameters, offset, noise, seed), and how
    many scenes were drawn again because their walls touched."""
    rng = np.random.default_rng(seed)
    out, redrawn = [], 0
    while len(out) < count:
        k = len(out)
        # stratified: each track's nu in its own slice of |nu| in [1, 8], signs alternating
        nu = (1.0 + 7.0 * (k // 2 + rng.uniform()) / math.ceil(count / 2)) * (1 if k % 2 == 0 else -1)
        spec = {"nu": float(nu), "volume": float(rng.uniform(0.1, 0.4)), "x_plus": float(rng.uniform(0.5, 0.7)),
                "noise": float(rng.uniform(0.001, 0.005)), "offset": float(rng.uniform(-0.03, 0.03)),
                "seed": int(rng.integers(2**31))}
        raw = _raw(spec, spec["nu"])
        result = bf.run_scene(bf.validate({**raw, "numerics": REFERENCE}))
        if result.status.value != "reached_x1":
            redrawn += 1
            continue
        spec["t_exit"] = float(result.t[-1])
        spec["t0"] = spec.pop("offset") * spec["t_exit"]
        out.append(spec)
    return out, redrawn


def _raw(spec: dict, nu: float) -> dict:
    return {"drop": {"volume": spec["volume"], "x_plus": spec["x_plus"]}, "physics": {"bendability": nu}}


def track(spec: dict) -> Track:
    """The track of ``spec``: the reference run on the experiment's clock, with noise."""
    raw = _raw(spec, spec["nu"])
    truth = bf.validate({**raw, "numerics": REFERENCE}).model_dump(mode="json")
    times = np.linspace(0.0, 0.97 * spec["t_exit"], POINTS)
    made = synthetic_track(truth, times, t0=spec["t0"], noise=spec["noise"],
                           rng=np.random.default_rng(spec["seed"]), name=f"nu{spec['nu']:+.2f}")
    return made


def fit_once(spec: dict, start: float) -> dict:
    """One fit of ``spec``'s track from nu = ``start`` x truth: what the report says."""
    raw = _raw(spec, start * spec["nu"])
    model = make_model(track(spec), fit_mapping(raw, bf.validate(raw)),
                       [("physics.bendability", -math.inf, math.inf), ("t0", -math.inf, math.inf)],
                       default_plugins())
    c0 = time.process_time()
    with Workers(1) as workers:
        fitted = fit_track(model, workers)
    low = lowest(fitted.profiles)
    num = fitted.numerical
    return {
        "start": start, "values": [float(v) for v in fitted.best.x],
        "standard_errors": [float(v) for v in fitted.uncertainty.standard_errors],
        "lowest_rise": float(low[0]), "restarts": fitted.restarts,
        "ladder_level": num.level, "error_over_noise": num.ratio, "numerical_error": num.error,
        "noise": num.noise, "reduced_chi2": fitted.reduced_chi2, "cpu_s": time.process_time() - c0,
        "warnings": fitted.warnings,
    }


def _both(spec: dict) -> dict:
    return {**spec, "fits": [fit_once(spec, s) for s in STARTS]}


def study(seed: int, count: int, jobs: int = 2) -> dict:
    """Draw ``count`` tracks and fit each from both starts (tracks spread over ``jobs``
    processes, each fit in its own process at ``jobs`` = 1)."""
    specs, redrawn = draw(seed, count)
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        tracks = list(pool.map(_both, specs))
    for t in tracks:
        a, b = t["fits"]
        se = np.array(a["standard_errors"])
        t["starts_apart_se"] = [float(v) for v in np.abs(np.array(a["values"]) - b["values"]) / se]
        t["z"] = [float(v) for v in (np.array(a["values"]) - [t["nu"], t["t0"]]) / se]
    return {"seed": seed, "count": count, "redrawn": redrawn, "tracks": tracks}


def table(result: dict) -> str:
    """The study as a markdown table, one row per track, and a summary line."""
    header = ("| nu | V_hat | x_+(0) | t0 | noise | fitted nu (SE) | z nu, t0 | lowest profile rise | "
              "restarts | setting (error / noise) | starts apart (SE) |")
    rows = [header, "|" + "---|" * 11]
    for t in result["tracks"]:
        a, b = t["fits"]
        rows.append(
            f"| {t['nu']:+.2f} | {t['volume']:.2f} | {t['x_plus']:.2f} | {t['t0']:+.4f} | {t['noise']:.4f} | "
            f"{a['values'][0]:.4f} ({a['standard_errors'][0]:.2g}) | {t['z'][0]:+.2f}, {t['z'][1]:+.2f} | "
            f"{min(a['lowest_rise'], b['lowest_rise']):+.3f} | {a['restarts']}, {b['restarts']} | "
            f"{a['ladder_level']} ({a['error_over_noise']:.3f}) | "
            f"{max(t['starts_apart_se']):.3f} |")
    return "\n".join(rows) + "\n\n" + summary(result) + "\n"


def coverage(tracks: list[dict]) -> tuple[float, float, int]:
    """The percentage of ``tracks`` with |z| < 2 in nu and in t0, and their number."""
    hits = np.array([[abs(z) < 2 for z in t["z"]] for t in tracks]).reshape(-1, 2)
    return 100 * float(hits[:, 0].mean()), 100 * float(hits[:, 1].mean()), len(tracks)


def summary(result: dict) -> str:
    fits = [f for t in result["tracks"] for f in t["fits"]]
    lowest_rise = min(f["lowest_rise"] for f in fits)
    apart = max(max(t["starts_apart_se"]) for t in result["tracks"])
    after, before = (coverage([t for t in result["tracks"] if (t["t0"] > 0) == early]) for early in (False, True))
    restarted = sum(f["restarts"] > 0 for f in fits)
    levels = np.bincount([f["ladder_level"] for f in fits], minlength=4)
    cpu = np.median([f["cpu_s"] for f in fits])
    return (f"{len(result['tracks'])} tracks ({result['redrawn']} scenes drawn again: walls touching), "
            f"{len(fits)} fits: lowest profile rise {lowest_rise:+.4f} thresholds; {restarted} fits restarted; "
            f"the two starts apart by at most {apart:.4f} SE; |z| < 2 (nu, t0) in {after[0]:.0f} %, "
            f"{after[1]:.0f} % of the {after[2]} tracks whose points all follow the release, "
            f"{before[0]:.0f} %, {before[1]:.0f} % of the {before[2]} with a point before it (t0 > 0); "
            f"settings used (ladder steps 0-3): {', '.join(map(str, levels))}; median CPU per fit {cpu:.2f} s")


def noise_floor(model, x: np.ndarray, k: int, step: float, steps: int = 10, against=None) -> float:
    """The objective's noise at ``x`` along parameter ``k``, in units of the one-sigma
    threshold s^2 (= chi^2_min / (n - 2)).

    chi^2 at ``x + j step`` for j = -steps..steps, less its least-squares quadratic in j,
    rms. A smooth objective leaves its cubic term, ~(steps step)^3 of its third
    derivative, and a kink (a track point at the release or the exit) more; ``against``
    (a model at another setting) subtracts that model's chi^2 first, so that what the two
    share cancels and what is left is the two runs' noise.
    """
    js = np.arange(-steps, steps + 1)

    def chi2(m) -> np.ndarray:
        out = []
        for j in js:
            r = m.residuals(x + j * step * np.eye(x.size)[k])
            out.append(float(r @ r))
        return np.array(out)

    values = chi2(model) - (chi2(against) if against is not None else 0.0)
    r0 = model.residuals(x)
    threshold = float(r0 @ r0) / (r0.size - x.size)
    V = np.vander(js, 3).astype(float)
    left = values - V @ np.linalg.lstsq(V, values, rcond=None)[0]
    return float(np.sqrt(np.mean(left**2)) / threshold)
