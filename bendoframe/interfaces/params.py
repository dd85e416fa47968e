"""Parameters of a plugin: a pydantic model that rejects unknown keys."""

from pydantic import BaseModel, ConfigDict


class PluginParams(BaseModel):
    """Base class of every plugin's parameters (none by default).

    A plugin declares ``Params = MyParams`` with fields carrying ``Field(description=...)``;
    the scene validates them, and ``bendoframe plugins NAME`` shows their help.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)


class Plugin:
    """What every plugin class has: a registry ``name``, a one-line docstring and ``Params``."""

    name: str = ""
    Params: type[PluginParams] = PluginParams

    def __init__(self, params: PluginParams | None = None) -> None:
        self.params = params if params is not None else self.Params()

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.model_dump().items())
        return f"{type(self).__name__}({args})"
