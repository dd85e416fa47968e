"""Scenes: the validated description of one run (TOML, JSON or YAML on disk).

Every number is checked for range and finiteness, unknown keys are rejected, and every
plugin name is resolved against the registries of the plugin set passed in the validation
context (``Scene.model_validate(data, context={"plugins": plugins})``; the functions in
:mod:`bendoframe.scenes.scene_io` do this). Each plugin's parameters are validated there,
once, and kept with its class, so a scene that validates can run, with exactly those plugins.
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import (
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationInfo,
    field_validator,
    model_validator,
)

from bendoframe.host.manager import Plugins
from bendoframe.interfaces.model import DropAt
from bendoframe.scenes.drops import Drop, TrainDrop, checked_train
from bendoframe.scenes.laboratory import Laboratory
from bendoframe.scenes.numerics import Numerics
from bendoframe.scenes.plugin_spec import PluginSpec, StrictModel, named, plugins_of, resolved
from bendoframe.scenes.scene_limits import profile_refusal, volume_refusal


class Channel(StrictModel):
    """How the strips are held and the shape of the undeformed channel."""

    support: PluginSpec = Field(default="clamped-free", description="beam support plugin")
    geometry: PluginSpec = Field(default="parallel", description="undeformed half-gap h0(x)")

    @field_validator("support", mode="before")
    @classmethod
    def _default_support(cls, v: Any) -> Any:
        return named(v, "clamped-free")

    @field_validator("geometry", mode="before")
    @classmethod
    def _default_geometry(cls, v: Any) -> Any:
        return named(v, "parallel")

    @field_validator("support")
    @classmethod
    def _support(cls, v: PluginSpec, info: ValidationInfo) -> PluginSpec:
        return resolved(v, "support", info)

    @field_validator("geometry")
    @classmethod
    def _geometry(cls, v: PluginSpec, info: ValidationInfo) -> PluginSpec:
        return resolved(v, "geometry", info)


class Physics(StrictModel):
    """Bendability, wetting law and any extra effects."""

    bendability: float | None = Field(default=None, description="nu = L^4 gamma cos(theta) / (H0^2 B)")
    wetting: PluginSpec = Field(default="equal-angles", description="meniscus pressure law")
    effects: list[PluginSpec] = Field(default_factory=list, description="extra physics, by name")

    @field_validator("wetting", mode="before")
    @classmethod
    def _default_wetting(cls, v: Any) -> Any:
        return named(v, "equal-angles")

    @field_validator("wetting")
    @classmethod
    def _wetting(cls, v: PluginSpec, info: ValidationInfo) -> PluginSpec:
        return resolved(v, "wetting", info)

    @field_validator("effects")
    @classmethod
    def _effects(cls, v: list[PluginSpec], info: ValidationInfo) -> list[PluginSpec]:
        names = [spec.name for spec in v]
        if len(set(names)) != len(names):
            raise ValueError(f"an effect is listed twice: {names}")
        return [resolved(spec, "effect", info) for spec in v]


class Run(StrictModel):
    """When to stop and what to keep."""

    t_end: float = Field(default=1000.0, gt=0.0, description="end time (units of tau_c)")
    touch_gap: float = Field(default=1e-3, gt=0.0, lt=1.0, description="walls_touch threshold on h")
    profiles: int = Field(
        default=32, ge=0, le=100_000,
        description="keep h(x, t) at up to this many times evenly spaced over the run, and at its "
        "end (at least half as many; 0: only the paths)",
    )
    profile_points: int = Field(default=201, ge=2, le=100_000, description="points on 0 <= x <= 1")
    output: str | None = Field(
        default=None, min_length=1, max_length=4096,
        description="where to write the result (.npz), relative to the scene file's directory and "
        "inside it (the command line's -o may write anywhere)",
    )
    max_wall_s: float = Field(
        default=600.0, gt=0.0, le=1e7,
        description="give up, with status failed and the path so far, after this many seconds",
    )
    equilibrium_speed: float = Field(
        default=1e-7, gt=0.0, lt=1.0,
        description="stop with status equilibrium once both menisci's mean speed over the latest "
        "half of the run is below this (a drop at rest, on any support)",
    )
    observers: list[PluginSpec] = Field(
        default_factory=list,
        description="observer plugins, by name, that watch every step and report in the result",
    )

    @field_validator("observers")
    @classmethod
    def _observers(cls, v: list[PluginSpec], info: ValidationInfo) -> list[PluginSpec]:
        names = [spec.name for spec in v]
        if len(set(names)) != len(names):
            raise ValueError(f"an observer is listed twice: {names}")
        return [resolved(spec, "observer", info) for spec in v]

    @field_validator("output")
    @classmethod
    def _output(cls, v: str | None) -> str | None:
        if v is not None and ("\0" in v or not v.strip()):
            raise ValueError("a file name: not blank, and without NUL characters")
        return v

    @model_validator(mode="after")
    def _held(self) -> Run:
        if (refusal := profile_refusal(self.profiles, self.profile_points)) is not None:
            raise ValueError(refusal)
        return self


class Scene(StrictModel):
    """One run: channel, the drop (``[drop]``) or a train of drops (``[[drops]]``), physics,
    numerics and run control; optionally laboratory units.

    The train is the field ``train``, written ``drops`` in a scene (and in its dump);
    :attr:`drops` gives every drop of either kind as the model holds it.
    """

    # a train is written [[drops]]; the field's own name leaves `drops` to every drop
    model_config = ConfigDict(serialize_by_alias=True)

    channel: Channel = Field(default_factory=dict)  # dicts: validated with the context
    drop: Drop | None = None
    physics: Physics = Field(default_factory=dict)
    numerics: Numerics = Field(default_factory=dict)
    run: Run = Field(default_factory=dict)
    laboratory: Laboratory | None = None
    # after laboratory: a train's volumes are read in its units
    train: list[TrainDrop] | None = Field(
        default=None, alias="drops", description="a train of drops, the one nearest x = 0 first",
    )
    _plugins: Plugins | None = PrivateAttr(default=None)

    @field_validator("train")
    @classmethod
    def _train(cls, v: list[TrainDrop] | None, info: ValidationInfo) -> list[TrainDrop] | None:
        if v is None or "laboratory" not in info.data:  # an invalid laboratory is reported already
            return v
        return checked_train(v, info.data["laboratory"])

    @model_validator(mode="after")
    def _parameters(self, info: ValidationInfo) -> Scene:
        self._plugins = plugins_of(info)
        if (self.drop is None) == (self.train is None):
            raise ValueError("give one drop as [drop] or a train as [[drops]]"
                             + (", not both" if self.drop is not None else ""))
        lab = self.laboratory
        if lab is None:
            if self.physics.bendability is None:
                raise ValueError("physics.bendability is required (or give [laboratory])")
            if self.drop is not None and self.drop.volume is None:
                raise ValueError("drop.volume is required (or give [laboratory])")
        else:
            if self.physics.bendability is not None:
                raise ValueError("with [laboratory], physics.bendability is derived: remove it")
            if self.drop is not None and (lab.relative_volume is None) == (self.drop.volume is None):
                raise ValueError(
                    "with [laboratory], V_hat is derived from laboratory.drop_volume or drop_length: "
                    "give one of them, or drop.volume (a measured V_hat) alone"
                )
        if not math.isfinite(self.bendability):
            raise ValueError("physics.bendability must be finite")
        if self.drop is not None and self.x_minus0 < 0.0:
            raise ValueError(
                f"drop.x_plus - drop.volume = x_-(0) = {self.x_minus0:.6g} must be >= 0 "
                "(the drop must fit between the clamp and x_+(0))"
            )
        if (refusal := volume_refusal(self)) is not None:
            raise ValueError(refusal)
        return self

    @property
    def plugins(self) -> Plugins:
        """The plugin set the scene was validated against (its results record their versions)."""
        if self._plugins is None:
            raise RuntimeError("the scene was never validated against a plugin set")
        return self._plugins

    @property
    def bendability(self) -> float:
        """nu, given or derived from the laboratory quantities."""
        if self.laboratory is not None:
            return self.laboratory.bendability
        return float(self.physics.bendability)

    @property
    def drops(self) -> tuple[DropAt, ...]:
        """Every drop, in order along the strip, as the model holds it: V_hat (derived in a
        laboratory scene) and x_+(0). One for ``[drop]``."""
        if self.train is None:
            return (DropAt(self._single_volume(), self.drop.x_plus),)
        lab = self.laboratory
        return tuple(DropAt(d.volume if lab is None else lab.relative_volume_of(d.volume), d.x_plus)
                     for d in self.train)

    @property
    def volume(self) -> float:
        """V_hat, given or derived: the drop's, or all the train's liquid."""
        if self.train is None:
            return self._single_volume()
        return math.fsum(d.volume for d in self.drops)

    def _single_volume(self) -> float:
        if self.laboratory is not None and self.laboratory.relative_volume is not None:
            return self.laboratory.relative_volume
        return float(self.drop.volume)

    @property
    def x_minus0(self) -> float:
        """x_-(0) = x_+(0) - V_hat: the drop's rear meniscus (a train's rearmost)."""
        return self.drops[0].x_minus0

    @property
    def x_plus0(self) -> float:
        """x_+(0): the drop's front meniscus (a train's foremost)."""
        return self.drops[-1].x_plus0
