"""What a bendoframe plugin may implement.

Each hook hands the plugin a :class:`~bendoframe.host.registry.Registry` of one kind; the
plugin adds its classes to it by name. The full contract of each hook, with its physics,
is on ``docs/plugin_hooks.md``.
"""

import pluggy

hookspec = pluggy.HookspecMarker("bendoframe")
hookimpl = pluggy.HookimplMarker("bendoframe")


@hookspec
def bendoframe_register_supports(registry):
    """Add beam supports: linear conditions on the deflection at x = 0 and x = 1."""


@hookspec
def bendoframe_register_wetting_laws(registry):
    """Add wetting laws: the capillary pressure w_xxxx imposed at each meniscus."""


@hookspec
def bendoframe_register_geometries(registry):
    """Add channel geometries: the undeformed half-gap h0(x)."""


@hookspec
def bendoframe_register_discretisers(registry):
    """Add discretisers: schemes that turn the model into a system of ODEs or balances."""


@hookspec
def bendoframe_register_effects(registry):
    """Add effects: extra physics a scene may switch on by name."""


@hookspec
def bendoframe_register_observers(registry):
    """Add observers: what a scene may ask to be watched on every accepted step and reported."""
