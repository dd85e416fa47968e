"""Registries: the plugins of one kind, by name, with who provides each."""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Generic, TypeVar

from bendoframe.interfaces import Plugin

P = TypeVar("P", bound=Plugin)


@dataclass(frozen=True)
class Provider:
    """Where a plugin class comes from: its module and, if installed, the distribution."""

    module: str
    distribution: str | None
    version: str | None

    def __str__(self) -> str:
        if self.distribution is None:
            return f"{self.module} (not installed)"
        return f"{self.module} ({self.distribution} {self.version})"


@lru_cache(maxsize=1)
def _distributions() -> dict[str, list[str]]:
    """Top-level package -> distributions (scanning them all is slow: once per process)."""
    return importlib.metadata.packages_distributions()


def provider_of(cls: type) -> Provider:
    """The module that defines ``cls`` and the installed distribution holding it."""
    module = cls.__module__
    top = module.split(".")[0]
    dists = _distributions().get(top, [])
    if not dists:
        return Provider(module, None, None)
    return Provider(module, dists[0], importlib.metadata.version(dists[0]))


class DuplicatePluginError(ValueError):
    """Two providers registered the same name for the same kind."""


class UnknownPluginError(KeyError):
    """A scene names a plugin nobody registered."""

    def __str__(self) -> str:
        return str(self.args[0])


class Registry(Generic[P]):
    """Plugins of one kind (``support``, ``geometry``, ...) by name."""

    def __init__(self, kind: str, base: type[P]) -> None:
        self.kind = kind
        self.base = base
        self._classes: dict[str, type[P]] = {}
        self._providers: dict[str, Provider] = {}

    def add(self, cls: type[P]) -> type[P]:
        """Register ``cls`` under ``cls.name``; usable as a class decorator."""
        if not (isinstance(cls, type) and issubclass(cls, self.base)):
            raise TypeError(f"a {self.kind} must subclass {self.base.__name__}, got {cls!r}")
        if not cls.name:
            raise ValueError(f"{cls.__name__} has no name")
        provider = provider_of(cls)
        if cls.name in self._classes and self._classes[cls.name] is not cls:
            raise DuplicatePluginError(
                f"{self.kind} {cls.name!r} is registered twice: by {self._providers[cls.name]} "
                f"and by {provider}"
            )
        self._classes[cls.name] = cls
        self._providers[cls.name] = provider
        return cls

    def names(self) -> list[str]:
        """The registered names, sorted."""
        return sorted(self._classes)

    def get(self, name: str) -> type[P]:
        """The class registered as ``name``."""
        try:
            return self._classes[name]
        except KeyError:
            raise UnknownPluginError(
                f"unknown {self.kind} {name!r}; registered: {', '.join(self.names()) or 'none'}"
            ) from None

    def provider(self, name: str) -> Provider:
        """Who registered ``name``."""
        self.get(name)
        return self._providers[name]

    def create(self, name: str, params: dict[str, Any] | None = None) -> P:
        """An instance of ``name`` with validated ``params`` (raises pydantic's ValidationError)."""
        cls = self.get(name)
        return cls(cls.Params.model_validate(params or {}))

    def __contains__(self, name: object) -> bool:
        return name in self._classes

    def __iter__(self):
        return iter(self.names())

