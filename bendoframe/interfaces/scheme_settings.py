"""What a scheme declares besides its physics: its resolution parameter, the settings a scene
gets when ``[numerics]`` leaves them out, and the ladder a convergence study climbs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal


@dataclass(frozen=True)
class Ladder:
    """The resolutions a convergence study runs, coarse to fine, at the tolerances in
    ``rtols`` (the tightest first: the reference's), and the subset ``--quick`` runs.

    ``convergence`` says how the error falls with the resolution n: ``"algebraic"`` (error
    ~ n^-p, the observed order p is reported) or ``"geometric"`` (error ~ 10^(-r n), the rate
    r in digits per unit of n is reported); ``order`` is the formal p of an algebraic scheme
    (a run's Richardson estimate uses it).
    """

    resolutions: tuple[int, ...]
    rtols: tuple[float, ...]
    quick: tuple[int, ...]
    convergence: Literal["algebraic", "geometric"] = "algebraic"
    order: float | None = None

    def __post_init__(self) -> None:
        if not self.resolutions or not set(self.quick) <= set(self.resolutions):
            raise ValueError("a ladder's quick resolutions are some of its resolutions")


@dataclass(frozen=True)
class SchemeSettings:
    """A discretiser's declared settings.

    Parameters
    ----------
    resolution
        The name of the scheme's resolution parameter, a field of its ``Params`` (``"degree"``
        for spectral-pressure, ``"cells"`` for finite volume), or ``None`` for a scheme that
        has none (point force): a scene gives it as ``numerics.discretiser.<name>``.
    method, rtol, atol
        ``numerics.method``, ``rtol`` and ``atol`` when a scene leaves them out: the
        integrator the tolerances are chosen for, and the tolerances.
    ladder
        What a convergence study refines (``None``: the scheme has nothing to refine).
    accuracy
        For a scheme whose resolution may be left to the run (its parameter ``None``; its
        systems are :class:`~bendoframe.interfaces.resolution.Resolvable`), the relative
        accuracy a scene gets when ``numerics.accuracy`` is left out; ``None``: the
        resolution is always the scene's.
    """

    resolution: str | None = None
    method: str = "BDF"
    rtol: float = 1e-6
    atol: float = 1e-9
    ladder: Ladder | None = field(default=None)
    accuracy: float | None = None

    def __post_init__(self) -> None:
        if (self.resolution is None) != (self.ladder is None):
            raise ValueError("a scheme with a resolution declares the ladder that refines it, and only then")
        if self.accuracy is not None and (self.resolution is None or not 0.0 < self.accuracy < 1.0):
            raise ValueError("a default accuracy, in (0, 1), belongs to a scheme whose resolution the run may choose")
