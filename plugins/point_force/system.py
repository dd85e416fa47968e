"""The small-drop model (supplement section "Asymptotics for small droplets").

For V_hat << 1 the drop hardly bends the strip, its length stays nearly constant and the
flux h^3 w_xxxxx is nearly uniform across it (eq. S31), so the pressure gradient is the
pressure jump between the menisci over the drop length (eq. S32). With equal contact
angles, p = -nu / h at each meniscus (eq. S17, ``E:BC_pressure``), and for a short drop

    p_x = nu h_x / h^2,        dx_+/dt = -(h^2 / (3 |nu|)) p_x = -sign(nu) h_x(x_+) / 3,

where h_x = h0' + w_x is the wall slope at the drop: the rigid taper h0' and the
deflection w (eq. S33, ``E:asy_KBC``, written for any geometry). The drop acts on the strip
as a point force at x_+ (eqs. S38-S41): w''' jumps by F = -nu l / h0(x_+), the integral of the
pressure -nu / h0 over the drop's length l = x_+ - x_-, which is -nu V_hat in the
parallel channel. The beam solution comes from the support's own conditions
(:mod:`bendoframe_plugins.point_force.beam`), so every support the core knows is covered; for a
clamped/free strip it is eq. S42 (``E:solutionf``) and the law above is eq. S43,
dx_+/dt = |nu| V_hat x_+^2 / 6.

Equation numbers count the supplement's numbered equations from S1 (``E:beam_eq_dim``).

The rear meniscus follows the front so that the drop's volume in the undeformed channel,
the integral of h0 over x_- < x < x_+, is conserved (the flux is uniform, so each
meniscus moves at Q / h0 there): dx_-/dt = dx_+/dt h0(x_+) / h0(x_-). In a parallel
channel both move together and l = V_hat for all time.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from bendoframe_plugins.point_force.beam import deflection, point_load

from bendoframe.interfaces import OdeSystem
from bendoframe.interfaces.model import Model

_GAUSS = np.polynomial.legendre.leggauss(8)  # volume quadrature on x_- < x < x_+
_GAP_SAMPLES = 513  # points on 0 <= x <= 1 when searching for the narrowest gap


class PointForceSystem(OdeSystem):
    """State ``y = (x_-, x_+)``; ``rhs`` is holomorphic in ``y`` (complex-step Jacobian)."""

    complex_step = True
    menisci_index = (0, 1)

    def __init__(self, model: Model) -> None:
        self.model = model
        self.sign = float(np.sign(model.bendability))
        self._y0 = np.array([model.x_minus0, model.x_plus0])
        self.jac_sparsity = sp.csr_matrix(np.ones((2, 2)))

    @property
    def y0(self) -> np.ndarray:
        """The menisci where the scene puts them; the strip has no state of its own."""
        return self._y0

    def load(self, y: np.ndarray):
        """The point force F on the strip at x_+ (the jump in w''' there)."""
        xm, xp = y[0], y[1]
        h0 = self.model.geometry.h0(np.array([xp]))[0]
        return -self.model.bendability * (xp - xm) / h0

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        geometry = self.model.geometry
        xs = np.array([y[0], y[1]])
        h0m, h0p = geometry.h0(xs)
        left, _ = point_load(self.model.conditions, y[1], self.load(y))
        slope = geometry.h0(xs[1:], 1)[0] + left[1]
        dxp = -self.sign * slope / 3.0
        out = np.empty(2, dtype=np.result_type(y, float))
        out[0] = dxp * h0p / h0m
        out[1] = dxp
        return out

    def menisci(self, y: np.ndarray) -> tuple[float, float]:
        return float(y[0]), float(y[1])

    def volume(self, y: np.ndarray) -> float:
        """The leading-order volume: the integral of h0 over the drop (the deflection is O(V_hat^2))."""
        xm, xp = float(y[0]), float(y[1])
        nodes, weights = _GAUSS
        x = 0.5 * (xm + xp) + 0.5 * (xp - xm) * nodes
        return float(0.5 * (xp - xm) * weights @ self.model.geometry.h0(x))

    def profile(self, y: np.ndarray, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        w = deflection(self.model.conditions, float(y[1]), float(np.real(self.load(y))), x)
        return self.model.geometry.h0(x) + w

    def min_gap(self, y: np.ndarray) -> tuple[float, float]:
        x = np.union1d(np.linspace(0.0, 1.0, _GAP_SAMPLES), [float(y[1])])
        h = self.profile(y, x)
        i = int(np.argmin(h))
        return float(h[i]), float(x[i])
