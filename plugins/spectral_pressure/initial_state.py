"""The scheme's state at t = 0: flat walls, as nearly as a polynomial pressure allows.

The walls start flat while the pressure at each (free) meniscus is the wetting law's, not
zero; no polynomial pressure gives exactly that state. We take the pressure whose tested
masses are nearest (least squares) to the flat drop's, with the volume and both end
pressures exact: the misfit is the mass of the pressure's boundary layers at t = 0+. A
pinned meniscus's pressure is free, so only the free ends are constrained.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

_ITERATIONS = 20  # Newton on the end pressures' dependence on p: converges in ~5


def flattest_state(system) -> np.ndarray:
    """``y0 = (p, x_-, x_+)`` for a :class:`~bendoframe_plugins.spectral_pressure.system.SpectralPressureSystem`."""
    N, model = system.N, system.model
    xm, xp = model.x_minus0, model.x_plus0
    y = np.concatenate([np.zeros(N + 1), [xm, xp]])
    s = system.shape(xm, xp)
    flat = s.length * (system._h0(xm + s.length * system.zq) @ system.test)
    masses = s.length * (system.test.T @ s.h_p)  # d(tested masses)/dp: the masses are affine in p
    ends = [row for row in (N + 1, N + 2) if system.algebraic[row]]
    previous = np.inf
    for _ in range(_ITERATIONS):
        try:
            phi, force, _, _, gaps_at_ends, _ = system._rows(0.0, y)
        except FloatingPointError:  # the law's pressure is not finite at y: the run starts there and fails saying so
            return y
        rows = system.pressure_rows(0.0, y, s, gaps_at_ends)  # the menisci stay: only dF/dp
        hard = np.vstack([rows[row] for row in ends] + [masses.sum(axis=0)])
        target = -np.concatenate([force[ends], [phi[: N + 1].sum() - flat.sum()]])
        step = constrained_lstsq(masses, flat - phi[: N + 1], hard, target)
        y[: N + 1] += step
        size = np.max(np.abs(step))
        if size <= 1e-13 * (1.0 + np.max(np.abs(y[: N + 1]))) or size >= previous:  # converged, or round-off
            break
        previous = size
    return y


def constrained_lstsq(A: np.ndarray, b: np.ndarray, G: np.ndarray, g: np.ndarray) -> np.ndarray:
    """argmin |A x - b| subject to G x = g (G of full row rank), through G's null space."""
    q, r = np.linalg.qr(G.T, mode="complete")
    k = G.shape[0]
    x_particular = q[:, :k] @ la.solve_triangular(r[:k, :k].T, g, lower=True)
    null = q[:, k:]
    coeffs, *_ = np.linalg.lstsq(A @ null, b - A @ x_particular, rcond=None)
    return x_particular + null @ coeffs
