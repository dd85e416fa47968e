"""A point-force train that changes: two drops that meet become one, a drop that reaches an end
of the channel leaves it (the spectral train's transitions, in the small-drop model).

**Merging.** Drops k and k + 1 meet where the dry gap between them closes, b_k = a_(k+1). The
merged drop's load acts at the front drop's front b_(k+1), where the small-drop model puts
every drop's load (:mod:`.train`); its undeformed volume is the two drops' summed, and its
rear is where that volume puts it, a_k at the meeting time to the event's accuracy. It keeps
the lower label. Only the rear drop's load moves (from b_k to b_(k+1), by the front drop's
length): the wall changes there by O(V_hat^2), the order the model neglects.

**Leaving.** A drop whose meniscus reaches x = 1 (or x = 0) leaves: its load goes, and the
others go on from where they are, each with its volume; when none is left the run ends.

A train reduced to one drop goes on in the single-drop system (:mod:`.system`), its label kept.
"""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces.events import Transition
from bendoframe.interfaces.model import DropAt, Model
from bendoframe.interfaces.status import Status

_GAUSS = np.polynomial.legendre.leggauss(8)  # volume quadrature on each drop: exact for h0 of degree 15
#: Newton iterations for the merged drop's rear from its volume: they start from the rear drop's
#: rear, within the event's accuracy (~1e-14) of the answer, so one reaches round-off
_NEWTON = 3


def point_force_system(model: Model, labels, y: np.ndarray, targets: np.ndarray):
    """The system for ``model``'s drops in the state ``y``: a train, or for one drop the
    single-drop system with its label."""
    from bendoframe_plugins.point_force.system import PointForceSystem
    from bendoframe_plugins.point_force.train import PointForceTrainSystem

    if len(model.drops) > 1:
        return PointForceTrainSystem(model, tuple(labels), y, targets)
    (drop,) = model.drops
    single = Model(bendability=model.bendability, volume=drop.volume, x_plus0=drop.x_plus0,
                   support=model.support, geometry=model.geometry, wetting=model.wetting, effects=model.effects)
    system = PointForceSystem(single)
    system._y0 = np.array(y, dtype=float)
    system.labels = tuple(labels)
    return system


def undeformed_volumes(geometry, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The integral of h0 over a_k < x < b_k for every drop (its volume to leading order)."""
    nodes, weights = _GAUSS
    x = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * nodes
    return 0.5 * (b - a) * (geometry.h0(x) @ weights)


def rear_for_volume(geometry, front: float, volume: float, start: float) -> float:
    """The rear meniscus x with the integral of h0 over x < s < ``front`` equal to ``volume``."""
    x = float(start)
    for _ in range(_NEWTON):
        held = float(undeformed_volumes(geometry, np.array([x]), np.array([front]))[0])
        x += (held - volume) / float(geometry.h0(np.array([x]))[0])
    return x


class PointForceMoves:
    """Mixed into :class:`~.train.PointForceTrainSystem`: its transitions."""

    def transitions(self) -> list[Transition]:
        """Every dry gap between neighbours closing, and the outermost menisci reaching an end."""
        moves = [Transition("merged", lambda t, y, k=k: float(np.real(y[2 * k + 2] - y[2 * k + 1])),
                            lambda t, y, k=k: self._merged(t, y, k)) for k in range(self.K - 1)]
        moves.append(Transition("left", lambda t, y: 1.0 - float(np.real(y[-1])),
                                lambda t, y: self._left(t, y, self.K - 1, 1), Status.REACHED_X1))
        moves.append(Transition("left", lambda t, y: float(np.real(y[0])),
                                lambda t, y: self._left(t, y, 0, 0), Status.REACHED_X0))
        return moves

    def _going_on(self, menisci: np.ndarray, targets: np.ndarray, labels):
        drops = [DropAt(float(b - a), float(b)) for a, b in menisci]
        model = Model(bendability=self.model.bendability, train=tuple(drops), support=self.model.support,
                      geometry=self.model.geometry, wetting=self.model.wetting, effects=self.model.effects)
        return point_force_system(model, labels, menisci.ravel(), targets)

    def _merged(self, t: float, y: np.ndarray, k: int):
        menisci = np.asarray(y, dtype=float).reshape(self.K, 2)
        volume = self.targets[k] + self.targets[k + 1]
        front = menisci[k + 1, 1]
        merged = [rear_for_volume(self.model.geometry, front, volume, menisci[k, 0]), front]
        rows = np.vstack([menisci[:k], [merged], menisci[k + 2 :]])
        targets = np.concatenate([self.targets[:k], [volume], self.targets[k + 2 :]])
        labels = self.labels[:k] + (self.labels[k],) + self.labels[k + 2 :]
        system = self._going_on(rows, targets, labels)
        return system, system.y0, {"drops": [self.labels[k], self.labels[k + 1]]}

    def _left(self, t: float, y: np.ndarray, k: int, end: int):
        record = {"drops": [self.labels[k]], "end": end}
        keep = [j for j in range(self.K) if j != k]
        if not keep:  # the last drop left: the run ends
            return None, None, record
        menisci = np.asarray(y, dtype=float).reshape(self.K, 2)[keep]
        system = self._going_on(menisci, self.targets[keep], [self.labels[j] for j in keep])
        return system, system.y0, record
