"""The small-drop (point-force) model as a discretiser (built-in plugin ``point-force``)."""

from bendoframe.hookspecs import hookimpl
from bendoframe.interfaces import Discretiser, PluginConfigError
from bendoframe.model import Model
from plugins.equal_angles import EqualAngles

from .system import PointForceSystem


class PointForce(Discretiser):
    """The supplement's V_hat << 1 limit: the drop is a point force, dx_+/dt = -sign(nu) h_x / 3.

    Notes
    -----
    Two unknowns, (x_-, x_+), whatever ``numerics.cells`` says: the wall shape is the
    point-load beam solution of the scene's support (eqs. S38-S41) and the speed comes from
    the wall slope at the drop (eq. S33). Derived for equal contact angles (eq. S17) and
    no extra effects; a scene with another wetting law or any effect is refused.
    """

    name = "point-force"
    min_cells = 1

    def build(self, model: Model, cells: int) -> PointForceSystem:
        if not isinstance(model.wetting, EqualAngles):
            raise PluginConfigError(  # noqa: TRY004 -- a scene error, not a type bug
                f"the point-force model is derived for equal contact angles (p = -nu / h); "
                f"physics.wetting = {model.wetting.name!r} is not supported by it"
            )
        if model.effects:
            names = ", ".join(effect.name for effect in model.effects)
            raise PluginConfigError(
                f"the point-force model has no terms for physics.effects ({names}); "
                "use the finite-volume discretiser"
            )
        return PointForceSystem(model)


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(PointForce)
