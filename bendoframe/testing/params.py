"""The checks every plugin shares: base class, name, help text, strict parameters."""

from __future__ import annotations

import re
from typing import Any

from pydantic import ValidationError

from bendoframe.host.manager import KINDS
from bendoframe.interfaces import Plugin, PluginParams

_NAME = re.compile(r"^[a-z0-9]+(-[a-z0-9]+)*$")


def example_params(cls: type[Plugin]) -> dict[str, Any]:
    """Parameters that build ``cls``: each required field's first ``examples`` entry."""
    out = {}
    for field, info in cls.Params.model_fields.items():
        if info.is_required():
            if not info.examples:
                raise AssertionError(
                    f"{cls.name}: required parameter {field!r} has no example; give it "
                    "Field(examples=[...]) or pass params= to the check"
                )
            out[field] = info.examples[0]
    return out


def instance(cls: type[Plugin], params: dict[str, Any] | None = None) -> Plugin:
    """``cls`` built from ``params`` (default: :func:`example_params`)."""
    return cls(cls.Params.model_validate(example_params(cls) if params is None else params))


def check_params(kind: str, cls: type[Plugin], params: dict[str, Any] | None = None) -> None:
    """The parts every plugin shares: base class, name, help text, strict parameters."""
    base = KINDS[kind][1]
    assert isinstance(cls, type) and issubclass(cls, base), (
        f"a {kind} must subclass {base.__name__}"
    )
    assert isinstance(cls.name, str) and _NAME.match(cls.name), (
        f"{cls.__name__}.name = {cls.name!r}: a name is lower-case words joined by '-'"
    )
    assert (cls.__doc__ or "").strip(), (
        f"{cls.name}: the class needs a one-line docstring (its help)"
    )
    assert issubclass(cls.Params, PluginParams), f"{cls.name}: Params must subclass PluginParams"
    for field, info in cls.Params.model_fields.items():
        assert info.description, f"{cls.name}: parameter {field!r} needs Field(description=...)"
    params = example_params(cls) if params is None else params
    cls.Params.model_validate(params)
    try:
        cls.Params.model_validate({**params, "no_such_parameter": 1.0})
    except ValidationError as exc:
        assert "no_such_parameter" in str(exc), f"{cls.name}: the error must name the unknown key"
    else:
        raise AssertionError(f"{cls.name}: an unknown parameter must be rejected (extra='forbid')")
