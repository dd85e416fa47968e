"""Axis units for drawing a run: tau_c, L and H0, or seconds and millimetres in the lab."""

from __future__ import annotations

from dataclasses import dataclass

from bendoframe.results.result import Result
from bendoframe.results.result_view import laboratory_scales


@dataclass(frozen=True)
class Axes:
    """Factors from the model's units to the drawn ones, and their labels."""

    time: float
    length: float
    gap: float
    time_label: str
    length_label: str
    gap_label: str
    time_unit: str
    #: The unit of a speed, and of a deflection (the gap's unit, ``""`` in units of H0).
    speed_unit: str = r"$L/\tau_c$"
    gap_unit: str = ""
    #: True when drawn in seconds and millimetres.
    laboratory: bool = False

    def clock(self, t: float) -> str:
        """The clock of an animation frame."""
        return f"t = {t * self.time:.3g} {self.time_unit}"

    def end(self, end: int) -> str:
        """Where the end x = 0 or x = 1 (model units) lies: ``x = 0``, ``x = L`` (``x = L = 27 mm``)."""
        if end == 0:
            return "x = 0"
        return f"x = L = {self.length:.3g} mm" if self.laboratory else "x = L"


def axes_for(result: Result) -> Axes:
    """Seconds and millimetres for a laboratory run, else tau_c, L and H0."""
    lab = laboratory_scales(result)
    if lab is None:
        return Axes(1.0, 1.0, 1.0, r"$t/\tau_c$", r"$x/L$", r"$\pm h/H_0$", r"$\tau_c$")
    return Axes(lab.tau_s, lab.length_mm, lab.half_gap_mm, "t (s)", "x (mm)", r"$\pm h$ (mm)", "s",
                speed_unit="mm/s", gap_unit="mm", laboratory=True)
