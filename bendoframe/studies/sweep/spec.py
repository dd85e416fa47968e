"""Sweep files: a base scene, the axes to vary and where the records go.

A sweep file is TOML (or JSON/YAML, like a scene)::

    [sweep]
    base = "reference.toml"        # a scene file, relative to this file ...
    output = "sweep_nu"            # record directory, from the current one (default: file stem)
    combine = "product"            # every combination of the axes, or "zip" them in step
    t_X = [0.7, 0.8]               # record t_X for these X (default [0.7])
    set = ["numerics.discretiser.degree=8"]  # overrides applied to the base before the axes
    max_wall_s = 600               # give up on a case after this long (default: never)

    [axes]                         # any scene field, by its dotted name
    "physics.bendability" = [2.0, 5.0, 8.0]
    "drop.volume" = { start = 0.2, stop = 0.5, num = 4 }          # numpy.linspace
    "drop.x_plus" = { start = 0.5, stop = 0.8, num = 4, scale = "log" }

``[base]`` may hold a whole scene inline instead of ``sweep.base``. Axes may also be
written as nested tables (``[axes.physics] bendability = [...]``).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from bendoframe.scenes.scene_io import (
    SceneError,
    apply_overrides,
    format_errors,
    read_mapping,
    scene_file,
)

_RANGE_KEYS = {"start", "stop", "num", "scale"}
#: The most cases one sweep may hold; counted from the axis lengths before any case is made.
MAX_CASES = 100_000


class SweepError(ValueError):
    """A sweep file that cannot be read or does not validate; the message names the field."""


class Range(BaseModel):
    """``num`` values from ``start`` to ``stop`` (both included), evenly or logarithmically spaced."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    start: float
    stop: float
    num: int = Field(ge=1, le=100_000)
    scale: Literal["linear", "log"] = "linear"

    @model_validator(mode="after")
    def _positive_for_log(self) -> Range:
        if self.scale == "log" and (self.start <= 0.0 or self.stop <= 0.0):
            raise ValueError("a log range needs start > 0 and stop > 0")
        return self

    def values(self) -> list[float]:
        """The axis values as Python floats."""
        if self.scale == "log":
            grid = np.geomspace(self.start, self.stop, self.num)
        else:
            grid = np.linspace(self.start, self.stop, self.num)
        return [float(v) for v in grid]


def _range_errors(exc: ValidationError) -> str:
    """A range's problems on one line: ``num: Input should be ...; a log range needs ...``."""
    parts = []
    for e in exc.errors():
        where = ".".join(str(p) for p in e["loc"])
        parts.append(f"{where + ': ' if where else ''}{e['msg'].removeprefix('Value error, ')}")
    return "; ".join(parts)


def _is_range(value: Any) -> bool:
    return isinstance(value, dict) and "start" in value and set(value) <= _RANGE_KEYS


def flatten_axes(axes: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"physics": {"bendability": [..]}}`` -> ``{"physics.bendability": [..]}``."""
    flat: dict[str, Any] = {}
    for key, value in axes.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and not _is_range(value):
            flat.update(flatten_axes(value, f"{name}."))
        else:
            flat[name] = value
    return flat


class SweepSpec(BaseModel):
    """A validated sweep: the base scene mapping, the axes and how to combine them.

    ``base`` is a scene mapping (a path given in a file is read when the file is loaded);
    ``output`` is the directory of the record store.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    base: dict[str, Any] = Field(description="the scene every case starts from")
    axes: dict[str, list[Any]] = Field(description="dotted scene field -> values")
    combine: Literal["product", "zip"] = Field(default="product", description="grid or lock-step")
    t_X: list[float] = Field(default=[0.7], description="record t_X for these X in (0, 1)")
    set: list[str] = Field(default_factory=list, description="KEY=VALUE overrides of the base")
    max_wall_s: float | None = Field(
        default=None, gt=0.0, description="per-case wall-time limit, s"
    )
    output: Path = Field(default=Path("sweep"), description="directory of the record store")

    @field_validator("axes", mode="before")
    @classmethod
    def _axes(cls, value: Any) -> Any:
        if not isinstance(value, dict) or not value:
            raise ValueError("give at least one axis: a dotted scene field and its values")
        out = {}
        for name, values in flatten_axes(value).items():
            if _is_range(values):
                try:
                    values = Range.model_validate(values).values()
                except ValidationError as exc:
                    raise ValueError(f"axis {name!r}: {_range_errors(exc)}") from None
            if not isinstance(values, list) or not values:
                raise ValueError(f"axis {name!r}: a non-empty list or {{start, stop, num}}")
            if any(isinstance(v, float) and not math.isfinite(v) for v in values):
                raise ValueError(f"axis {name!r}: values must be finite")
            out[name] = values
        return out

    @field_validator("t_X")
    @classmethod
    def _t_X(cls, value: list[float]) -> list[float]:
        bad = [X for X in value if not 0.0 < X < 1.0]
        if bad or not value:
            raise ValueError(f"each X must lie in 0 < X < 1 (got {bad or value})")
        return sorted(set(value))

    @model_validator(mode="after")
    def _zip_lengths(self) -> SweepSpec:
        lengths = {name: len(v) for name, v in self.axes.items()}
        if self.combine == "zip":
            if len(set(lengths.values())) > 1:
                raise ValueError(f"combine = 'zip' needs axes of equal length (got {lengths})")
            if max(lengths.values()) > MAX_CASES:
                raise ValueError(f"axes: {max(lengths.values())} cases, more than {MAX_CASES}; split the sweep")
        elif math.prod(lengths.values()) > MAX_CASES:
            sizes = " x ".join(str(n) for n in lengths.values())
            raise ValueError(f"axes: {sizes} = {math.prod(lengths.values()):.3g} cases, more than "
                             f"{MAX_CASES}; split the sweep or use combine = 'zip'")
        return self

    def base_scene(self) -> dict[str, Any]:
        """The base mapping with ``set`` applied (a fresh copy)."""
        try:
            return apply_overrides(copy.deepcopy(self.base), list(self.set))
        except SceneError as exc:
            raise SweepError(f"sweep.set: {exc}") from None


def sweep_from_mapping(data: dict[str, Any], root: Path = Path(".")) -> SweepSpec:
    """A :class:`SweepSpec` from a sweep file's mapping; a relative ``sweep.base`` is in ``root``."""
    data = dict(data)
    table = data.pop("sweep", {})
    if not isinstance(table, dict):
        raise SweepError(f"sweep: a table ([sweep]), not {type(table).__name__}")
    table = dict(table)
    axes = data.pop("axes", None)
    inline = data.pop("base", None)
    if data:
        raise SweepError(
            f"unknown sections {sorted(data)}; a sweep file has [sweep], [axes], [base]"
        )
    base_path = table.pop("base", None)
    if (base_path is None) == (inline is None):
        raise SweepError('give the base scene once: sweep.base = "scene.toml" or a [base] table')
    if base_path is not None:
        try:
            if not isinstance(base_path, str):
                raise SweepError(f"sweep.base: a file name, not {type(base_path).__name__}")
            inline = read_mapping(root / base_path)
        except SceneError as exc:
            raise SweepError(f"sweep.base: {exc}") from None
    try:
        return SweepSpec.model_validate({**table, "base": inline, "axes": axes})
    except ValidationError as exc:
        raise SweepError(_prefixed(exc)) from None


def _prefixed(exc: ValidationError) -> str:
    """Validation errors named as they are written in the file (``sweep.t_X``, ``axes``)."""
    lines = []
    for line in format_errors(exc).splitlines():
        field = line.split(":", 1)[0].split(".")[0]
        lines.append(line if field in ("axes", "base") else f"sweep.{line}")
    return "\n".join(lines)


def load_sweep(path: str | Path, output: str | Path | None = None) -> SweepSpec:
    """Read and validate a sweep file.

    The base scene is found relative to the sweep file (a packaged ``example:NAME``'s
    beside the example); the output directory (``output``, else ``sweep.output``, else the
    file's stem) relative to the current directory, as ``bendoframe run`` writes its
    result here.
    """
    try:
        path = scene_file(path)
        data = read_mapping(path, "sweep")
    except SceneError as exc:
        raise SweepError(f"sweep file: {exc}") from None
    spec = sweep_from_mapping(data, path.parent)
    if output is not None:
        return spec.model_copy(update={"output": Path(output)})
    if "output" not in data.get("sweep", {}):
        return spec.model_copy(update={"output": Path(path.stem)})
    return spec
