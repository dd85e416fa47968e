"""The supplement's finite-volume discretiser (built-in plugin ``finite-volume``)."""

from typing import Literal

from bendoframe_plugins.finite_volume.system import FiniteVolumeSystem
from pydantic import Field

from bendoframe.interfaces import Discretiser, PluginParams
from bendoframe.interfaces.capabilities import Capabilities
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.interfaces.model import Model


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
    capabilities = Capabilities.everything()

    def build(self, model: Model, cells: int) -> FiniteVolumeSystem:
        return FiniteVolumeSystem(model, cells, conservative=self.params.boundary_flux == "conservative")


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(FiniteVolume)
