"""Contact angles measured against the reference angle that the bendability is defined with.

With nu = L^4 gamma cos(theta_ref) / (H0^2 B), a meniscus at angle theta has the pressure
-nu (cos theta / cos theta_ref) / h (eq. S17 generalised).
"""

from __future__ import annotations

import math


def cos_ratio(theta: float, theta_ref: float) -> float:
    """cos(theta) / cos(theta_ref), exactly 1 when the angles are equal (degrees)."""
    return (
        1.0
        if theta == theta_ref
        else math.cos(math.radians(theta)) / math.cos(math.radians(theta_ref))
    )


def check_reference(theta_ref: float, field: str = "theta_ref") -> None:
    """Reject a reference angle of 90 degrees, at which nu vanishes for every strip."""
    if abs(math.cos(math.radians(theta_ref))) < 1e-12:
        raise ValueError(
            f"{field} = 90 degrees gives nu = 0 whatever the strip: choose another reference"
        )
