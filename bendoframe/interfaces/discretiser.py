"""Discretisers: turn the moving-boundary problem (eqs. S12-S19) into a :class:`System`."""

from __future__ import annotations

from abc import abstractmethod
from typing import TYPE_CHECKING, ClassVar

from bendoframe.interfaces.capabilities import Capabilities
from bendoframe.interfaces.params import Plugin
from bendoframe.interfaces.scheme_settings import SchemeSettings

if TYPE_CHECKING:
    from bendoframe.interfaces.model import Model
    from bendoframe.interfaces.system import System


class Discretiser(Plugin):
    """Builds a :class:`~bendoframe.interfaces.system.System` for a model.

    A scheme declares two things besides :meth:`build`: :attr:`capabilities`, the physics its
    systems carry beyond the paper's model, and :attr:`settings`, its resolution parameter
    (a field of its ``Params``, so a scene gives it as ``numerics.discretiser.<name>``), the
    integrator and tolerances a scene gets by default, and the ladder a convergence study
    climbs. :meth:`check_settings` refuses, before any integration starts, settings the
    scheme cannot meet in double precision.
    """

    settings: ClassVar[SchemeSettings] = SchemeSettings()
    capabilities: ClassVar[Capabilities] = Capabilities()

    @abstractmethod
    def build(self, model: Model) -> System:
        """The system for ``model`` at this discretiser's parameters (its resolution among them)."""

    def check_settings(self, model: Model, rtol: float, atol: float) -> str | None:
        """Why the scheme cannot meet these tolerances at its parameters, or ``None``.

        The message becomes a scene error, so it names the field
        (``numerics.discretiser.cells``, ``numerics.rtol``, ``physics.bendability``, ...),
        the limit and the remedy. The default refuses only tolerances below what double
        precision resolves (:func:`tolerance_refusal`).
        """
        return tolerance_refusal(rtol, atol)

    @property
    def resolution(self) -> int | None:
        """The value of the resolution parameter (``None`` for a scheme without one)."""
        name = self.settings.resolution
        return None if name is None else getattr(self.params, name)

    @classmethod
    def resolution_range(cls) -> tuple[int, int] | None:
        """The smallest and largest resolution the ``Params`` field accepts (its ``ge`` and ``le``)."""
        name = cls.settings.resolution
        if name is None:
            return None
        bounds = {"ge": 1, "le": None}
        for rule in cls.Params.model_fields[name].metadata:
            for key in bounds:
                if hasattr(rule, key):
                    bounds[key] = getattr(rule, key)
        return bounds["ge"], bounds["le"]

    def at(self, resolution: int) -> Discretiser:
        """This discretiser with its resolution parameter set to ``resolution`` (validated
        by its ``Params``: pydantic's ValidationError outside the declared range)."""
        name = self.settings.resolution
        if name is None:
            raise ValueError(f"{self.name!r} has no resolution to set")
        return type(self)(self.Params.model_validate({**self.params.model_dump(), name: resolution}))


#: The tightest relative tolerance any scheme is asked for by default: 450 units of round-off. Below
#: it the error estimate of every step is noise and a BDF step size collapses.
MIN_RTOL = 1e-13


def tolerance_refusal(rtol: float, atol: float, min_rtol: float = MIN_RTOL,
                      min_atol: float | None = None) -> str | None:
    """The refusal of tolerances below ``min_rtol`` (and ``min_atol``, default
    ``min_rtol`` times the unit state), or ``None``."""
    if rtol < min_rtol:
        return (f"numerics.rtol = {rtol:g} is below what double precision resolves for this scheme "
                f"(rtol >= {min_rtol:.2g}); loosen numerics.rtol")
    floor = min_rtol * 1e-3 if min_atol is None else min_atol
    if atol < floor:
        return (f"numerics.atol = {atol:g} is below what double precision resolves for this scheme "
                f"(atol >= {floor:.2g}); loosen numerics.atol")
    return None
