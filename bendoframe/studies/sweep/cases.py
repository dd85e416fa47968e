"""Expanding a sweep into cases: one scene mapping per combination of the axes.

A case is named by a hash of everything that determines its record (the full scene
mapping and the X of t_X), so a rerun recognises finished cases even when the axes are
reordered or extended, and reruns a case whose base scene changed.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from typing import Any

from bendoframe.scenes.dotted import set_dotted
from bendoframe.studies.sweep.spec import MAX_CASES, SweepError, SweepSpec


@dataclass(frozen=True)
class Case:
    """One point of a sweep: its scene mapping (not yet validated) and what it varies."""

    index: int
    case_id: str
    scene: dict[str, Any]
    values: dict[str, Any]
    t_X: tuple[float, ...]
    max_wall_s: float | None = None


def case_id(scene: dict[str, Any], t_X: tuple[float, ...]) -> str:
    """A stable 16-hex-digit name for a case (SHA-256 of its canonical JSON)."""
    text = json.dumps({"scene": scene, "t_X": list(t_X)}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def combinations(spec: SweepSpec) -> list[dict[str, Any]]:
    """The axis values of each case, in order (last axis fastest for ``product``)."""
    names = list(spec.axes)
    columns = [spec.axes[n] for n in names]
    rows = itertools.product(*columns) if spec.combine == "product" else zip(*columns)
    return [dict(zip(names, row)) for row in rows]


def count(spec: SweepSpec) -> int:
    """How many combinations ``spec`` makes, from the axis lengths (nothing is expanded)."""
    lengths = [len(values) for values in spec.axes.values()]
    return min(lengths) if spec.combine == "zip" else math.prod(lengths)


def expand(spec: SweepSpec) -> list[Case]:
    """Every case of ``spec``; a combination listed twice is one case.

    The count is checked first (:data:`~bendoframe.studies.sweep.spec.MAX_CASES`), so a spec built
    in Python without validation cannot make a billion cases either.
    """
    if count(spec) > MAX_CASES:
        raise SweepError(f"axes: {count(spec):.3g} cases, more than {MAX_CASES}")
    base = spec.base_scene()
    cases: list[Case] = []
    seen: set[str] = set()
    t_X = tuple(spec.t_X)
    for values in combinations(spec):
        scene = copy.deepcopy(base)
        for key, value in values.items():
            set_dotted(scene, key, value)
        cid = case_id(scene, t_X)
        if cid in seen:
            continue
        seen.add(cid)
        cases.append(Case(len(cases), cid, scene, values, t_X, spec.max_wall_s))
    return cases
