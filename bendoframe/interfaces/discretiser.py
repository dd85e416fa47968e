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

    def smallest_volume(self, x_plus0: float, rtol: float, atol: float) -> tuple[float, str]:
        """The shortest drop (V_hat, its length) the scheme resolves at these tolerances, and why.

        The default is the integrator's: every scheme carries the menisci x_-, x_+ among its
        unknowns, and each step keeps their error within atol + rtol |x| <= atol + rtol on
        0 <= x <= 1. A drop :data:`POSITION_MARGIN` times longer keeps its length, and the
        pressure difference that drives it, within the tolerance asked; a shorter one is
        refused when the scene is validated. A scheme with a limit of its own (round-off
        growing with the resolution) returns the larger of the two.
        """
        why = (f"{POSITION_MARGIN:g} x (numerics.atol + numerics.rtol): a shorter drop is within the error the "
               "tolerances allow a meniscus position; tighten them, or use a longer drop")
        return POSITION_MARGIN * (atol + rtol), why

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


#: How many times the error a step allows in a meniscus position (atol + rtol) a drop's length must be.
#: Measured on the reference channel (nu = 5; spectral-pressure at rtol 1e-5, atol 1e-8, so
#: atol + rtol = 1.0e-5) against rtol 1e-8, x_+ after t = 200 (tests/benchmarks/smallest_drop.py):
#: V_hat = 3e-4 (30 times) agrees to 3e-7 from x_+(0) = 0.7 and 1e-8 from 0.2, below rtol; 1e-4
#: (10 times) to 2e-5, 3e-5 (3 times) to 5e-4; V_hat = 1e-7 ends "at rest" at t = 4e-16
#: (docs/scenes.md, "Limits a scene is held to").
POSITION_MARGIN = 30.0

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
