"""The finite-volume scheme's round-off floor, predicted before a run (docs/stability.md).

The meniscus speeds (eq. S30) and the fluxes (eq. S28) hold the fifth z-difference of
U = l h over cells of width l / n, so one unit in the last place of U moves dx_+/dt by

    noise ~ 6e-17 (n / l)^5 (5 / |nu|),

(measured within a factor 1.5 from 8 to 1600 cells and V_hat = 0.3 to 0.005, docs/stability.md
"Limit 1") while the drop moves at about |nu| V_hat x_+(0)^2 / 6. Their ratio is the
relative round-off of the motion. Once it passes one the computed speed is noise: the
Newton iterations stall, the steps collapse and the run grinds on or drifts in volume
(400 cells at V_hat = 0.3, ratio 2; V_hat = 0.01 at 8 cells, ratio 5; both measured to
fail). The paper's own settings stay below it (nu = -1, V_hat = 0.2, 100 cells: 0.6).
"""

from __future__ import annotations

NOISE_PER_ULP = 6e-17  # the constant of the measured law above
MAX_RATIO = 1.0  # noise / speed beyond which no tolerance resolves the motion
#: |nu| beyond which a non-wetting drop shortens, as it is pushed out, until the law above
#: is exceeded along the way (nu = -1000 at 50 cells gives up after 400 steps at
#: x_+ = 0.85; nu = -100 reaches the end in 133 steps).
MAX_BENDABILITY = 100.0


def roundoff_ratio(cells: int, volume: float, bendability: float, x_plus0: float) -> float:
    """Predicted round-off in dx_+/dt relative to the drop's speed at t = 0."""
    noise = NOISE_PER_ULP * (cells / volume) ** 5 * 5.0 / abs(bendability)
    speed = abs(bendability) * volume * x_plus0**2 / 6.0
    return noise / speed


def finest_cells(volume: float, bendability: float, x_plus0: float) -> int:
    """The most cells whose predicted ratio is at most :data:`MAX_RATIO`."""
    speed = abs(bendability) * volume * x_plus0**2 / 6.0
    return int((MAX_RATIO * speed * abs(bendability) / (5.0 * NOISE_PER_ULP)) ** 0.2 * volume)


def refusal(cells: int, volume: float, bendability: float, x_plus0: float) -> str | None:
    """Why the finite-volume scheme cannot run these settings in double precision, or ``None``."""
    if abs(bendability) > MAX_BENDABILITY:
        return (f"physics.bendability = {bendability:g}: the finite-volume scheme resolves "
                f"|nu| <= {MAX_BENDABILITY:g} in double precision; use spectral-pressure")
    if bendability == 0.0:
        return None  # rigid walls: nothing moves, nothing to resolve
    ratio = roundoff_ratio(cells, volume, bendability, x_plus0)
    if ratio > MAX_RATIO:
        most = finest_cells(volume, bendability, x_plus0)
        fix = (f"use at most {most} cells or spectral-pressure" if most >= 8
               else "use spectral-pressure (or point-force for a drop this short)")
        return (f"numerics.cells = {cells}: at drop.volume = {volume:g} and nu = {bendability:g} the "
                f"finite-volume round-off in the meniscus speed would be {ratio:.2g} times the speed "
                f"(limit {MAX_RATIO:g}, it grows like (cells / V_hat)^5); {fix}")
    return None
