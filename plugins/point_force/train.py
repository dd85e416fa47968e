"""A train of small drops: K point loads on one strip (the small-drop model for several drops).

Each drop is short, so, as for one drop (:mod:`.system`), the flux is nearly uniform across
it and its front moves with the wall slope there (eq. S33),

    dx_i/dt = -sign(nu) h_x(x_i) / 3,

but the slope is now the whole strip's: the rigid taper h0' and the deflection under every
drop's load. The loads superpose (the beam is linear): with G(x; s) the strip's deflection
under a unit load at s,

    h - h0 = sum_j F_j G(x; x_j),     F_j = -nu l_j / h0(x_j),

in the parallel channel h - 1 = -nu sum_j V_j G(x; x_j), so that
dx_i/dt = (|nu| / 3) sum_j V_j G_x(x_i; x_j) (docs/trains-model.md derives it from the
supplement's eqs. S31-S41). The deflection comes from the support's own conditions through
every load at once (:func:`.beam.point_loads`), so every support the core knows is covered.

Each load acts at its drop's front x_+, as for one drop: the supplement's point-force problem
(eqs. S38-S41) puts it there and follows that meniscus (eq. S33), and the single-drop results
(eq. S45, t_X = 6 (1 - X) / (|nu| V_hat X) for x_+ to go from X to 1) are stated for it. Any
point of the drop is as good to leading order: moving the load by the drop's length changes
the slopes by O(V_hat), the order the small-drop model neglects anyway. Each rear meniscus
follows its front so that the drop keeps its undeformed volume, the integral of h0 over
x_- < x < x_+: dx_-/dt = dx_+/dt h0(x_+) / h0(x_-).

The train changes where the spectral train does (:mod:`.train_moves`): two drops whose
intervals meet become one at the front drop's place, a drop whose meniscus reaches an end
leaves, and a train reduced to one drop goes on in the single-drop system, its label kept.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from bendoframe_plugins.point_force.beam import deflections, point_loads
from bendoframe_plugins.point_force.train_moves import PointForceMoves, undeformed_volumes

from bendoframe.interfaces import OdeSystem
from bendoframe.interfaces.model import Model

_GAP_SAMPLES = 513  # points on 0 <= x <= 1 when searching for the narrowest gap


class PointForceTrainSystem(PointForceMoves, OdeSystem):
    """State ``y = (a_1, b_1, ..., a_K, b_K)``, the menisci in order along the strip; ``rhs``
    is holomorphic in ``y`` (complex-step Jacobian). ``labels`` name the drops by their place in
    the scene's list, ``targets`` are their undeformed volumes."""

    complex_step = True

    def __init__(self, model: Model, labels: tuple[int, ...] | None = None, y0: np.ndarray | None = None,
                 targets: np.ndarray | None = None) -> None:
        self.model = model
        self.K = K = len(model.drops)
        self.labels = tuple(range(K)) if labels is None else tuple(labels)
        self.sign = float(np.sign(model.bendability))
        self._y0 = (np.ravel([(d.x_minus0, d.x_plus0) for d in model.drops]).astype(float)
                    if y0 is None else np.asarray(y0, dtype=float))
        self.targets = (undeformed_volumes(model.geometry, self._y0[0::2], self._y0[1::2])
                        if targets is None else np.asarray(targets, dtype=float))
        self.menisci_index = (0, 2 * K - 1)
        self.jac_sparsity = sp.csr_matrix(np.ones((2 * K, 2 * K)))

    @property
    def y0(self) -> np.ndarray:
        """The menisci where the scene (or the train before a change) puts them."""
        return self._y0

    def loads(self, y: np.ndarray) -> np.ndarray:
        """The point forces F_k = -nu l_k / h0(x_+) on the strip at each front (jumps in w''')."""
        a, b = y[0::2], y[1::2]
        return -self.model.bendability * (b - a) / self.model.geometry.h0(b)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        geometry = self.model.geometry
        a, b = y[0::2], y[1::2]
        values = point_loads(self.model.conditions, b, self.loads(y))
        dxp = -self.sign * (geometry.h0(b, 1) + values[:-1, 1]) / 3.0
        out = np.empty(y.size, dtype=np.result_type(y, float))
        out[1::2] = dxp
        out[0::2] = dxp * geometry.h0(b) / geometry.h0(a)
        return out

    # -- what a researcher asks for ------------------------------------------------------

    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        """The train's outermost menisci: the first drop's rear, the last drop's front."""
        return float(y[0]), float(y[-1])

    def drop_menisci(self, y: np.ndarray) -> np.ndarray:
        return np.real(np.asarray(y)).reshape(self.K, 2).astype(float)

    def drop_speeds(self, t: float, y: np.ndarray) -> np.ndarray:
        return np.real(self.rhs(t, np.asarray(y, dtype=float))).reshape(self.K, 2)

    def drop_volumes(self, y: np.ndarray) -> np.ndarray:
        """Every drop's leading-order volume (the deflection adds O(V_hat^2))."""
        y = np.asarray(y, dtype=float)
        return undeformed_volumes(self.model.geometry, y[0::2], y[1::2])

    def volume(self, y: np.ndarray) -> float:
        return float(self.drop_volumes(y).sum())

    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        y, x = np.asarray(y, dtype=float), np.asarray(x, dtype=float)
        w = deflections(self.model.conditions, y[1::2], self.loads(y), x)
        return self.model.geometry.h0(x) + w

    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        x = np.union1d(np.linspace(0.0, 1.0, _GAP_SAMPLES), np.asarray(y, dtype=float)[1::2])
        h = self.profile(y, x)
        i = int(np.argmin(h))
        return float(h[i]), float(x[i])
