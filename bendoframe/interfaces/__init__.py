"""The bottom layer: the abstract interfaces a plugin implements, one per kind, and the pure
data they exchange (the model, meniscus and drop states, events, statuses).

Nothing here imports another layer of bendoframe; every other layer, and every plugin,
builds on it.
"""

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.discretiser import Discretiser
from bendoframe.interfaces.effect import DropState, Effect, EffectEvent
from bendoframe.interfaces.events import Event, Switch
from bendoframe.interfaces.geometry import Geometry
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.interfaces.model import Model
from bendoframe.interfaces.observer import Observer, Step, Stop
from bendoframe.interfaces.ode import OdeSystem
from bendoframe.interfaces.params import Plugin, PluginConfigError, PluginParams, PluginReturnError
from bendoframe.interfaces.pinnable import PinnableSystem
from bendoframe.interfaces.pinning import PinningLaw
from bendoframe.interfaces.scheme_settings import Ladder, SchemeSettings
from bendoframe.interfaces.status import Status
from bendoframe.interfaces.support import (
    DEFLECTION,
    MOMENT,
    SHEAR,
    SLOPE,
    BeamSupport,
    EndConditions,
    SupportConditions,
)
from bendoframe.interfaces.system import System
from bendoframe.interfaces.wetting import MeniscusMode, MeniscusState, Side, WettingLaw

__all__ = [
    "DEFLECTION",
    "MOMENT",
    "SHEAR",
    "SLOPE",
    "BalanceSystem",
    "BeamSupport",
    "Discretiser",
    "DropState",
    "Effect",
    "EffectEvent",
    "EndConditions",
    "Event",
    "Geometry",
    "Ladder",
    "MeniscusMode",
    "MeniscusState",
    "Model",
    "Observer",
    "OdeSystem",
    "PinnableSystem",
    "PinningLaw",
    "Plugin",
    "PluginConfigError",
    "PluginParams",
    "PluginReturnError",
    "SchemeSettings",
    "Side",
    "Status",
    "Step",
    "Stop",
    "SupportConditions",
    "Switch",
    "System",
    "WettingLaw",
    "hookimpl",
]
