"""The settings a study runs: a discretiser (by name, with parameters) at one of its
resolutions, an integrator and a tolerance."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from bendoframe.scenes.scene_io import parse_value

DiscretiserSpec = str | Mapping[str, Any]


@dataclass(frozen=True)
class Setting:
    """One point of the study: a discretiser at a resolution, an integrator at a tolerance.

    ``resolution`` is the value of the scheme's resolution parameter, ``resolution_name``
    that parameter's name (``"degree"`` for spectral-pressure, ``"cells"`` for finite
    volume): the scene of the setting gives it as ``numerics.discretiser.<name>``.
    """

    discretiser: str  # label, e.g. "finite-volume" or "finite-volume[boundary_flux=paper]"
    method: str
    rtol: float
    atol: float
    resolution: int
    resolution_name: str
    discretiser_spec: dict[str, Any] = field(default_factory=dict, compare=False, hash=False)

    @property
    def series(self) -> tuple[str, str, float]:
        """The line this setting lies on in the work-precision diagram."""
        return (self.discretiser, self.method, self.rtol)

    @property
    def resolution_label(self) -> str:
        """The resolution in the scheme's own words, e.g. ``"cells=50"`` or ``"degree=8"``."""
        return f"{self.resolution_name}={self.resolution}"


def parse_discretiser(spec: DiscretiserSpec) -> dict[str, Any]:
    """A discretiser as ``{"name": ..., **params}``.

    Accepts a mapping, a name (``"finite-volume"``) or a name with parameters in the
    command line's form ``"finite-volume:boundary_flux=paper"`` (values are TOML).
    """
    if isinstance(spec, Mapping):
        if "name" not in spec:
            raise ValueError(f"a discretiser mapping needs a 'name', got {dict(spec)!r}")
        return dict(spec)
    name, *pairs = spec.strip().split(":")
    out: dict[str, Any] = {"name": name}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ValueError(f"discretiser {spec!r}: parameters are name:key=value[:key=value]")
        out[key] = parse_value(value)
    return out


def discretiser_label(spec: Mapping[str, Any]) -> str:
    """``name`` or ``name[key=value,...]``: how a series is named in tables and legends."""
    params = ",".join(f"{k}={v}" for k, v in spec.items() if k != "name")
    return f"{spec['name']}[{params}]" if params else str(spec["name"])
