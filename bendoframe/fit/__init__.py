"""Fitting the model to measured meniscus tracks (``bendoframe fit``).

- :mod:`~bendoframe.fit.track` - reading and checking a track CSV (or a folder of them)
- :mod:`~bendoframe.fit.parameters` - free keys, bounds and the time offset t0
- :mod:`~bendoframe.fit.model_track` - the model at the track's times, runs remembered
- :mod:`~bendoframe.fit.least_squares` - coarse multi-start and trust-region fits
- :mod:`~bendoframe.fit.uncertainty` - standard errors, correlations, degeneracies
- :mod:`~bendoframe.fit.profile` - profile-likelihood intervals
- :mod:`~bendoframe.fit.fit_track` - one track's whole analysis, and the repetitions' spread
- :mod:`~bendoframe.fit.posterior` - emcee posterior (the ``fit`` extra)
- :mod:`~bendoframe.fit.report`, :mod:`~bendoframe.fit.plot` - the report and its figures
- :mod:`~bendoframe.fit.synthetic` - tracks made by the model, for tests and examples
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..plugin_manager import Plugins, default_plugins
from ..scene_io import apply_overrides, read_mapping, validate
from .errors import FitInputError
from .fit_track import TrackFit, fit_track, make_model
from .model_track import fit_mapping
from .parameters import parse_free
from .report import text, track_report
from .synthetic import synthetic_track, write_track
from .track import Track, read_tracks
from .workers import Workers


def fit(
    scene: str | Path | dict[str, Any],
    track: str | Path | Track,
    free: str | list[str],
    *,
    overrides: list[str] = (),
    jobs: int = 1,
    plugins: Plugins | None = None,
    **options: Any,
) -> TrackFit:
    """Fit one track: the Python form of ``bendoframe fit SCENE TRACK --free FREE``.

    ``scene`` is a scene file or mapping, ``track`` a CSV file or a :class:`Track`, ``free``
    the ``--free`` text (``"physics.bendability=1:20,t0"``); ``options`` go to
    :func:`~bendoframe.fit.fit_track.fit_track` (``loss``, ``starts``, ``profile``...).
    """
    plugins = plugins or default_plugins()
    raw = read_mapping(scene) if isinstance(scene, (str, Path)) else dict(scene)
    raw = apply_overrides(raw, list(overrides))
    mapping = fit_mapping(raw, validate(raw, plugins))
    (tr,) = [track] if isinstance(track, Track) else read_tracks(track)[:1]
    model = make_model(tr, mapping, parse_free([free] if isinstance(free, str) else list(free)), plugins)
    with Workers(jobs) as workers:
        return fit_track(model, workers, **options)


__all__ = [
    "FitInputError", "Track", "TrackFit", "fit", "fit_mapping", "fit_track", "make_model",
    "read_tracks", "synthetic_track", "text", "track_report", "write_track",
]
