"""A plugin named in a scene, and the strict base of every scene table.

A plugin spec is ``"name"`` or ``{ name = "...", key = value }``; validating a scene resolves
it against the registries of the plugin set passed in the validation context and validates
its parameters once, keeping both with the spec (:meth:`PluginSpec.create`).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, PrivateAttr, ValidationInfo, model_validator

from bendoframe.host.manager import Plugins
from bendoframe.interfaces import Plugin, PluginParams


class StrictModel(BaseModel):
    # strict: a TOML `true` is not the number 1, nor "0.3" the number 0.3
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True, strict=True)


class PluginSpec(StrictModel):
    """A plugin by name, with its parameters: ``"name"`` or ``{ name = "...", key = value }``."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)
    name: str
    #: The registered class and its validated parameters, set when the scene is validated.
    _plugin: tuple[type[Plugin], PluginParams] | None = PrivateAttr(default=None)

    @model_validator(mode="before")
    @classmethod
    def _from_string(cls, value: Any) -> Any:
        return {"name": value} if isinstance(value, str) else value

    @property
    def params(self) -> dict[str, Any]:
        """The parameters other than the name, as written in the scene."""
        return dict(self.model_extra or {})

    @property
    def plugin_class(self) -> type[Plugin]:
        """The registered class this spec names."""
        return self._resolved()[0]

    def create(self) -> Plugin:
        """An instance of the plugin with the parameters validated with the scene."""
        cls, params = self._resolved()
        return cls(params)

    def _resolved(self) -> tuple[type[Plugin], PluginParams]:
        if self._plugin is None:
            raise RuntimeError(f"plugin spec {self.name!r} was never validated against a plugin set")
        return self._plugin


def plugins_of(info: ValidationInfo) -> Plugins:
    """The plugin set a scene is validated against: given, never a hidden default."""
    plugins = (info.context or {}).get("plugins")
    if plugins is None:  # a bug in the caller, not a bad scene: a TypeError, not a field error
        raise TypeError(
            "a scene is validated against a plugin set: "
            "Scene.model_validate(data, context={'plugins': plugins}) or bendoframe.validate(data)"
        )
    return plugins


def named(value: Any, default: str) -> Any:
    """A plugin table that gives only parameters names the default plugin: ``--set
    numerics.discretiser.degree=12`` on a scene that names no discretiser sets the default's."""
    if isinstance(value, dict) and "name" not in value:
        return {"name": default, **value}
    return value


def resolved(spec: PluginSpec, kind: str, info: ValidationInfo) -> PluginSpec:
    """Check that ``spec`` names a registered plugin, validate its parameters, keep both."""
    registry = plugins_of(info)[kind]
    if spec.name not in registry:
        raise ValueError(f"unknown {kind} {spec.name!r}; registered: {', '.join(registry.names())}")
    cls = registry.get(spec.name)
    unknown = sorted(set(spec.params) - set(cls.Params.model_fields))
    if unknown:
        known = ", ".join(cls.Params.model_fields) or "none"
        raise ValueError(f"{kind} {spec.name!r} has no parameter {', '.join(map(repr, unknown))}; "
                         f"its parameters: {known}")
    spec._plugin = (cls, cls.Params.model_validate(spec.params))
    return spec
