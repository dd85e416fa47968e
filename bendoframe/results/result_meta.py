"""The ``meta`` document of a result file: its fields declared with their types, and read strictly.

``meta`` is JSON (a key named twice is refused, :mod:`bendoframe.results.strict_json`) and
is checked against :class:`Meta` without coercion: a string where a number belongs, a list
where a table belongs, or an unknown status is refused in one line naming the field
(``r.npz: meta.scene.physics.bendability: Input should be a valid number``). The scene is
the validated scene as the run wrote it; the sections a figure reads are checked for the
types it reads them as (the rest is kept as it is).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictInt,
    StrictStr,
    ValidationError,
    field_validator,
    model_validator,
)

from bendoframe.interfaces.status import Status
from bendoframe.results import strict_json
from bendoframe.results.bounded_read import InputFileError

Number = StrictInt | float  # a JSON number (a float field takes an int; never a string or a bool)
FORMAT = "bendoframe-result/1"


class _Loose(BaseModel):
    """A table of which only the declared fields are checked."""

    model_config = ConfigDict(extra="allow", strict=True)


class _Drop(_Loose):
    volume: Number | None = None  # V_hat
    x_plus: Number | None = None


class _TrainDrop(_Drop):
    #: V_hat, or in a laboratory train the pipetted volume as written (``"2 uL"``)
    volume: Number | StrictStr | None = None


class _Physics(_Loose):
    bendability: Number | None = None


class _Numerics(_Loose):
    """An error estimate reads the method, and the tolerances as numbers when they are there."""

    method: StrictStr | None = None
    rtol: Number = 0.0
    atol: Number = 0.0


class _Run(_Loose):
    touch_gap: Number | None = None


class _Laboratory(_Loose):
    """A laboratory run's figures are drawn in mm and seconds from these."""

    length: Number
    wall_separation: Number
    drop_volume: Number | None = None


class _Scene(_Loose):
    """The sections of the scene a figure, a summary or an error estimate reads, with the
    types they read them as (a section present is a table, never null)."""

    physics: _Physics = _Physics()
    drop: _Drop | None = None
    drops: list[_TrainDrop] | None = None
    numerics: _Numerics = _Numerics()
    run: _Run = _Run()
    laboratory: _Laboratory | None = None

    @model_validator(mode="after")
    def _volumes_are_numbers(self) -> _Scene:
        """Outside a laboratory a drop's volume is V_hat, a number (a figure prints it)."""
        if self.laboratory is None:
            for i, drop in enumerate(self.drops or []):
                if isinstance(drop.volume, str):
                    # ValueError, not TypeError: pydantic reports a validator's ValueError against the field
                    raise ValueError(f"drops.{i}.volume must be a number (V_hat) outside a laboratory scene")  # noqa: TRY004
        return self


class _Transition(_Loose):
    kind: StrictStr
    t: Number
    drops: list[StrictInt] | None = None
    end: Literal[0, 1] | None = None


class _Richardson(_Loose):
    t_07: Number | None = None
    min_gap: Number | None = None


class Meta(BaseModel):
    """What ``meta`` holds (:meth:`~bendoframe.results.result.Result.save` writes it)."""

    model_config = ConfigDict(extra="allow", strict=True)

    format: Literal["bendoframe-result/1"]
    status: StrictStr
    message: StrictStr
    stats: dict[str, Number]
    wall_s: Number
    scene: _Scene
    provenance: dict[str, Any]
    derived: dict[str, Number]
    state_changes: list[dict[str, Any]] = []
    observers: dict[str, Any] = {}
    transitions: list[_Transition] = []
    resolution_name: StrictStr | None = None
    accuracy: Number | None = None
    richardson: _Richardson | None = None
    ends: Annotated[list[StrictStr], Field(min_length=2, max_length=2)] | None = None

    @field_validator("status")
    @classmethod
    def _known(cls, value: str) -> str:
        Status.read(value)  # ValueError for a status this code does not know
        return value


def _message(error: ValidationError) -> str:
    first = error.errors()[0]
    where = ".".join(str(p) for p in first["loc"]) or "meta"
    return f"meta.{where}: {first['msg'].removeprefix('Value error, ')}"


def read(member: np.ndarray, name: str, error: type[InputFileError]) -> dict[str, Any]:
    """The ``meta`` member (a 0-d unicode array holding JSON) as a checked mapping."""
    if member.dtype.kind != "U" or member.shape != ():
        raise error(f"{name}: meta holds {member.dtype} of shape {member.shape}, not one JSON text")
    try:
        text = str(member[()])
        value = strict_json.loads(text)
    except (ValueError, UnicodeError) as exc:  # not JSON, a repeated key, code points beyond Unicode
        raise error(f"{name}: meta is not valid JSON ({' '.join(str(exc).split())[:160]})") from None
    except RecursionError:
        raise error(f"{name}: meta nests too deeply") from None
    if not isinstance(value, dict):
        raise error(f"{name}: meta is a JSON {type(value).__name__}, not a table")
    if value.get("format") != FORMAT:
        raise error(f"{name}: not a bendoframe result file (meta.format is {str(value.get('format'))[:40]!r})")
    try:
        Meta.model_validate(value)
    except ValidationError as exc:
        raise error(f"{name}: {_message(exc)}") from None
    return value


def check_against(meta: dict[str, Any], drops: int, name: str, error: type[InputFileError]) -> None:
    """Refuse merges and departures naming drops the arrays do not hold (``drops`` columns)."""
    for i, change in enumerate(meta.get("transitions", [])):
        if change["kind"] not in ("merged", "left"):
            continue
        indices = change.get("drops")
        size = 2 if change["kind"] == "merged" else 1
        if indices is None or len(indices) != size or not all(0 <= d < drops for d in indices):
            raise error(f"{name}: meta.transitions.{i}.drops = {indices}: a {change['kind']} event names "
                        f"{size} of the {drops} drops (0 to {drops - 1})")
        if change["kind"] == "left" and change.get("end") is None:
            raise error(f"{name}: meta.transitions.{i}.end: a departure names the end it left by (0 or 1)")
