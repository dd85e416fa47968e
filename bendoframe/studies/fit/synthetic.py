"""Synthetic tracks made by the model itself: the known answer a fit must give back.

A run of the scene is sampled at chosen times of an experiment's clock that started
``t0`` before the model's t = 0 (so the model's t is the track's t - t0), and Gaussian
noise of a given standard deviation is added to the positions.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bendoframe.studies.fit.model_track import ModelTrack
from bendoframe.studies.fit.parameters import T0, FreeParameter
from bendoframe.studies.fit.track import Track


def synthetic_track(
    mapping: dict,
    times: np.ndarray,
    *,
    t0: float = 0.0,
    noise: float = 0.0,
    rng: np.random.Generator | None = None,
    with_x_minus: bool = False,
    with_sigma: bool = False,
    name: str = "synthetic",
) -> Track:
    """The scene's x_+ (and x_-) at track ``times``, plus N(0, ``noise``^2) on each position.

    Units are the scene's own (seconds and metres for a laboratory scene). With
    ``with_sigma`` the track states ``noise`` as every point's uncertainty.
    """
    times = np.asarray(times, dtype=float)
    template = Track(name, times, np.zeros_like(times), np.zeros_like(times) if with_x_minus else None)
    model = ModelTrack(mapping, (FreeParameter(T0, -np.inf, np.inf, t0, 1.0),), template)
    prediction = model.predict(np.array([t0]))
    if not prediction.ok:
        raise ValueError(f"the scene's run failed: {prediction.message}")
    rng = rng or np.random.default_rng(0)
    x_plus = prediction.x_plus + noise * rng.standard_normal(times.size)
    x_minus = None
    if with_x_minus:
        x_minus = prediction.x_minus + noise * rng.standard_normal(times.size)
    sigma = np.full(times.size, noise) if with_sigma and noise > 0 else None
    return Track(name, times, x_plus, x_minus, sigma, sigma if with_x_minus else None)


def write_track(track: Track, path: str | Path, units: str | None = None) -> Path:
    """Write a track as CSV (``units``: a ``# units:`` line such as ``"s m"``)."""
    path = Path(path)
    columns = {"t": track.t, "x_plus": track.x_plus}
    if track.x_minus is not None:
        columns["x_minus"] = track.x_minus
    if track.sigma_plus is not None:
        columns["sigma_plus"] = track.sigma_plus
    if track.sigma_minus is not None:
        columns["sigma_minus"] = track.sigma_minus
    lines = [f"# units: {units}"] if units else []
    lines.append(",".join(columns))
    lines += [",".join(repr(float(c[i])) for c in columns.values()) for i in range(track.t.size)]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path
