"""A train's state at t = 0: every drop's walls flat, as nearly as polynomial pressures allow.

As for one drop (:mod:`..initial_state`): the pressures whose tested masses are nearest (least
squares) to the flat drops', with every drop's volume and the wetting law's pressure at every
meniscus exact; the drops are coupled through the strip, so the problem is solved for all of
them at once (Newton on the end pressures' dependence on p).
"""

from __future__ import annotations

import numpy as np
from bendoframe_plugins.spectral_pressure.initial_state import constrained_lstsq

_ITERATIONS = 20


def flattest_train_state(system) -> np.ndarray:
    """``y0`` for a :class:`~.system.SpectralTrainSystem` whose menisci are at the drops' start."""
    K, n, P = system.K, system.N + 1, system.P
    drops = system.model.drops
    y = np.zeros(P + 2 * K)
    y[P::2] = [d.x_minus0 for d in drops]
    y[P + 1 :: 2] = [d.x_plus0 for d in drops]
    h_p, _ = system.response(y)
    lengths = np.array([d.volume for d in drops])
    geometry = system.model.geometry
    flat = np.concatenate([lengths[k] * (geometry.h0(drops[k].x_minus0 + lengths[k] * system.zq) @ system.test)
                           for k in range(K)])
    masses = np.vstack([lengths[k] * (system.test.T @ h_p[k]) for k in range(K)])  # d(masses)/dp
    volume_rows = np.vstack([masses[k * n : (k + 1) * n].sum(axis=0) for k in range(K)])
    previous = np.inf
    for _ in range(_ITERATIONS):
        phi, force, _, g = system._rows(0.0, y)
        _, force_y = np.zeros(0), np.zeros((P + 2 * K, P + 2 * K))
        system._pressure_columns(0.0, y, g, system.response(y)[1], force_y)
        hard = np.vstack([force_y[P:, :P], volume_rows])
        volumes = np.array([phi[k * n : (k + 1) * n].sum() for k in range(K)])
        target = -np.concatenate([force[P:], volumes - [flat[k * n : (k + 1) * n].sum() for k in range(K)]])
        step = constrained_lstsq(masses, flat - phi[:P], hard, target)
        y[:P] += step
        size = np.max(np.abs(step))
        if size <= 1e-13 * (1.0 + np.max(np.abs(y[:P]))) or size >= previous:
            break
        previous = size
    return y
