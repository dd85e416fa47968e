"""The model at a track's times: one scene run per parameter vector, interpolated.

The run's meniscus path is kept at every accepted step with the front's speed, so x_+ at
the measured times comes from the cubic Hermite interpolant of (t, x_+, dx_+/dt), which is
as accurate as the integrator's own dense output (third order in the step); x_- has no
recorded speed and is interpolated by a monotone cubic (PCHIP).

Before the model's t = 0 (track times below t0) the drop is where the scene places it:
the walls are held until release. After the run has ended the drop stays where it ended:
at the free end (``reached_x1``) or trapped between touching walls (``walls_touch``),
both real predictions that a later measured point is compared with. A parameter vector
that gives no valid scene, or a run that fails, gets a *penalty*: every residual is twice
the largest possible distance in the channel, so the search moves away from it without
ever seeing a NaN.

Runs are remembered by their parameters (:meth:`ModelTrack.run`); the independent runs of a
Jacobian, a coarse grid or a posterior's walkers are run together first
(:meth:`ModelTrack.run_many`, through :func:`~bendoframe.scenes.runner.run_scenes`), and each
prediction then reads its run from the memo.
"""

from __future__ import annotations

import copy
import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

from bendoframe.host.manager import Plugins, load_plugins
from bendoframe.interfaces.status import Status
from bendoframe.results.result import Result
from bendoframe.scenes.runner import run_scene, run_scenes
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, validate
from bendoframe.studies.fit.parameters import T0, FreeParameter, set_dotted
from bendoframe.studies.fit.track import LENGTH_UNITS, TIME_UNITS, Track, resolve_units

#: The scheme each evaluation uses unless the scene names its discretiser: the
#: pressure-unknown Chebyshev scheme at degree 8, four digits of t_0.7 in ~40 ms
#: (docs/performance.md), far below the scatter of a tracked meniscus. The BDF's short
#: steps, not the default Radau's: the track is read off the path between steps by the
#: recorded speeds, which at degree 8 part from the path's slope by 1e-2 late in a run,
#: and over Radau's long steps that made the covariance's difference quotients see the
#: step sequence (the exactly degenerate (E, b) pair measured a correlation of -0.9987).
#: It is the first step of :data:`.model_setting.LADDER`: a fit whose track is less noisy
#: than its error allows moves to a finer step (``fit_track``). The runs make no spatial
#: estimate of their own (``numerics.error_estimate``: a fifth of their cost): a fit measures
#: its model's error against a converged run (:mod:`.model_setting`).
FAST_NUMERICS = {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6, "method": "BDF",
                 "error_estimate": False}
#: The run is asked to last this much longer than the track's last time needs, so that a
#: later t0 a little earlier can use the same run.
_T_END_MARGIN = 1.25
#: Runs remembered per process (each holds a path of a few hundred steps), shared by every
#: task a pool worker is given for the same scene and free keys.
_MEMO = 64
_RUNS: dict[tuple, Result | str] = {}


@cache
def _plugins(modules: tuple[str, ...]) -> Plugins:
    """The registries, once per process (workers of a pool each build their own)."""
    return load_plugins(modules)


def fit_mapping(raw: dict[str, Any], scene: Scene) -> dict[str, Any]:
    """The scene as a mapping, with the fast scheme unless ``raw`` names a discretiser."""
    mapping = scene.model_dump(mode="json")
    if "discretiser" not in (raw.get("numerics") or {}):
        mapping["numerics"] = {**mapping["numerics"], **copy.deepcopy(FAST_NUMERICS)}
    return mapping


@dataclass
class Prediction:
    """The model's positions at the track's times (track units) and how its run ended.

    ``ok`` is false for a penalty (invalid scene or failed run); ``result`` is ``None`` then
    only if no run was possible.
    """

    x_plus: np.ndarray
    x_minus: np.ndarray | None
    ok: bool
    status: str
    message: str
    result: Result | None = None
    time_factor: float = 1.0
    length_factor: float = 1.0
    t0: float = 0.0

    def model_time(self, t_track: np.ndarray) -> np.ndarray:
        """Track times in the model's units (tau_c from its t = 0)."""
        return (np.asarray(t_track) - self.t0) / self.time_factor

    def track_time(self, t_model: np.ndarray) -> np.ndarray:
        """Model times in the track's units and clock."""
        return np.asarray(t_model) * self.time_factor + self.t0


@dataclass
class ModelTrack:
    """A scene mapping, its free parameters and one track: residuals of a parameter vector."""

    mapping: dict[str, Any]
    free: tuple[FreeParameter, ...]
    track: Track
    plugin_modules: tuple[str, ...] = ()
    units: tuple[str, str] = field(init=False)
    #: L in the track's units at the starting parameters (for the channel check and penalty).
    length: float = field(init=False)

    #: names the scene, free keys and plugins: the key of this fit's runs in ``_RUNS``
    fingerprint: str = field(init=False, repr=False)

    def __post_init__(self) -> None:
        text = json.dumps([self.mapping, self.keys, list(self.plugin_modules)], sort_keys=True)
        self.fingerprint = hashlib.sha256(text.encode()).hexdigest()
        self.units = resolve_units(self.track, self.mapping.get("laboratory") is not None)
        scene, _ = self.scene(np.array([p.initial for p in self.free]))
        self.length = self.factors(scene)[1]

    def forget(self) -> None:
        """Drop this fit's remembered runs (in this process)."""
        for key in [k for k in _RUNS if k[0] == self.fingerprint]:
            del _RUNS[key]

    def remembered(self) -> int:
        """How many runs of this fit this process remembers."""
        return sum(1 for k in _RUNS if k[0] == self.fingerprint)

    @property
    def keys(self) -> list[str]:
        return [p.key for p in self.free]

    @property
    def n_free(self) -> int:
        return len(self.free)

    def scene(self, values: np.ndarray) -> tuple[Scene, float]:
        """The validated scene at ``values`` and its t0 (:class:`SceneError` if invalid)."""
        mapping, t0 = self.mapping, 0.0
        for p, v in zip(self.free, values):
            if p.key == T0:
                t0 = float(v)
            else:
                mapping = set_dotted(mapping, p.key, float(v))
        scene = validate(mapping, _plugins(self.plugin_modules))
        return scene, t0

    def factors(self, scene: Scene) -> tuple[float, float]:
        """Track time per tau_c and track length per L for this scene."""
        time_unit, length_unit = self.units
        lab = scene.laboratory
        t_f = 1.0 if time_unit == "tau_c" else lab.capillary_time / TIME_UNITS[time_unit]
        x_f = 1.0 if length_unit == "L" else lab.length / LENGTH_UNITS[length_unit]
        return t_f, x_f

    def predict(self, values: np.ndarray) -> Prediction:
        """The model at ``values``, interpolated at the track's times."""
        try:
            scene, t0 = self.scene(values)
        except SceneError as exc:
            return self._penalty(str(exc).splitlines()[0])
        t_f, x_f = self.factors(scene)
        t_needed = (self.track.t[-1] - t0) / t_f
        if t_needed <= 0.0:  # every measured time lies before the model's start
            x_plus = np.full(self.track.t.size, scene.x_plus0 * x_f)
            x_minus = None if self.track.x_minus is None else np.full(self.track.t.size, scene.x_minus0 * x_f)
            return Prediction(x_plus, x_minus, True, "not_started", "", None, t_f, x_f, t0)
        outcome = self.run(values, scene, t_needed)
        if isinstance(outcome, str):
            return self._penalty(outcome)
        result = outcome
        if result.status == Status.FAILED:
            return self._penalty(result.message, result)
        tau = (self.track.t - t0) / t_f
        x_plus = x_f * _hermite_path(result, tau)
        x_minus = None
        if self.track.x_minus is not None:
            x_minus = x_f * _held(PchipInterpolator(*_distinct(result.t, result.x_minus)), result, tau,
                                  result.x_minus)
        return Prediction(x_plus, x_minus, True, result.status.value, result.message, result, t_f, x_f, t0)

    def run(self, values: np.ndarray, scene: Scene, t_needed: float) -> Result | str:
        """The scene's run lasting at least ``t_needed`` (tau_c), or why it could not run.

        Runs are remembered by their physical parameters (not t0): a shift of the track's
        clock only re-interpolates the same path, so the search's steps and derivatives in
        t0 cost no run. A remembered run that stopped at its ``t_end`` before ``t_needed``
        is run again, longer.
        """
        key = self._key(values)
        known = self._known(key, t_needed)
        if known is not None:
            return known
        return self._remember(key, _run_alone(_lasting(scene, t_needed)))

    def run_many(self, values_list: Sequence[np.ndarray]) -> None:
        """Run together (:func:`~bendoframe.scenes.runner.run_scenes`) the runs of
        ``values_list`` that :meth:`run` does not remember, and remember them, so that
        :meth:`predict` at each of them reads its run. Invalid scenes are left to
        :meth:`predict` (its penalty), as are vectors whose measured times all lie before t0."""
        wanted: dict[tuple, tuple[Scene, float]] = {}  # the longest run each key needs
        for values in values_list:
            try:
                scene, t0 = self.scene(values)
            except SceneError:
                continue
            t_needed = (self.track.t[-1] - t0) / self.factors(scene)[0]
            key = self._key(values)
            if t_needed > max(0.0, wanted.get(key, (scene, 0.0))[1]) and self._known(key, t_needed) is None:
                wanted[key] = (scene, t_needed)
        keys = list(wanted)
        for start in range(0, len(keys), _MEMO):  # no more at once than the memo holds
            chunk = keys[start : start + _MEMO]
            scenes = [_lasting(*wanted[k]) for k in chunk]
            try:
                outcomes: list[Result | str] = list(run_scenes(scenes))
            except SceneError:  # a scene its discretiser refuses: each alone, the refusal its penalty
                outcomes = [_run_alone(scene) for scene in scenes]
            for key, outcome in zip(chunk, outcomes):
                self._remember(key, outcome)

    def predict_many(self, values_list: Sequence[np.ndarray]) -> list[Prediction]:
        """:meth:`predict` at each vector, their runs run together (:meth:`run_many`)."""
        out = []
        for start in range(0, len(values_list), _MEMO):
            chunk = values_list[start : start + _MEMO]
            self.run_many(chunk)
            out += [self.predict(values) for values in chunk]
        return out

    def _key(self, values: np.ndarray) -> tuple:
        return (self.fingerprint, *(float(v) for p, v in zip(self.free, values) if p.key != T0))

    def _known(self, key: tuple, t_needed: float) -> Result | str | None:
        """The remembered run of ``key`` if it lasts ``t_needed`` (or ended before it)."""
        known = _RUNS.get(key)
        if known is not None and not (
            isinstance(known, Result) and known.status == Status.T_END and known.t[-1] < t_needed
        ):
            return known
        return None

    def _remember(self, key: tuple, outcome: Result | str) -> Result | str:
        if isinstance(outcome, Result) and outcome.status == Status.INTERRUPTED:
            # the run kept its path and returned; the fit must stop too (Ctrl-C, SIGTERM)
            raise KeyboardInterrupt
        if key not in _RUNS and len(_RUNS) >= _MEMO:
            _RUNS.pop(next(iter(_RUNS)))
        _RUNS[key] = outcome
        return outcome

    def _penalty(self, message: str, result: Result | None = None) -> Prediction:
        far = 2.0 * max(self.length, float(np.max(self.track.x_plus)))
        x_minus = None if self.track.x_minus is None else self.track.x_minus + far
        return Prediction(self.track.x_plus + far, x_minus, False, "failed", message, result)

    def weights(self) -> np.ndarray:
        """1/sigma for every measured position (ones without uncertainties)."""
        tr = self.track
        plus = np.ones(tr.t.size) if tr.sigma_plus is None else 1.0 / tr.sigma_plus
        if tr.x_minus is None:
            return plus
        minus = np.ones(tr.t.size) if tr.sigma_minus is None else 1.0 / tr.sigma_minus
        return np.concatenate([plus, minus])

    def data(self) -> np.ndarray:
        tr = self.track
        return tr.x_plus if tr.x_minus is None else np.concatenate([tr.x_plus, tr.x_minus])

    def residuals_of(self, prediction: Prediction) -> np.ndarray:
        """(model - data) / sigma, x_+ first then x_-."""
        model = prediction.x_plus if prediction.x_minus is None else np.concatenate(
            [prediction.x_plus, prediction.x_minus])
        return (model - self.data()) * self.weights()

    def residuals(self, values: np.ndarray) -> np.ndarray:
        return self.residuals_of(self.predict(values))

    def residuals_many(self, values_list: Sequence[np.ndarray]) -> list[np.ndarray]:
        """:meth:`residuals` at each vector, their runs run together (:meth:`predict_many`)."""
        return [self.residuals_of(prediction) for prediction in self.predict_many(values_list)]


def _lasting(scene: Scene, t_needed: float) -> Scene:
    """The scene's run to a little past ``t_needed``, without wall profiles (a fit reads the
    meniscus paths only; profiles are ~10 % of a run's cost)."""
    run = scene.run.model_copy(update={"t_end": t_needed * _T_END_MARGIN, "profiles": 0})
    return scene.model_copy(update={"run": run})


def _run_alone(scene: Scene) -> Result | str:
    """The scene's result, or why its discretiser refused it."""
    try:
        return run_scene(scene)
    except SceneError as exc:  # e.g. a discretiser that refuses this model
        return str(exc).splitlines()[0]


def _distinct(t: np.ndarray, *ys: np.ndarray) -> tuple[np.ndarray, ...]:
    """Drop repeated times (an event can record the same instant twice): keep the last."""
    keep = np.append(np.diff(t) > 0.0, True)
    return (t[keep], *(y[keep] for y in ys))


def _held(curve, result: Result, tau: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``curve`` inside the run, the first value before it and the last value after it."""
    t = result.t
    inside = np.clip(tau, t[0], t[-1])
    out = curve(inside) if t.size > 1 else np.full(tau.shape, values[0])
    out = np.where(tau <= t[0], values[0], out)
    return np.where(tau >= t[-1], values[-1], out)


def _hermite_path(result: Result, tau: np.ndarray) -> np.ndarray:
    """x_+ at model times ``tau`` from the cubic Hermite interpolant of the run's steps."""
    t, x, v = _distinct(result.t, result.x_plus, result.dx_plus)
    if t.size < 2:
        return np.full(tau.shape, x[0])
    return _held(CubicHermiteSpline(t, x, v), result, tau, result.x_plus)
