"""The abstract interfaces a plugin implements, one per kind."""

from .discretiser import Discretiser, SemiDiscreteSystem
from .effect import DropState, Effect, EffectEvent
from .geometry import Geometry
from .params import Plugin, PluginConfigError, PluginParams
from .pinning import PinningLaw
from .support import DEFLECTION, MOMENT, SHEAR, SLOPE, BeamSupport, EndConditions, SupportConditions
from .wetting import MeniscusMode, MeniscusState, Side, WettingLaw

__all__ = [
    "DEFLECTION",
    "MOMENT",
    "SHEAR",
    "SLOPE",
    "BeamSupport",
    "Discretiser",
    "DropState",
    "Effect",
    "EffectEvent",
    "EndConditions",
    "Geometry",
    "MeniscusMode",
    "MeniscusState",
    "PinningLaw",
    "Plugin",
    "PluginConfigError",
    "PluginParams",
    "SemiDiscreteSystem",
    "Side",
    "SupportConditions",
    "WettingLaw",
]
