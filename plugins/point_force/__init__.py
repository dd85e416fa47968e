"""The small-drop (point-force) model as a discretiser (built-in plugin ``point-force``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from bendoframe.interfaces import Discretiser, Model, SchemeSettings, hookimpl
from bendoframe.interfaces.capabilities import Capabilities

if TYPE_CHECKING:
    from bendoframe_plugins.point_force.system import PointForceSystem
    from bendoframe_plugins.point_force.train import PointForceTrainSystem


class PointForce(Discretiser):
    """The supplement's V_hat << 1 limit: the drop is a point force, dx_+/dt = -sign(nu) h_x / 3.

    Notes
    -----
    Two unknowns, (x_-, x_+), and no resolution to set: the wall shape is the
    point-load beam solution of the scene's support (eqs. S38-S41) and the speed comes from
    the wall slope at the drop (eq. S33). Derived for equal contact angles (eq. S17) and
    no extra effects; a scene with another wetting law or any effect is refused. A train of
    drops is K point loads on the one strip, each at its drop's front (:mod:`.train`).
    """

    name = "point-force"
    settings = SchemeSettings(method="BDF", rtol=1e-6, atol=1e-9)
    capabilities = Capabilities(wetting_laws=frozenset({"equal-angles"}), trains=True)

    def build(self, model: Model) -> PointForceSystem | PointForceTrainSystem:
        """One drop's system, or a train's (:mod:`.train`)."""
        # scipy.sparse: only when built
        from bendoframe_plugins.point_force.system import PointForceSystem
        from bendoframe_plugins.point_force.train import PointForceTrainSystem

        return PointForceTrainSystem(model) if model.is_train else PointForceSystem(model)


@hookimpl
def bendoframe_register_discretisers(registry):
    registry.add(PointForce)
