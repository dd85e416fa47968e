"""The plugins of bendoframe's plugin guide (docs/plugin_guide.md): two supports and an observer.

bendoframe loads this module through its entry point and calls the hooks below.
"""

from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe_guide_plugins.largest_deflection import LargestDeflection
from bendoframe_guide_plugins.supports import FreeClamped, PinnedPinned

__version__ = "0.1.0"


@hookimpl
def bendoframe_register_supports(registry):
    registry.add(FreeClamped)
    registry.add(PinnedPinned)


@hookimpl
def bendoframe_register_observers(registry):
    registry.add(LargestDeflection)
