"""The pressure-unknown Chebyshev scheme (built-in plugin ``spectral-pressure``)."""

from bendoframe.hookspecs import hookimpl
from bendoframe.interfaces import Discretiser
from bendoframe.model import Model

from .system import SpectralPressureSystem


class SpectralPressure(Discretiser):
    """Pressure at Chebyshev points of the drop, deflection by exact integration, Galerkin mass balances.

    Notes
    -----
    ``numerics.cells`` is the degree N of the pressure polynomial (N + 1 unknowns plus the
    two menisci). The flux is a first derivative of the unknowns rather than a fifth
    difference of the state, so drops of any length run in double precision and the error
    falls spectrally with N (8 to 12 give six digits of t_0.7 for the reference scene).
    The system is an index-1 DAE advanced by :class:`bendoframe.dae_bdf.BalanceBDF`
    (``numerics.method = "BDF"``). Effects enter as in the finite-volume scheme (body force
    in the flux, losses through the menisci, shear jumps in the dry cubics); a pinned
    meniscus (contact-angle hysteresis) holds its position while its pressure is free.
    """

    name = "spectral-pressure"
    min_cells = 4
    # The error falls spectrally: N = 8..12 gives six digits of t_0.7, so 128 is far past any
    # useful degree, yet keeps the default numerics.cells = 100 valid. Each step factorises
    # dense (N + 1)-square matrices: 130 KiB at N = 128, where N = 10^5 asks for tens of GiB;
    # the Chebyshev differentiation's round-off grows like N^2 (1.6e-12 at 128).
    max_cells = 128

    def build(self, model: Model, cells: int) -> SpectralPressureSystem:
        return SpectralPressureSystem(model, cells)


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(SpectralPressure)
