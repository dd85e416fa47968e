"""The ``[numerics]`` table of a scene: the spatial scheme and how it is integrated."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from bendoframe.scenes.plugin_spec import PluginSpec, StrictModel, named, resolved


class Numerics(StrictModel):
    """How the model is discretised and integrated.

    The scheme's resolution is its own parameter, named for what it is
    (``numerics.discretiser.degree`` for spectral-pressure, ``.cells`` for finite volume).
    ``method``, ``rtol`` and ``atol`` left out are the discretiser's declared defaults
    (:attr:`~bendoframe.interfaces.Discretiser.settings`): for the default ``spectral-pressure``
    the integrator and tolerances that give the reference scene six significant digits of
    t_0.7 (docs/performance.md).
    """

    discretiser: PluginSpec = Field(default="spectral-pressure", description="spatial scheme, with its resolution")
    method: Literal["BDF", "Radau"] | None = Field(
        default=None, description="stiff integrator; default: the discretiser's",
    )
    rtol: float | None = Field(default=None, gt=0.0, lt=1.0, description="relative tolerance; default: the discretiser's")
    atol: float | None = Field(default=None, gt=0.0, lt=1.0, description="absolute tolerance; default: the discretiser's")
    accuracy: float | None = Field(
        default=None, gt=0.0, lt=1.0,
        description="relative accuracy of the rates (and so of t_X) when the run chooses the scheme's "
        "resolution by error control (its resolution left out); left out: the discretiser's",
    )
    richardson: bool = Field(
        default=False,
        description="also run at half the resolution and report the Richardson estimate of the errors "
        "(a scheme of algebraic convergence, such as finite-volume, whose error is set by its cells)",
    )
    error_estimate: bool = Field(
        default=True,
        description="at a fixed resolution, estimate the scheme's own spatial error after every step and "
        "record it (the path's rate_error and gap_error, the summary's estimate); false skips it "
        "(about a fifth of such a run's cost) and changes nothing else. A run that chooses its "
        "resolution always estimates",
    )
    max_steps: int = Field(
        default=100_000, ge=1, le=10**9,
        description="give up, with status failed, after this many accepted steps",
    )
    max_volume_drift: float = Field(
        default=1e-6, gt=0.0, le=1.0,
        description="end with status failed when a scheme that conserves volume exactly drifts by "
        "more than this (relative): its linear solves have lost accuracy",
    )

    @model_validator(mode="before")
    @classmethod
    def _no_cells(cls, data: Any) -> Any:
        """``numerics.cells`` named the resolution of every scheme; it is the scheme's own now."""
        if isinstance(data, dict) and "cells" in data:
            raise ValueError("numerics.cells: the resolution is the discretiser's own parameter now: "
                             "numerics.discretiser.degree for spectral-pressure, numerics.discretiser.cells for "
                             "finite-volume (e.g. [numerics.discretiser] name = \"spectral-pressure\", "
                             "degree = 16, or --set numerics.discretiser.degree=16)")
        return data

    @field_validator("discretiser", mode="before")
    @classmethod
    def _default_discretiser(cls, v: Any) -> Any:
        return named(v, "spectral-pressure")

    @field_validator("discretiser")
    @classmethod
    def _discretiser(cls, v: PluginSpec, info: ValidationInfo) -> PluginSpec:
        return resolved(v, "discretiser", info)

    @model_validator(mode="after")
    def _defaults(self) -> Numerics:
        """Fill the settings left out from the discretiser's declared defaults; an accuracy
        belongs to a resolution the run chooses."""
        scheme = self.discretiser.plugin_class
        declared = scheme.settings
        if self.method is None:
            self.method = declared.method
        if self.rtol is None:
            self.rtol = declared.rtol
        if self.atol is None:
            self.atol = declared.atol
        chosen = declared.accuracy is not None and self.discretiser.create().resolution is None
        if self.accuracy is not None and not chosen:
            why = (f"numerics.discretiser.{declared.resolution} fixes the resolution: give one or the other"
                   if declared.accuracy is not None else f"{self.discretiser.name!r} does not choose its resolution")
            raise ValueError(f"numerics.accuracy applies to a resolution the run chooses by error control; {why}")
        if not self.error_estimate and chosen:
            raise ValueError(f"numerics.error_estimate = false needs a fixed resolution "
                             f"(numerics.discretiser.{declared.resolution}): a run that chooses its "
                             "resolution chooses it from the estimate")
        ladder = declared.ladder
        if self.richardson and (ladder is None or ladder.order is None or chosen):
            raise ValueError(f"numerics.richardson needs a fixed resolution of a scheme of known algebraic "
                             f"order; {self.discretiser.name!r} " + ("estimates its own error" if chosen
                                                                    else "has none"))
        return self
