"""The checks every plugin shares: base class, name, help text, strict parameters."""

from __future__ import annotations

import re
from collections.abc import Callable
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


def check_kind(kind: str, cls: type[Plugin]) -> None:
    """A subclass of the kind's base class, with a name of lower-case words and a docstring."""
    base = KINDS[kind][1]
    assert isinstance(cls, type) and issubclass(cls, base), f"expected a subclass of {base.__name__}"
    assert isinstance(cls.name, str) and _NAME.match(cls.name), (
        f"expected a name of lower-case words joined by '-'; {cls.__name__}.name = {cls.name!r}")
    assert (cls.__doc__ or "").strip(), "expected a one-line class docstring (its help)"


def check_documented(cls: type[Plugin]) -> None:
    """``Params`` is a :class:`PluginParams` with a description on every field."""
    assert issubclass(cls.Params, PluginParams), (
        f"expected Params to subclass PluginParams; it is {cls.Params.__name__}")
    for field, info in cls.Params.model_fields.items():
        assert info.description, f"expected Field(description=...) on parameter {field!r}"


def check_strict(cls: type[Plugin], params: dict[str, Any] | None = None) -> None:
    """The example (or given) parameters validate, and an unknown key is refused by name."""
    params = example_params(cls) if params is None else params
    cls.Params.model_validate(params)
    try:
        cls.Params.model_validate({**params, "no_such_parameter": 1.0})
    except ValidationError as exc:
        assert "no_such_parameter" in str(exc), f"expected the error to name the unknown key; got {exc}"
    else:
        raise AssertionError("expected an unknown parameter to be rejected (extra='forbid')")


def shared_checks(kind: str, cls: type[Plugin], params: dict[str, Any] | None
                  ) -> list[tuple[str, Callable[[], None]]]:
    """The named checks every plugin shares."""
    return [
        ("is_a_named_documented_plugin", lambda: check_kind(kind, cls)),
        ("documents_its_parameters", lambda: check_documented(cls)),
        ("rejects_unknown_parameters", lambda: check_strict(cls, params)),
    ]
