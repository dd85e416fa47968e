"""The spectral-pressure scheme at another degree: its error estimate and the state carried over.

**The estimate.** The scheme's error falls geometrically with the degree N, and near touching
(a front whose gap closes, where the pressure -nu/h_+ grows like 1/gap) slowly. In a state y of
degree N the pressure's Chebyshev coefficients a_k say how resolved it is: once they reach
the round-off plateau (chebfun's standardChop criterion, relative to the largest) the state is
resolved to round-off. Otherwise the rates and the narrowest gap are compared with those of the
same state carried to degree M = N - 4 (the pressure interpolated at the M + 1 Gauss-Lobatto
points, the menisci kept): the difference is the error at degree M, and the error at N is it
times q / (1 - q), with q = |a|_N / |a|_(N-4) the decay of the coefficients' envelope over those
four degrees (geometric convergence). The rates are compared against the drop's speed (the
larger meniscus speed), the gap against itself.

**The state carried over.** To degree M the pressure is the degree-N polynomial evaluated at
the M-degree nodes (exact when M > N; the interpolant when M < N, which keeps the end
pressures, the wetting law's); the menisci stay where they are; the volume is put back
exactly by a uniform pressure shift (eq. S21; affine in the shift unless a line force's shear
jumps enter, where a secant on it converges); the meniscus modes carry over.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.polynomial import chebyshev as C

from bendoframe.interfaces import MeniscusMode, Side
from bendoframe.interfaces.resolution import Resolvable, SpatialError

#: Degrees the comparison steps down by, and the rungs a run chooses from: multiples of it, so
#: that a run meets few degrees and builds each one's maps once.
STEP_DOWN = 4
#: The lowest and highest degree the run may choose. A step costs nearly the same up to degree
#: 20 (its Python overhead outweighs the algebra), so a run goes no lower than the degree it
#: starts at; 192 resolves a gap closing to 1e-3 to 1e-5 of itself and t_0.7 to 1e-6 there,
#: where 128 left it 4e-5 off (the accuracy map, docs/accuracy.md). A fixed degree may go to 256.
DEGREES = (12, 192)
#: The lowest degree whose error is estimated: its companion N - 4 must have degree 4 or more.
ESTIMATED_FROM = 8
#: Coefficients below this fraction of the largest are round-off (standardChop's plateau).
PLATEAU = 1e3 * np.finfo(float).eps
DECAY_CAP = 0.9  # q beyond this is no longer geometric convergence: the factor is capped at 9
_SECANT_STEPS = 4
_PROBE = 1e-3  # the pressure shift the secant's slope is measured over (the volume is nearly affine in it)


@dataclass(frozen=True)
class CarriedState:
    """A state carried to a new degree, with the meniscus modes it holds."""

    y: np.ndarray
    modes: dict[Side, MeniscusMode] | None
    initial_modes: MappingProxyType


@functools.lru_cache(maxsize=256)
def carry_map(n: int, m: int) -> np.ndarray:
    """(m + 1, n + 1): nodal values of degree n -> the polynomial's values at the degree-m nodes."""
    from bendoframe_plugins.spectral_pressure.chebyshev import maps_of_degree

    nodes = -np.cos(np.pi * np.arange(m + 1) / m)
    out = C.chebvander(nodes, n) @ maps_of_degree(n)._coeffs
    out.flags.writeable = False
    return out


class DegreeRungs(Resolvable):
    """The degrees a run chooses from: multiples of STEP_DOWN within DEGREES."""

    resolution_range = DEGREES

    def coarsest_above(self, n: float) -> int:
        return int(min(DEGREES[1], max(DEGREES[0], STEP_DOWN * -(-n // STEP_DOWN))))

    def finest_below(self, n: float) -> int:
        return int(min(DEGREES[1], max(DEGREES[0], STEP_DOWN * (n // STEP_DOWN))))


class ChangesDegree(DegreeRungs):
    """Mixed into :class:`~bendoframe_plugins.spectral_pressure.system.SpectralPressureSystem`:
    the degree as a resolution the run may change (:class:`~bendoframe.interfaces.resolution.Resolvable`)."""

    def spatial_error(self, t: float, y: np.ndarray) -> SpatialError | None:
        N = self.N
        if N < ESTIMATED_FROM:  # no companion of degree 4 or more to compare with
            return None
        a = np.abs(self.cheb._coeffs @ y[: N + 1])
        envelope = np.maximum.accumulate(a[::-1])[::-1]  # the largest coefficient from k on
        if envelope[N] <= PLATEAU * envelope[0]:
            return SpatialError(rates=0.0, gap=0.0, decay=PLATEAU ** (1.0 / N))
        q = min(DECAY_CAP, envelope[N] / envelope[N - STEP_DOWN])
        factor = q / (1.0 - q)
        lower = self._companion(N - STEP_DOWN)
        y_low = self._carried(y, lower.N)
        here, there = np.array(self.meniscus_speeds(t, y)), np.array(lower.meniscus_speeds(t, y_low))
        speed = max(float(np.max(np.abs(here))), np.finfo(float).tiny)
        gap, gap_low = self.min_gap(y)[0], lower.min_gap(y_low)[0]
        return SpatialError(rates=factor * float(np.max(np.abs(here - there))) / speed,
                            gap=factor * abs(gap - gap_low) / abs(gap), decay=q ** (1.0 / STEP_DOWN))

    def at_resolution(self, t: float, y: np.ndarray, resolution: int):
        from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem

        carried = self._carried(y, resolution)
        modes = None if self.modes is None else dict(self.modes)
        state = CarriedState(carried, modes, MappingProxyType(dict(self.initial_modes)))
        system = SpectralPressureSystem(self.model, resolution, state)
        held = _hold_volume(system, t, carried, self.volume(y))
        system._y0 = held
        return system, held

    def _carried(self, y: np.ndarray, m: int) -> np.ndarray:
        """``y`` at degree ``m``: the pressure polynomial at its nodes, the menisci as they are."""
        return np.concatenate([carry_map(self.N, m) @ y[: self.N + 1], y[self.N + 1 :]])

    def _companion(self, m: int):
        """This model at degree ``m`` (built once), for the comparison; it shares the modes."""
        from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem

        kept = getattr(self, "_companions", None)
        if kept is None:
            kept = self._companions = {}
        if m not in kept:
            state = CarriedState(np.zeros(m + 3), self.modes, MappingProxyType({}))
            kept[m] = SpectralPressureSystem(self.model, m, state)
        kept[m].modes = self.modes  # the same dict: the companion sees every mode change
        return kept[m]


def _hold_volume(system, t: float, y: np.ndarray, volume: float) -> np.ndarray:
    """``y`` with its pressures shifted by one constant so that the drop holds ``volume``
    (exact in one step where the shift is affine, by secant steps where a shear jump enters)."""
    held = system.holding(t, y, volume)
    if held is not None:
        return held[0]
    N = system.N
    y = y.copy()
    defect = system.volume(y) - volume
    for _ in range(_SECANT_STEPS):
        if defect == 0.0:
            break
        probe = y.copy()
        probe[: N + 1] += _PROBE
        slope = (system.volume(probe) - volume - defect) / _PROBE
        y[: N + 1] -= defect / slope
        defect = system.volume(y) - volume
    return y
