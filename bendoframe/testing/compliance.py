"""Where a small drop goes on any elastic support: it climbs the strip's self-compliance.

The supplement's small-drop analysis ("Asymptotics for small droplets") is written for the
clamped/free strip, but only its last step uses the support. For V_hat << 1 the drop is a
point force -nu V_hat at its position s (eqs. S35-S41: the jump in w''' across the drop is
the integral of the pressure -nu / h ~ -nu over its length), so

    h(x) - 1 = -nu V_hat G(x; s),

where G(x; s) is the deflection at x under a unit load at s, w'''' = delta(x - s) under the
support's conditions. The meniscus moves with the wall slope at the drop (eq. S33,
``E:asy_KBC``), dx/dt = -(sign nu) V_hat f_x / 3 with f = (h - 1) / V_hat, hence

    dx/dt = |nu| V_hat G_x(s; s) / 3 = (|nu| V_hat / 6) d/ds G(s, s),

the last step by the symmetry G(x; s) = G(s; x) of a passive elastic support
(Maxwell-Betti), which makes d/ds G(s, s) = G_x(s; s) + G_s(s; s) = 2 G_x(s; s). The drop
climbs the self-compliance G(s, s), the deflection under a load where the load is; the sign of
nu drops out, so wetting and non-wetting drops go the same way. For the clamped/free strip
G(s, s) = s^3 / 3 and this is eq. S43, dx_+/dt = |nu| V_hat x_+^2 / 6; for the clamped/clamped
one G(s, s) = s^3 (1 - s)^3 / 3 and the drop settles at the centre with the decay time
48 / (|nu| V_hat) of the supplement's doubly clamped state.

So a drop leaves by an end when G(s, s) rises toward that end all the way from its start, and
otherwise comes to rest at the first maximum it climbs to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bendoframe.interfaces import Status, SupportConditions
from bendoframe.toolkit.matching import taylor_matrix

#: Drop centres sampled along the stretch a drop can travel: G(s, s) is a ratio of
#: polynomials of low degree in s, so 401 points resolve a maximum to 1/400 of the stretch.
SAMPLES = 401


def point_load_deflection(conditions: SupportConditions, s: float, x: np.ndarray) -> np.ndarray:
    """The strip's deflection G(x; s) under a unit point load at ``s`` (w'''' = delta(x - s)).

    Two cubics on (0, s) and (s, 1) joined with continuous w, w', w'' and a unit jump in
    w''' (the supplement's point-force problem, eqs. ``E:asy_eq1``-``E:asy_eq2``, with
    force 1), under the support's homogeneous end conditions. Solved directly here, not
    through the core's meniscus conditions (:mod:`bendoframe.toolkit.matching` is used only
    for its Taylor matrix), so that it checks the core independently.
    """
    # Unknowns: (w, w', w'', w''') of the left cubic at 0 and of the right cubic at 1.
    a = np.zeros((8, 8))
    a[0:2, 0:4] = conditions.at_0.matrix
    a[2:4, 4:8] = conditions.at_1.matrix
    a[4:8, 0:4] = taylor_matrix(s)  # left cubic carried to s ...
    a[4:8, 4:8] = -taylor_matrix(s - 1.0)  # ... minus the right one there
    rhs = np.zeros(8)
    rhs[7] = -1.0  # w'''(s-) - w'''(s+) = -1
    c = np.linalg.solve(a, rhs)
    x = np.asarray(x, dtype=float)
    w_left = np.array([taylor_matrix(xi)[0] @ c[:4] for xi in x.ravel()])
    w_right = np.array([taylor_matrix(xi - 1.0)[0] @ c[4:] for xi in x.ravel()])
    return np.where(x.ravel() <= s, w_left, w_right).reshape(x.shape)


def self_compliance(conditions: SupportConditions, s: np.ndarray) -> np.ndarray:
    """G(s, s): the deflection at each ``s`` under a unit point load there.

    Only the conditions' matrices enter (a prescribed displacement, ``rhs``, is not part of a
    Green's function).
    """
    s = np.asarray(s, dtype=float)
    return np.array([point_load_deflection(conditions, p, np.array([p]))[0] for p in s.ravel()]
                    ).reshape(s.shape)


def small_drop_speed(conditions: SupportConditions, s: np.ndarray, bendability: float,
                     volume: float, ds: float = 1e-5) -> np.ndarray:
    """dx/dt = (|nu| V_hat / 6) d/ds G(s, s) of a small drop at ``s`` (module docstring).

    The derivative is a central difference: G(s, s) is smooth, so its O(ds^2 G''') error is
    ~1e-10 at ``ds`` = 1e-5, and round-off ~1e-16 / ds ~ 1e-11.
    """
    s = np.asarray(s, dtype=float)
    slope = (self_compliance(conditions, s + ds) - self_compliance(conditions, s - ds)) / (2 * ds)
    return abs(bendability) * volume * slope / 6.0


@dataclass(frozen=True)
class Fate:
    """Where a drop that climbs G(s, s) from ``start`` goes: an end (``status`` reached_x0 or
    reached_x1, ``where`` 0 or 1) or an interior maximum (``status`` equilibrium, ``where`` s*)."""

    status: Status
    start: float
    where: float

    @property
    def direction(self) -> int:
        """+1 toward x = 1, -1 toward x = 0, 0 for a drop that starts at its maximum."""
        return int(np.sign(round(self.where - self.start, 6)))

    def describe(self) -> str:
        """Why, in words, for a failure message."""
        if self.status is Status.EQUILIBRIUM:
            return (f"G(s, s) climbed from the drop's centre s = {self.start:.3g} has a maximum "
                    f"at s = {self.where:.3g}, so the drop should settle there")
        return (f"G(s, s) rises from the drop's centre s = {self.start:.3g} all the way to "
                f"x = {self.where:.0f}, so the drop should leave there")


def predicted_fate(conditions: SupportConditions, x_minus: float, x_plus: float) -> Fate:
    """The fate of the drop x_minus < x < x_plus on ``conditions`` to leading order in V_hat.

    Its centre s climbs G(s, s) along the stretch V_hat / 2 <= s <= 1 - V_hat / 2 (where a
    meniscus reaches an end); reaching either end of the stretch, the drop leaves by that end.
    """
    half = 0.5 * (x_plus - x_minus)
    s = np.linspace(half, 1.0 - half, SAMPLES)
    g = self_compliance(conditions, s)
    start = 0.5 * (x_minus + x_plus)
    i = int(np.argmin(np.abs(s - start)))
    step = 1 if i + 1 < s.size and g[i + 1] > g[i] else -1 if i > 0 and g[i - 1] > g[i] else 0
    while step and 0 <= i + step < s.size and g[i + step] > g[i]:
        i += step
    if step and i in (0, s.size - 1):
        end = 1 if step > 0 else 0
        return Fate(Status.REACHED_X1 if end else Status.REACHED_X0, start, float(end))
    return Fate(Status.EQUILIBRIUM, start, float(s[i]))
