"""The model's numerical setting inside a posterior chain, chosen by the fit's rule.

A chain needs no derivatives of the residuals, only their values: the reason a fit's runs
use BDF's short steps (smooth residuals for its finite-difference Jacobians,
:data:`.model_track.FAST_NUMERICS`) does not hold for it. So its runs may use Radau IIA,
which the batched integrator advances for all the walkers of a move at once, and which at
degree 8 is the more accurate of the two at a given rtol. On eight scenes over nu in [-8, 8],
V_hat in [0.1, 0.4] and x_+(0) in [0.5, 0.7] (``python tests/benchmarks/sampling_setting.py``)
the largest error in x_+ against ``REFERENCE`` is 1.2e-5 of L with Radau at rtol 1e-5 (38
steps) against 1.5e-4 with the fit's BDF at rtol 1e-6 (84 steps), at 18 against 20 ms a run
alone and 15 ms in a batch of the eight; degree 12 at rtol 1e-7 reaches 3e-7, the floor the
reference can measure, at 46 ms.

The rule is the fit's (:mod:`.model_setting`): the chain uses the cheapest step of
``SAMPLING_LADDER`` whose error at the best fit, in units of the track's noise, is below
``NOISE_FRACTION``; where none is, the fit's own setting. A scene that names its own numerics
keeps them, in the chain as in the fit.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.studies.fit.model_setting import NumericalError, measure, with_numerics
from bendoframe.studies.fit.model_track import ModelTrack

#: The settings a chain may use, cheapest first: Radau IIA without a spatial estimate of its
#: own (``numerics.error_estimate``), at degree 8 (its error there is the degree's: rtol 1e-7
#: gives 1.5e-5 against 1.2e-5 at 1e-5) and at degree 12 near the reference's floor.
SAMPLING_LADDER: tuple[dict[str, Any], ...] = tuple(
    {"discretiser": {"name": "spectral-pressure", "degree": degree}, "method": "Radau", "rtol": rtol, "atol": atol,
     "error_estimate": False}
    for degree, rtol, atol in ((8, 1e-5, 1e-8), (12, 1e-7, 1e-10))
)


def sampling_model(model: ModelTrack, fitted_numerical: NumericalError | None, x: np.ndarray,
                   residuals: np.ndarray, dof: int) -> tuple[ModelTrack, NumericalError | None, int | None]:
    """The model a chain around the best fit ``x`` runs, its measured error there, and its
    step of ``SAMPLING_LADDER`` (``None``: the fit's own model).

    ``fitted_numerical`` is the fit's own measurement (its ``level`` is ``None`` for a scene
    that names its numerics: then the fit's model is kept). Each step tried costs one run at
    ``x`` (the reference run is the fit's, remembered).
    """
    if fitted_numerical is None or fitted_numerical.level is None:
        return model, fitted_numerical, None
    for level, step in enumerate(SAMPLING_LADDER):
        candidate = with_numerics(model, step)
        measured = measure(candidate, x, residuals, dof)
        if measured.below:
            return candidate, measured, level
    return model, fitted_numerical, None
