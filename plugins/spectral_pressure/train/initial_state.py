"""A train's state at t = 0: every drop's walls flat, as nearly as polynomial pressures allow.

As for one drop (:mod:`..initial_state`): the pressures whose tested masses are nearest (least
squares) to the flat drops', with every drop's volume and the wetting law's pressure at every
meniscus exact; the drops are coupled through the strip, so the problem is solved for all of
them at once (Newton on the end pressures' dependence on p).
"""

from __future__ import annotations

import numpy as np
from bendoframe_plugins.spectral_pressure.initial_state import constrained_lstsq

_ITERATIONS = 20  # Newton on the end pressures' dependence on p: converges in ~5


def flattest_train_state(system) -> np.ndarray:
    """``y0`` for a :class:`~.system.SpectralTrainSystem` whose menisci are at the drops' start."""
    K, P = system.K, system.P
    drops = system.model.drops
    y = np.zeros(P + 2 * K)
    y[P::2] = [d.x_minus0 for d in drops]
    y[P + 1 :: 2] = [d.x_plus0 for d in drops]
    lengths = np.array([d.volume for d in drops])
    h0 = system.model.geometry.h0(y[P::2, None] + lengths[:, None] * system.zq)
    return matched_state(system, y, (lengths[:, None] * (h0 @ system.test)).ravel())


def matched_state(system, y: np.ndarray, target: np.ndarray) -> np.ndarray:
    """``y`` with the pressures whose tested masses are nearest ``target`` (least squares), every
    drop's volume (its masses' sum) and the wetting law's pressure at every meniscus exact."""
    K, n, P = system.K, system.N + 1, system.P
    y = np.array(y, dtype=float)
    h_p, _, _ = system.response(y)
    lengths = y[P + 1 :: 2] - y[P::2]
    masses = (lengths[:, None, None] * (system.test.T @ h_p)).reshape(P, P)  # d(masses)/dp: affine in p
    volume_rows = masses.reshape(K, n, P).sum(axis=1)
    volumes = target.reshape(K, n).sum(axis=1)
    previous = np.inf
    for _ in range(_ITERATIONS):
        phi, _, force = system.balance(0.0, y)
        pressure_rows = system._pressure_columns(0.0, y, system.gaps(y), system.response(y)[1])
        hard = np.vstack([pressure_rows, volume_rows])
        wanted = -np.concatenate([force[P:], phi[:P].reshape(K, n).sum(axis=1) - volumes])
        step = constrained_lstsq(masses, target - phi[:P], hard, wanted)
        y[:P] += step
        size = np.max(np.abs(step))
        if size <= 1e-13 * (1.0 + np.max(np.abs(y[:P]))) or size >= previous:  # converged, or round-off
            break
        previous = size
    return y
