"""The supplement's finite-volume discretiser (built-in plugin ``finite-volume``)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from bendoframe_plugins.finite_volume.roundoff import refusal
from pydantic import Field

from bendoframe.interfaces import Discretiser, Ladder, PluginParams, SchemeSettings
from bendoframe.interfaces.capabilities import Capabilities
from bendoframe.interfaces.discretiser import tolerance_refusal
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.interfaces.model import Model

if TYPE_CHECKING:
    from bendoframe_plugins.finite_volume.system import FiniteVolumeSystem


class FiniteVolumeParams(PluginParams):
    # Round-off in the fifth difference of the flux grows like n^5 (docs/accuracy.md): from
    # about 140 cells it outweighs what refinement gains, and check_settings refuses a grid whose
    # predicted noise swamps the drop's speed (1600 cells at the reference drop). 2000 refuses
    # the 10^4..10^5 cells whose steps collapse under round-off (and whose sparse LU costs minutes).
    cells: int = Field(100, ge=8, le=2000, description="cells across the drop (the paper's 100)")
    boundary_flux: Literal["paper", "conservative"] = Field(
        "paper",
        description=(
            "'paper': the supplement's face average through the meniscus faces, which leaks "
            "volume at O(dz^2); 'conservative': zero flux there, volume kept to round-off"
        ),
    )
    fifth_differences: Literal["weighted", "successive"] = Field(
        "weighted",
        description=(
            "'weighted': D_zzzzz as the supplement's six-point weighted sum; 'successive': as "
            "five successive differences, which keep the cells' own round-off (docs/stability.md)"
        ),
    )
    meniscus_closure: Literal["one-sided", "centred"] = Field(
        "one-sided",
        description=(
            "'one-sided': the supplement's w, w' at a meniscus from the four nearest cells; "
            "'centred': from centred stencils over ghosts and cells, regular as a meniscus "
            "reaches a clamp (docs/stability.md)"
        ),
    )


#: The tightest tolerance accepted: below it the fifth differences' round-off (docs/stability.md,
#: "Limit 1") outweighs what the tolerance asks for, and a tighter one buys steps, not digits.
MIN_RTOL = 1e-10


class FiniteVolume(Discretiser):
    """Cell averages of U = (x_+ - x_-) h on the mapped drop, ghost points at the menisci.

    Notes
    -----
    The supplement's scheme, second order in the cells (``numerics.discretiser.cells``). Its
    meniscus speeds are fifth differences of the state, so its round-off floor grows like
    (cells / V_hat)^5 (:mod:`.roundoff`): settings past it are refused before a run.
    """

    name = "finite-volume"
    Params = FiniteVolumeParams
    settings = SchemeSettings(
        resolution="cells", method="BDF", rtol=1e-6, atol=1e-9,
        ladder=Ladder(resolutions=(25, 35, 50, 70, 100), rtols=(1e-7, 1e-6), quick=(25, 35, 50), order=2.0),
    )
    capabilities = Capabilities.everything()

    def check_settings(self, model: Model, rtol: float, atol: float) -> str | None:
        """Tolerances double precision resolves, and the round-off floor of :mod:`.roundoff`."""
        return (tolerance_refusal(rtol, atol, min_rtol=MIN_RTOL)
                or refusal(self.params.cells, model.volume, model.bendability, model.x_plus0))

    def build(self, model: Model) -> FiniteVolumeSystem:
        # scipy.sparse: only when built
        from bendoframe_plugins.finite_volume.system import FiniteVolumeSystem

        return FiniteVolumeSystem(
            model, self.params.cells, conservative=self.params.boundary_flux == "conservative",
            successive=self.params.fifth_differences == "successive",
            centred=self.params.meniscus_closure == "centred",
        )


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(FiniteVolume)
