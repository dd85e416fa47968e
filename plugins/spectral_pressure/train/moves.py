"""A train that changes: two drops that meet become one, a drop that reaches an end of the
channel leaves it, and the train at another degree.

**Merging.** Drops k and k + 1 meet where the dry gap between them closes, b_k = a_(k+1). The
wall is continuous there and so is the pressure: both menisci have the wetting law's pressure
at the same gap (eq. S17). The merged drop spans [a_k, b_(k+1)]; its pressure polynomial is the
two drops' pressures evaluated at its own Gauss-Lobatto points (each point in the drop it lies
in), its volume their sum, and the drop keeps the lower label. The run restarts from there
consistently: the pressure at the meeting point is that one Laplace value on both sides, and
the integrator's first step puts the merged drop's end pressures on the wetting law again
(an index-1 DAE from a state whose algebraic rows are nearly met).

**Leaving.** A drop whose meniscus reaches x = 1 (or x = 0) leaves the channel: its load goes,
the others keep their pressures and menisci, and each remaining drop's pressure is shifted by
its own constant so that it keeps its volume: the quasi-static strip re-balances at once. When
none is left the run ends.

**Another degree.** Each drop's polynomial is carried to the new degree as for one drop
(:mod:`..resolution`), and every drop keeps its volume.

A train reduced to one drop goes on in the single-drop scheme, its label kept.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np
from bendoframe_plugins.spectral_pressure.resolution import (
    ESTIMATED_FROM,
    PLATEAU,
    STEP_DOWN,
    CarriedState,
    DegreeRungs,
    carry_map,
)
from numpy.polynomial import chebyshev as C

from bendoframe.interfaces.events import Transition
from bendoframe.interfaces.model import DropAt, Model
from bendoframe.interfaces.resolution import SpatialError
from bendoframe.interfaces.status import Status

_DECAY_CAP = 0.9


def train_system(model: Model, degree: int, labels, y: np.ndarray, targets: np.ndarray):
    """The system for ``model``'s drops in the state ``y``: a train, or the single-drop scheme
    for one drop (with its label), every drop held at its target volume."""
    from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem
    from bendoframe_plugins.spectral_pressure.train.system import SpectralTrainSystem

    if len(model.drops) == 1:
        (drop,) = model.drops
        single = Model(bendability=model.bendability, volume=drop.volume, x_plus0=drop.x_plus0,
                       support=model.support, geometry=model.geometry, wetting=model.wetting, effects=model.effects)
        system = SpectralPressureSystem(single, degree, CarriedState(y, None, MappingProxyType({})))
        system.labels = tuple(labels)
        held = system.holding(0.0, y, float(targets[0]))[0]
    else:
        system = SpectralTrainSystem(model, degree, tuple(labels), y, targets)
        held = system.holding(0.0, y, float(np.sum(targets)))[0]
    system._y0 = held
    return system, held


def _with_drops(model: Model, drops: list[DropAt]) -> Model:
    return Model(bendability=model.bendability, train=tuple(drops), support=model.support,
                 geometry=model.geometry, wetting=model.wetting, effects=model.effects)


class TrainMoves(DegreeRungs):
    """Mixed into :class:`~.system.SpectralTrainSystem`: its transitions and its degree."""

    def transitions(self) -> list[Transition]:
        """Every dry gap between neighbours closing, and the outermost menisci reaching an end."""
        P, K = self.P, self.K
        moves = [Transition("merged", lambda t, y, k=k: float(np.real(y[P + 2 * k + 2] - y[P + 2 * k + 1])),
                            lambda t, y, k=k: self._merged(t, y, k)) for k in range(K - 1)]
        moves.append(Transition("left", lambda t, y: 1.0 - float(np.real(y[-1])),
                                lambda t, y: self._left(t, y, K - 1, 1), Status.REACHED_X1))
        moves.append(Transition("left", lambda t, y: float(np.real(y[P])),
                                lambda t, y: self._left(t, y, 0, 0), Status.REACHED_X0))
        return moves

    def _current(self, y: np.ndarray) -> list[DropAt]:
        menisci = self.drop_menisci(y)
        return [DropAt(float(target), float(b)) for target, (_, b) in zip(self.targets, menisci)]

    def _merged(self, t: float, y: np.ndarray, k: int):
        p, a, b = self.split(y)
        n = self.N + 1
        nodes = a[k] + (b[k + 1] - a[k]) * (1.0 - np.cos(np.pi * np.arange(n) / self.N)) / 2.0
        merged = np.empty(n)
        for j, lo, hi in ((k, a[k], b[k]), (k + 1, a[k + 1], b[k + 1])):
            inside = (nodes >= lo) & (nodes <= hi) if j == k else nodes > b[k]
            z = (nodes[inside] - lo) / (hi - lo)
            merged[inside] = C.chebval(2.0 * z - 1.0, self.cheb._coeffs @ p[j])
        pressures = [p[j] for j in range(self.K) if j not in (k, k + 1)]
        pressures.insert(k, merged)
        menisci = [(a[j], b[j]) for j in range(self.K) if j not in (k, k + 1)]
        menisci.insert(k, (a[k], b[k + 1]))
        targets = list(self.targets[:k]) + [self.targets[k] + self.targets[k + 1]] + list(self.targets[k + 2:])
        labels = self.labels[:k] + (self.labels[k],) + self.labels[k + 2:]
        drops = self._current(y)
        drops[k : k + 2] = [DropAt(targets[k], float(b[k + 1]))]
        state = np.concatenate([np.concatenate(pressures), np.ravel(menisci)])
        system, held = train_system(_with_drops(self.model, drops), self.N, labels, state, np.array(targets))
        return system, held, {"drops": [self.labels[k], self.labels[k + 1]]}

    def _left(self, t: float, y: np.ndarray, k: int, end: int):
        p, a, b = self.split(y)
        keep = [j for j in range(self.K) if j != k]
        if not keep:  # the last drop left: the run ends
            return None, None, {"drops": [self.labels[k]], "end": end}
        drops = [self._current(y)[j] for j in keep]
        state = np.concatenate([np.concatenate([p[j] for j in keep]), np.ravel([(a[j], b[j]) for j in keep])])
        system, held = train_system(_with_drops(self.model, drops), self.N, [self.labels[j] for j in keep],
                                    state, self.targets[keep])
        return system, held, {"drops": [self.labels[k]], "end": end}

    # -- the degree --------------------------------------------------------------------

    def spatial_error(self, t: float, y: np.ndarray) -> SpatialError | None:
        """The single-drop estimate (:mod:`..resolution`) for every drop; the train's is the
        largest."""
        N = self.N
        if N < ESTIMATED_FROM:  # no companion of degree 4 or more
            return None
        p, _, _ = self.split(y)
        a = np.abs(p @ self.cheb._coeffs.T)
        envelope = np.maximum.accumulate(a[:, ::-1], axis=1)[:, ::-1]
        if np.all(envelope[:, N] <= PLATEAU * envelope[:, 0]):
            return SpatialError(rates=0.0, gap=0.0, decay=PLATEAU ** (1.0 / N))
        q = float(min(_DECAY_CAP, np.max(envelope[:, N] / envelope[:, N - STEP_DOWN])))
        factor = q / (1.0 - q)
        lower = self._lower(N - STEP_DOWN)
        y_low = self._carried(y, lower.N)
        here, there = self.drop_speeds(t, y), lower.drop_speeds(t, y_low)
        speed = max(float(np.max(np.abs(here))), np.finfo(float).tiny)
        gap, gap_low = self.min_gap(y)[0], lower.min_gap(y_low)[0]
        return SpatialError(rates=factor * float(np.max(np.abs(here - there))) / speed,
                            gap=factor * abs(gap - gap_low) / abs(gap), decay=q ** (1.0 / STEP_DOWN))

    def at_resolution(self, t: float, y: np.ndarray, resolution: int):
        return train_system(self.model, resolution, self.labels, self._carried(y, resolution), self.targets)

    def _carried(self, y: np.ndarray, m: int) -> np.ndarray:
        p, _, _ = self.split(y)
        return np.concatenate([(p @ carry_map(self.N, m).T).ravel(), y[self.P :]])

    def _lower(self, m: int):
        from bendoframe_plugins.spectral_pressure.train.system import SpectralTrainSystem

        kept = getattr(self, "_companions", None)
        if kept is None:
            kept = self._companions = {}
        if m not in kept:
            kept[m] = SpectralTrainSystem(self.model, m, self.labels, np.zeros(self.K * (m + 3)), self.targets)
        return kept[m]
