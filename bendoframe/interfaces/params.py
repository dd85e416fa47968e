"""What every plugin is: a named abstract class with a pydantic model of its parameters."""

from abc import ABC

from pydantic import BaseModel, ConfigDict


class PluginParams(BaseModel):
    """Base class of every plugin's parameters (none by default).

    A plugin declares ``Params = MyParams`` with fields carrying ``Field(description=...)``;
    the scene validates them, and ``bendoframe plugins NAME`` shows their help.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)


class Plugin(ABC):
    """What every plugin class has: a registry ``name``, a one-line docstring and ``Params``.

    An abstract base: a plugin that leaves one of its kind's ``@abstractmethod``s
    unimplemented (a support without ``conditions()``) cannot be instantiated, so it fails
    when it is created, with the missing method named, not later inside a run.
    """

    name: str = ""
    Params: type[PluginParams] = PluginParams

    def __init__(self, params: PluginParams | None = None) -> None:
        self.params = params if params is not None else self.Params()

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.model_dump().items())
        return f"{type(self).__name__}({args})"
