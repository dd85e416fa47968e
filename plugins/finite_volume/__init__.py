"""The supplement's finite-volume discretiser (built-in plugin ``finite-volume``)."""

from typing import Literal

from pydantic import Field

from bendoframe.hookspecs import hookimpl
from bendoframe.interfaces import Discretiser, PluginParams
from bendoframe.model import Model

from .system import FiniteVolumeSystem


class FiniteVolumeParams(PluginParams):
    boundary_flux: Literal["conservative", "paper"] = Field(
        "conservative",
        description=(
            "'conservative': zero flux through the meniscus faces, volume kept to round-off; "
            "'paper': the supplement's face average, which leaks volume at O(dz^2)"
        ),
    )


class FiniteVolume(Discretiser):
    """Cell averages of U = (x_+ - x_-) h on the mapped drop, ghost points at the menisci."""

    name = "finite-volume"
    Params = FiniteVolumeParams
    min_cells = 8
    # Round-off in the fifth difference of the flux grows like n^6 (docs/accuracy.md): from
    # about 140 cells it outweighs what refinement gains, and at 1600 the runs of
    # tests/test_hard_cases.py still finish. 2000 leaves that study room and refuses the
    # 10^4..10^5 cells whose steps collapse under round-off (and whose sparse LU costs minutes).
    max_cells = 2000

    def build(self, model: Model, cells: int) -> FiniteVolumeSystem:
        return FiniteVolumeSystem(model, cells, conservative=self.params.boundary_flux == "conservative")


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(FiniteVolume)
