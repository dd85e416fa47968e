"""The model's numerical setting inside a fit, chosen from the track's noise.

A fit compares the model with a track whose positions scatter by sigma (stated, or the
residuals' own deviation s). The model's numerical error in x_+(t) must stay well below
that, or it moves the best fit and the intervals by a part of a standard error that the
report does not show. The rule: the error, measured at the best fit against a converged
``REFERENCE`` run and taken in units of each point's noise, stays below
``NOISE_FRACTION``; the fit uses the cheapest step of ``LADDER`` that meets it.

The ladder is the spectral-pressure scheme at a fixed degree with BDF (a fixed
resolution and BDF's short steps keep the residuals smooth in the parameters, which the
finite-difference Jacobians need: see :data:`.model_track.FAST_NUMERICS`), tightening
the integrator, whose rtol sets the error at degree 8. Measured on eight scenes over nu
in [-8, 8], V_hat in [0.1, 0.4], x_+(0) in [0.5, 0.7] (40 times to the free end, against
``REFERENCE``): the largest errors in x_+ were 3e-4, 3e-5, 5e-6 and 5e-7 for the four
steps, at ~1, 1.4, 1.9 and 2.6 times the first step's cost. The reference (``accuracy``
1e-10: the scheme choosing its degree by error control, and its integrator's
tolerances following the gap) agrees with degree 16 at rtol 1e-10 to 2-4e-7 of L, the
floor below which an error cannot be measured this way.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np

from bendoframe.studies.fit.model_track import FAST_NUMERICS, ModelTrack

#: The model's error in x_+ may be at most this fraction of the track's noise.
NOISE_FRACTION = 0.1
#: The settings a fit may use, cheapest first (the first is the fit's fast scheme).
LADDER: tuple[dict[str, Any], ...] = (
    FAST_NUMERICS,
    {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-7, "atol": 1e-10, "method": "BDF",
     "error_estimate": False},
    {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-8, "atol": 1e-11, "method": "BDF",
     "error_estimate": False},
    {"discretiser": {"name": "spectral-pressure", "degree": 12}, "rtol": 1e-9, "atol": 1e-12, "method": "BDF",
     "error_estimate": False},
)
#: The converged run the error is measured against (see the module's docstring).
REFERENCE: dict[str, Any] = {"discretiser": {"name": "spectral-pressure"}, "accuracy": 1e-10,
                             "method": None, "rtol": None, "atol": None,  # the scheme's own
                             "error_estimate": True}


@dataclass
class NumericalError:
    """The model's numerical error at the best fit, and the noise it is compared with.

    ``error`` is the largest |x_setting - x_reference| over the track's positions (track
    length units), ``ratio`` the largest of it in units of each point's noise (the stated
    sigma, or the residuals' deviation s); ``None`` where the reference could not run
    (``message`` says why). ``level`` is the setting's step of ``LADDER``, or ``None``
    for a scene that names its own numerics (kept as given).
    """

    setting: dict[str, Any]
    level: int | None
    error: float | None
    ratio: float | None
    noise: float
    noise_from: str
    message: str = ""

    @property
    def below(self) -> bool:
        """Whether the error is measured and below ``NOISE_FRACTION`` of the noise."""
        return self.ratio is not None and self.ratio < NOISE_FRACTION

    def as_dict(self) -> dict[str, Any]:
        return {"setting": self.setting, "ladder_level": self.level, "numerical_error": self.error,
                "error_over_noise": self.ratio, "noise": self.noise, "noise_from": self.noise_from,
                "limit": NOISE_FRACTION, "reference": REFERENCE, "message": self.message}


def _numerics(setting: dict[str, Any]) -> dict[str, Any]:
    """A ladder step or the reference as the numerics of a dumped scene (no stray accuracy)."""
    out = copy.deepcopy(setting)
    out.setdefault("accuracy", None)
    return out


def ladder_level(model: ModelTrack) -> int | None:
    """The step of ``LADDER`` the model's numerics are, or ``None`` (the scene's own)."""
    numerics = model.mapping.get("numerics") or {}
    for i, step in enumerate(LADDER):
        if all(numerics.get(k) == v for k, v in step.items()):
            return i
    return None


def with_numerics(model: ModelTrack, setting: dict[str, Any]) -> ModelTrack:
    """The same scene, free parameters and track with these numerics."""
    mapping = {**model.mapping, "numerics": {**model.mapping["numerics"], **_numerics(setting)}}
    return ModelTrack(mapping, model.free, model.track, model.plugin_modules)


def noise(model: ModelTrack, residuals: np.ndarray, dof: int) -> tuple[float, str]:
    """The track's noise in the residuals' units: 1 with stated sigmas, else s."""
    if model.track.has_uncertainties:
        return 1.0, "sigma"
    return float(np.sqrt(residuals @ residuals / max(dof, 1))), "residuals"


def measure(model: ModelTrack, x: np.ndarray, residuals: np.ndarray, dof: int) -> NumericalError:
    """The model's error at ``x`` against ``REFERENCE``, in the track's noise.

    Costs one run (the reference); the model's own run at ``x`` is remembered.
    """
    level = ladder_level(model)
    scale, source = noise(model, residuals, dof)
    setting = {k: model.mapping["numerics"][k] for k in ("discretiser", "method", "rtol", "atol", "accuracy")}
    reference = with_numerics(model, REFERENCE).predict(x)
    own = model.predict(x)
    if not reference.ok or not own.ok:
        why = reference.message if not reference.ok else own.message
        return NumericalError(setting, level, None, None, scale, source, f"not measured: {why}")
    weighted = model.residuals_of(own) - model.residuals_of(reference)  # (x_own - x_ref) / sigma
    unweighted = weighted / model.weights()
    ratio = float(np.max(np.abs(weighted))) / scale if scale > 0 else float("inf")
    return NumericalError(setting, level, float(np.max(np.abs(unweighted))), ratio, scale, source)


def finer(model: ModelTrack, x: np.ndarray, found: NumericalError, residuals: np.ndarray,
          dof: int) -> tuple[ModelTrack, NumericalError]:
    """The cheapest step of ``LADDER`` above the model's whose error at ``x`` is below the
    rule (or the last step), and its measured error; one run per step tried."""
    model_at, measured = model, found
    start = found.level if found.level is not None else len(LADDER) - 1
    for step in LADDER[start + 1:]:
        model_at = with_numerics(model, step)
        measured = measure(model_at, x, residuals, dof)
        if measured.below:
            break
    return model_at, measured
