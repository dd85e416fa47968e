"""What every plugin is: a named abstract class with a strict pydantic model of its parameters."""

from abc import ABC

from pydantic import BaseModel, ConfigDict


class PluginConfigError(ValueError):
    """A plugin refuses the configuration a scene gives it (naming the scene field).

    Raise this, not a bare ``ValueError``, from :meth:`Effect.check`, from a discretiser's
    ``build`` or from a system's set-up when the *scene* asks for something the plugin cannot
    do: the command line reports it as invalid input (exit 2, one line). Any other exception
    is a bug and is reported as one, with its traceback and the plugin's name.
    """


class PluginReturnError(TypeError):
    """A plugin returned something that is not what its method promises (a string where a
    pressure is due): a bug in that plugin, blamed on it (``plugin_module``) although the
    check that found it runs in the code that called it."""

    def __init__(self, plugin: object, message: str):
        super().__init__(message)
        self.plugin_module = type(plugin).__module__


class PluginParams(BaseModel):
    """Base class of every plugin's parameters (none by default).

    A plugin declares ``Params = MyParams`` with fields carrying ``Field(description=...)``;
    the scene validates them, and ``bendoframe plugins NAME`` shows their help. Validation
    is as strict as the core's: a TOML string ``"0.1"`` or ``true`` is not a number, and
    numbers must be finite (``inf`` and ``nan`` are refused).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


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
