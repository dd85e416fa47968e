"""Fitting the model to measured meniscus tracks (``bendoframe fit``).

- :mod:`~bendoframe.studies.fit.track` - reading and checking a track CSV (or a folder of them)
- :mod:`~bendoframe.studies.fit.parameters` - free keys, bounds and the time offset t0
- :mod:`~bendoframe.studies.fit.model_track` - the model at the track's times, runs remembered
- :mod:`~bendoframe.studies.fit.model_setting` - the model's setting, chosen from the track's noise
- :mod:`~bendoframe.studies.fit.least_squares` - coarse multi-start and trust-region fits
- :mod:`~bendoframe.studies.fit.derivatives` - finite-difference Jacobians, the search's coordinates
- :mod:`~bendoframe.studies.fit.uncertainty` - standard errors, correlations, degeneracies
- :mod:`~bendoframe.studies.fit.profile` - profile-likelihood intervals
- :mod:`~bendoframe.studies.fit.fit_track` - one track's whole analysis, and the repetitions' spread
- :mod:`~bendoframe.studies.fit.posterior` - emcee posterior (the ``fit`` extra)
- :mod:`~bendoframe.studies.fit.posterior_summary` - its medians, credible intervals and chain length
- :mod:`~bendoframe.studies.fit.report`, :mod:`~bendoframe.studies.fit.plot` - the report and its figures
- :mod:`~bendoframe.studies.fit.synthetic` - tracks made by the model, for tests and examples
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.scenes.scene_io import apply_overrides, read_mapping, validate
from bendoframe.studies.fit.errors import FitInputError
from bendoframe.studies.fit.fit_track import TrackFit, fit_track, make_model
from bendoframe.studies.fit.model_track import fit_mapping
from bendoframe.studies.fit.parameters import parse_free
from bendoframe.studies.fit.report import text, track_report
from bendoframe.studies.fit.synthetic import synthetic_track, write_track
from bendoframe.studies.fit.track import Track, read_tracks
from bendoframe.studies.fit.workers import Workers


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
    :func:`~bendoframe.studies.fit.fit_track.fit_track` (``loss``, ``starts``, ``profile``...).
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
