"""The pressure-unknown Chebyshev scheme (built-in plugin ``spectral-pressure``)."""

import numpy as np
from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem
from bendoframe_plugins.spectral_pressure.train.initial_state import flattest_train_state
from bendoframe_plugins.spectral_pressure.train.system import SpectralTrainSystem
from pydantic import Field

from bendoframe.interfaces import Discretiser, Ladder, PluginParams, SchemeSettings
from bendoframe.interfaces.capabilities import Capabilities
from bendoframe.interfaces.discretiser import tolerance_refusal
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.interfaces.model import Model

#: The tightest tolerance measured to run cleanly (reference scene, N = 12: 506, 719 and
#: 1026 steps at 1e-11, 1e-12, 1e-13 with atol = rtol).
MIN_RTOL = 1e-13
#: The degree a run that chooses its own starts at: the reference scene's motion needs 12 to
#: 16 (docs/accuracy.md), and the error control raises it where a front's gap closes.
START_DEGREE = 12
#: The relative accuracy asked of the rates when a scene leaves ``numerics.accuracy`` out:
#: the reference scene's t_0.7 to six digits.
DEFAULT_ACCURACY = 1e-6


class SpectralPressureParams(PluginParams):
    # The error falls spectrally: N = 8..12 gives six digits of t_0.7 on the reference scene,
    # but a front whose gap closes to 1e-3 needs 160..192 for five digits of the gap (the
    # pressure -nu/h_+ grows like 1/gap). Each step factorises dense (N + 1)-square matrices:
    # 0.5 MiB at N = 256; the Chebyshev differentiation's round-off grows like N^2 (7e-12).
    degree: int | None = Field(
        None, ge=4, le=256,
        description="the degree N of the pressure polynomial on the drop; left out, the run chooses it by "
                    "error control to numerics.accuracy (starting from 12)",
    )


class SpectralPressure(Discretiser):
    """Pressure at Chebyshev points of the drop, deflection by exact integration, Galerkin mass balances.

    Notes
    -----
    ``numerics.discretiser.degree`` is the degree N of the pressure polynomial (N + 1
    unknowns plus the two menisci). The flux is a first derivative of the unknowns rather than a fifth
    difference of the state, so drops of any length run in double precision and the error
    falls geometrically with N (N = 16 with Radau IIA at rtol 1e-5, the default, gives six
    digits of t_0.7 for the reference scene and resolves the pressure layer at a front whose
    gap closes as it leaves, across the paper's map; docs/performance.md, docs/stability.md).
    The system is an index-1 DAE advanced by :class:`bendoframe.solver.balance_radau.BalanceRadau`
    (``numerics.method = "Radau"``, the default) or :class:`bendoframe.solver.balance_bdf.BalanceBDF`
    (``"BDF"``). Effects enter as in the finite-volume scheme (body force
    in the flux, losses through the menisci, shear jumps in the dry cubics); a pinned
    meniscus (contact-angle hysteresis) holds its position while its pressure is free.
    """

    name = "spectral-pressure"
    Params = SpectralPressureParams
    settings = SchemeSettings(
        resolution="degree", method="Radau", rtol=1e-5, atol=1e-8,
        ladder=Ladder(resolutions=(4, 6, 8, 10, 12, 14, 16), rtols=(1e-10, 1e-7), quick=(4, 6, 8, 10, 12),
                      convergence="geometric"),
        accuracy=DEFAULT_ACCURACY,
    )
    capabilities = Capabilities.everything(trains=True)

    def check_settings(self, model: Model, rtol: float, atol: float) -> str | None:
        """Tolerances down to 1e-13 (the reference scene runs there in 1026 steps at N = 12)."""
        return tolerance_refusal(rtol, atol, min_rtol=MIN_RTOL)

    def build(self, model: Model) -> SpectralPressureSystem | SpectralTrainSystem:
        """The system at the scene's degree, or at :data:`START_DEGREE` for the run to adapt: one
        drop's, or a train's (:mod:`.train`)."""
        degree = self.params.degree or START_DEGREE
        if not model.is_train:
            return SpectralPressureSystem(model, degree)
        K = len(model.drops)
        volumes = np.array([drop.volume for drop in model.drops])
        train = SpectralTrainSystem(model, degree, tuple(range(K)), np.zeros(K * (degree + 3)), volumes)
        train._y0 = flattest_train_state(train)
        return train


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(SpectralPressure)
