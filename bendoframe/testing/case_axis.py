"""A discretiser's evaluations of many cases at once against its own single-case ones.

A balance-form scheme that declares a ``batch_layout()`` is evaluated by the batched
integrator through its ``cases_*`` methods, one call for all the cases of a layout
(:class:`~bendoframe.interfaces.balance.BalanceSystem`; ``cases_spatial_errors`` of a
:class:`~bendoframe.interfaces.resolution.Resolvable`). A scheme may override them with one
vectorised pass; each must then give what the base class's default gives, the loop over the
cases' own single-case methods. The check builds the reference case at three bendabilities,
volumes and positions (wetting and non-wetting; with an effect, those it accepts), takes each
system's initial state and its state after a short run, and compares every ``cases_*``
method with the default on them (:func:`check_systems_agree`, also for cases a test builds).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins
from bendoframe.interfaces import Discretiser, Effect, PluginConfigError
from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.resolution import Resolvable
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings
from bendoframe.testing.params import instance
from bendoframe.testing.runs import SHORT_T, reference_model

#: The cases: (nu, V_hat, x_+(0)), the reference first, then a non-wetting and a stiffer drop.
CASES = ((5.0, 0.3, 0.7), (-2.0, 0.2, 0.6), (12.0, 0.4, 0.65))
#: How far a vectorised pass may stand from the loop, relative to each array's largest entry.
#: The two compute the same formulas with the order of their sums changed (a stacked product
#: against one matrix-vector product per case), which moves an inner product of n terms by
#: about n eps of its terms' size; 1e-10 leaves a factor of 1e3 over that for n ~ 200 and
#: terms 100 times their sum, while a wrong row, column or case moves entries by 1e-3 or more
#: (spectral-pressure: at most 2.3e-15 from degree 8 to 96).
AGREE = 1e-10
#: The same for the spatial-error estimates, which are ratios of a scheme's smallest terms
#: (spectral-pressure's: of its pressure's last Chebyshev coefficients), each carrying the
#: round-off of the largest, about N eps of it: just above the plateau that ends the ratios
#: (1e3 eps of the largest), that round-off is ~1e-2 of the coefficient, and two correct
#: passes that order their sums differently give ratios that far apart. Measured: 2.8e-9 at
#: degree 8 on these cases, 2.9e-6 on a wetting case at degree 12 whose coefficients fall to
#: 1e-12 of the largest. An estimate only chooses a resolution, and a wrong case or row moves
#: it by order one: 5e-2 of the largest estimate tells them apart.
ESTIMATES = 5e-2


def _accepts(effects: tuple[Effect, ...], bendability: float) -> bool:
    try:
        for effect in effects:
            effect.check(bendability)
    except PluginConfigError:
        return False
    return True


def _systems(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins, resolution: int | None,
             effects: tuple[Effect, ...]):
    """The scheme built for each of :data:`CASES` that the effects accept (``line-force``, whose
    lambda shares the sign of nu, takes only the wetting ones): at least two."""
    discretiser = instance(cls, params)
    built = discretiser if resolution is None else discretiser.at(resolution)
    cases = [case for case in CASES if _accepts(effects, case[0])]
    assert len(cases) >= 2, (
        f"expected the effects to accept at least two of the cases (nu, V_hat, x_+(0)) = {CASES}; "
        f"they accept {cases}")
    return [built.build(reference_model(plugins, effects, bendability=nu, volume=volume, x_plus0=x_plus))
            for nu, volume, x_plus in cases]


def _states(systems: list[BalanceSystem]) -> tuple[np.ndarray, np.ndarray]:
    """Each case's initial state and its state at t = SHORT_T: ``t`` (B, 2), ``y`` (B, 2, n)."""
    t, y = [], []
    for system in systems:
        traj = integrate(system, RunSettings(t_end=SHORT_T, rtol=1e-6, atol=1e-9))
        assert traj.y_final is not None and traj.status.value == "t_end", (
            f"expected the short run of a case to reach t = {SHORT_T}; {traj.status.value}: {traj.message}")
        t.append((0.0, float(traj.t[-1])))
        y.append((np.asarray(system.y0, dtype=float), np.asarray(traj.y_final, dtype=float)))
    return np.array(t), np.array(y)


def _agree(name: str, together, alone, bound: float = AGREE) -> None:
    for k, (a, b) in enumerate(zip(together, alone)):
        a, b = np.asarray(a), np.asarray(b)
        assert a.shape == b.shape, f"expected {name}[{k}] shaped {b.shape} as the loop gives it; got {a.shape}"
        if b.dtype == bool:
            assert np.array_equal(a, b), f"expected {name}[{k}] to be the loop's {b.tolist()}; got {a.tolist()}"
            continue
        scale = float(np.nanmax(np.abs(b))) if np.isfinite(b).any() else 0.0
        gap = float(np.nanmax(np.abs(a - b))) if scale > 0.0 else 0.0
        assert np.array_equal(np.isnan(a), np.isnan(b)) and gap <= bound * scale, (
            f"expected {name}[{k}] to equal the loop over the cases' single-case methods to {bound:g} of its "
            f"largest entry; it differs by {gap / scale if scale else gap:.2e}")


def check_cases_agree(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins,
                      resolution: int | None, effects: tuple[Effect, ...] = ()) -> None:
    """Every ``cases_*`` method on three cases of one layout (those ``effects`` accept) equals the
    loop over their own single-case methods (nothing to check for a scheme evaluated alone:
    no layout)."""
    check_systems_agree(_systems(cls, params, plugins, resolution, effects))


def check_systems_agree(systems: list) -> None:
    """Every ``cases_*`` method on ``systems`` (cases that share a layout: built to differ in
    nu, V_hat, x_+(0) or their plugins' parameters), at each one's initial state and its state
    after a short run, equals the loop over their own single-case methods."""
    first = systems[0]
    if not isinstance(first, BalanceSystem) or first.batch_layout() is None:
        return
    layouts = [s.batch_layout() for s in systems]
    assert all(key == layouts[0] for key in layouts), (
        f"expected cases that differ only in nu, V_hat, x_+(0) and plugin parameters to share a batch_layout(); "
        f"got {layouts}")
    t, y = _states(systems)
    K, n = y.shape[1:]
    flat_t, flat_y = t.reshape(-1), y.reshape(-1, n)
    pairs = [s for s in systems for _ in range(K)]  # each case at each of its states
    _agree("cases_balances", first.cases_balances(systems, t, y), BalanceSystem.cases_balances(first, systems, t, y))
    _agree("cases_jacobians", first.cases_jacobians(pairs, flat_t, flat_y),
           BalanceSystem.cases_jacobians(first, pairs, flat_t, flat_y))
    _agree("cases_masses", [first.cases_masses(pairs, flat_t, flat_y)],
           [BalanceSystem.cases_masses(first, pairs, flat_t, flat_y)])
    volume = np.array([s.volume(v) for s, v in zip(pairs, flat_y)])
    held = BalanceSystem.cases_holding(first, pairs, flat_t, flat_y, volume)
    if held is not None:
        _agree("cases_holding", first.cases_holding(pairs, flat_t, flat_y, volume), held)
    _agree("cases_min_gaps", first.cases_min_gaps(pairs, flat_y), BalanceSystem.cases_min_gaps(first, pairs, flat_y))
    _agree("cases_speeds", [first.cases_speeds(pairs, flat_t, flat_y)],
           [BalanceSystem.cases_speeds(first, pairs, flat_t, flat_y)])
    _agree("cases_volumes", [first.cases_volumes(pairs, flat_y)], [BalanceSystem.cases_volumes(first, pairs, flat_y)])
    if isinstance(first, Resolvable):
        _agree("cases_spatial_errors", first.cases_spatial_errors(pairs, flat_t, flat_y),
               Resolvable.cases_spatial_errors(first, pairs, flat_t, flat_y), ESTIMATES)
