"""The finite-volume scheme's round-off floor, predicted before a run (docs/stability.md).

The meniscus speeds (eq. S30) and the fluxes (eq. S28) hold the fifth z-difference of
U = l h over cells of width l / n, so one unit in the last place of U moves dx_+/dt at
nu = 5 by

    noise ~ 6e-17 (n / l)^5,

(measured within a factor 1.5 from 8 to 1600 cells and V_hat = 0.3 to 0.005, docs/stability.md
"Limit 1") while the drop moves at about 5 V_hat x_+(0)^2 / 6. Their ratio is the relative
round-off of the motion. Once it passes one the computed speed is noise: 400 cells at
V_hat = 0.3 (ratio 2) reach the end off by -8e-5 in t_0.7, more than 140 cells are, in four
times the steps of 280 (ratio 0.35, within 9e-6); at 1600 cells the steps collapse. On
coarse grids the law is conservative: V_hat = 0.01 at 8 cells (ratio 5) and 0.03 at 30
(5.4) reach the end within 1.4e-4 and 6.5e-5 of spectral-pressure, and are refused. The
law is applied at the nu it was measured at: scaled naively with nu (noise ~ 1/|nu|, speed
~ |nu|) it would refuse near-rigid walls (|nu| = 1e-4 at 8 cells), which run cleanly, the
fast modes damping the noise faster there. The paper's settings pass (100 cells: ratio
2e-3 at V_hat = 0.3, 1e-4 at 0.5, 2e-2 at 0.2).
"""

from __future__ import annotations

NOISE_PER_ULP = 6e-17  # the constant of the measured law above
MEASURED_AT_NU = 5.0
MAX_RATIO = 1.0  # noise / speed beyond which no tolerance resolves the motion
#: |nu| beyond which a non-wetting drop shortens, as it is pushed out, until the law above
#: is exceeded along the way (nu = -1000 at 50 cells gives up after 400 steps at
#: x_+ = 0.85; nu = -100 reaches the end in 133 steps).
MAX_BENDABILITY = 100.0


def roundoff_ratio(cells: int, volume: float, x_plus0: float) -> float:
    """Predicted round-off in dx_+/dt relative to the drop's speed at t = 0."""
    noise = NOISE_PER_ULP * (cells / volume) ** 5
    speed = MEASURED_AT_NU * volume * x_plus0**2 / 6.0
    return noise / speed


def finest_cells(volume: float, x_plus0: float) -> int:
    """The most cells whose predicted ratio is at most :data:`MAX_RATIO`."""
    speed = MEASURED_AT_NU * volume * x_plus0**2 / 6.0
    return int((MAX_RATIO * speed / NOISE_PER_ULP) ** 0.2 * volume)


def shortest_drop(cells: int, x_plus0: float) -> float:
    """The smallest V_hat whose predicted ratio at ``cells`` is at most :data:`MAX_RATIO`:
    the ratio falls like V_hat^-6, so V_hat = (noise constant * 6 n^5 / (nu_m MAX_RATIO x_+^2))^(1/6)."""
    return (NOISE_PER_ULP * 6.0 * cells**5 / (MEASURED_AT_NU * MAX_RATIO * x_plus0**2)) ** (1.0 / 6.0)


def refusal(cells: int, volume: float, bendability: float, x_plus0: float) -> str | None:
    """Why the finite-volume scheme cannot run these settings in double precision, or ``None``."""
    if abs(bendability) > MAX_BENDABILITY:
        return (f"physics.bendability = {bendability:g}: the finite-volume scheme resolves "
                f"|nu| <= {MAX_BENDABILITY:g} in double precision; use spectral-pressure")
    ratio = roundoff_ratio(cells, volume, x_plus0)
    if ratio > MAX_RATIO:
        most = finest_cells(volume, x_plus0)
        fix = (f"use at most {most} cells or spectral-pressure" if most >= 8
               else "use spectral-pressure (or point-force for a drop this short)")
        return (f"numerics.discretiser.cells = {cells}: at drop.volume = {volume:g} the finite-volume round-off "
                f"in the meniscus speed would be {ratio:.2g} times the speed "
                f"(limit {MAX_RATIO:g}, it grows like (cells / V_hat)^5; the smallest drop.volume {cells} cells "
                f"resolve here is {shortest_drop(cells, x_plus0):.3g}); {fix}")
    return None
