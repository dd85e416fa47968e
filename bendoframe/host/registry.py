"""Registries: the plugins of one kind, by name, with who provides each."""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from functools import cache, lru_cache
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


#: The entry-point group through which installed packages register plugins.
ENTRY_POINT_GROUP = "bendoframe"


@cache
def _distribution_of(top: str) -> tuple[str, str] | None:
    """The installed distribution holding the top-level package ``top`` and its version,
    or ``None``.

    Asked first of the distributions that declare bendoframe entry points (their
    ``entry_points.txt`` name the modules), then of one named like the package; only a
    package neither knows (a ``-p`` module) costs the scan of every distribution's file
    list, ~0.5 s, as long as the rest of a short run."""
    name = None
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        if ep.module.split(".")[0] == top and ep.dist is not None:
            name = ep.dist.name
            break
    else:
        try:
            name = importlib.metadata.distribution(top).name
        except importlib.metadata.PackageNotFoundError:
            name = _all_distributions().get(top, [None])[0]
    return None if name is None else (name, importlib.metadata.version(name))


@lru_cache(maxsize=1)
def _all_distributions() -> dict[str, list[str]]:
    """Top-level package -> distributions, from every distribution's files."""
    return importlib.metadata.packages_distributions()


def provider_of(cls: type) -> Provider:
    """The module that defines ``cls`` and the installed distribution holding it."""
    module = cls.__module__
    found = _distribution_of(module.split(".")[0])
    return Provider(module, None, None) if found is None else Provider(module, *found)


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

