"""The drops of a scene: one drop (``[drop]``), or a train (``[[drops]]``) whose drops are
checked to lie on the strip, in order and apart.

A train is an array of tables, the drop nearest x = 0 first::

    [[drops]]
    volume = 0.2      # V_hat of this drop (in a laboratory scene: its volume, "2 uL")
    x_plus = 0.45     # its front meniscus at t = 0
    [[drops]]
    volume = 0.2
    x_plus = 0.75

Every drop lies on 0 <= x_-(0) < x_+(0) <= 1 with x_-(0) = x_plus - V_hat, and each starts
beyond the one before it with dry strip between them: x_-(0) of drop i + 1 lies beyond
x_+(0) of drop i. In a laboratory scene a drop's ``volume`` is read as
``laboratory.drop_volume`` is (a bare number in microlitres, or a string with units) and
checked for plausibility the same way. Every refusal is one line naming the drop by its
place in the list and the field, ``drops.1.x_plus``.
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from bendoframe.scenes.lab_plausibility import check_drop_volume
from bendoframe.scenes.laboratory import Laboratory
from bendoframe.scenes.units import to_unit

#: As every scene section: no unknown keys, no non-finite numbers, no strings read as numbers.
_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True, strict=True)


class Drop(BaseModel):
    """One drop (``[drop]``): its length V_hat = x_+(0) - x_-(0) and where its front starts."""

    model_config = _STRICT
    volume: float | None = Field(default=None, gt=0.0, le=1.0, description="V_hat = x_+(0) - x_-(0)")
    x_plus: float = Field(gt=0.0, le=1.0, description="x_+(0), the front meniscus at t = 0")


class TrainDrop(BaseModel):
    """One drop of a train: its volume and where its front meniscus starts."""

    model_config = _STRICT

    volume: float | str = Field(
        description="V_hat = x_+(0) - x_-(0) in (0, 1]; in a laboratory scene the drop's volume, "
        "microlitres (or e.g. '2 uL')",
    )
    x_plus: float = Field(gt=0.0, le=1.0, description="x_+(0), this drop's front meniscus at t = 0")

    @field_validator("volume", mode="plain")
    @classmethod
    def _number_or_quantity(cls, value: Any) -> float | str:
        """A finite number, or a string for a laboratory scene to read (not a boolean)."""
        if isinstance(value, str):
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"a number (or, with [laboratory], a volume such as '2 uL'), not {type(value).__name__}")  # noqa: TRY004
        if not math.isfinite(value):
            raise ValueError("must be finite")
        return float(value)


def checked_train(drops: list[TrainDrop], lab: Laboratory | None) -> list[TrainDrop]:
    """The train with each laboratory volume read in microlitres, after every check: raise
    ``ValueError`` with one line naming the first drop and field that fails.

    Parameters
    ----------
    drops
        The ``[[drops]]`` tables, validated one by one.
    lab
        The scene's laboratory, or ``None`` for a dimensionless scene.
    """
    if not drops:
        raise ValueError("drops: an empty train; give one [[drops]] table per drop (or [drop] for one drop)")
    if lab is not None and lab.relative_volume is not None:
        given = "drop_volume" if lab.drop_volume is not None else "drop_length"
        raise ValueError(f"drops: V_hat is given twice, by laboratory.{given} and by each drops.N.volume; "
                         f"remove laboratory.{given} (it is one [drop]'s)")
    read = [_read(drop, i, lab) for i, drop in enumerate(drops)]
    drops, lengths = [drop for drop, _ in read], [V for _, V in read]
    for i, (drop, V) in enumerate(read):
        if drop.x_plus - V < 0.0:
            raise ValueError(f"drops.{i}.x_plus: x_plus - V_hat = x_-(0) = {drop.x_plus - V:.6g} must be >= 0 "
                             f"(the drop must fit between x = 0 and x_+(0))")
    for i in range(1, len(drops)):
        rear, front = drops[i - 1].x_plus, drops[i].x_plus
        if front <= rear:
            raise ValueError(f"drops.{i}.x_plus = {front:.6g} must lie beyond drops.{i - 1}.x_plus = {rear:.6g}: "
                             "list the drops in order along the strip, the one nearest x = 0 first")
        if front - lengths[i] <= rear:
            raise ValueError(f"drops.{i}.x_plus: its rear meniscus x_-(0) = {front - lengths[i]:.6g} is at or "
                             f"before drops.{i - 1}.x_plus = {rear:.6g}: the drops overlap (give dry strip "
                             "between them)")
    return drops


def _read(drop: TrainDrop, i: int, lab: Laboratory | None) -> tuple[TrainDrop, float]:
    """Drop ``i`` (in a laboratory scene its volume read in microlitres) and its V_hat."""
    where = f"drops.{i}.volume"
    if lab is None:
        if isinstance(drop.volume, str):
            raise ValueError(f"{where}: V_hat is a number; a volume with units ({drop.volume[:30]!r}) "
                             "needs [laboratory]")
        if not 0.0 < drop.volume <= 1.0:
            raise ValueError(f"{where} = {drop.volume:.6g}: V_hat must lie in (0, 1]")
        return drop, drop.volume
    try:
        volume = to_unit(drop.volume, "uL", "a volume", where)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    if volume <= 0.0:
        raise ValueError(f"{where} = {volume:g} uL: a drop's volume must be > 0")
    check_drop_volume(lab, volume, where)
    return drop.model_copy(update={"volume": volume}), lab.relative_volume_of(volume)
