"""Checks of discretisers on the paper's reference case: the initial state, a sparsity that
covers the Jacobian, the volume over a short run, evaluations of many cases at once
(:mod:`~bendoframe.testing.case_axis`), and convergence as the scheme's ladder says."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins
from bendoframe.interfaces import Discretiser, OdeSystem, System
from bendoframe.interfaces.model import Model
from bendoframe.testing.case_axis import check_cases_agree
from bendoframe.testing.params import instance
from bendoframe.testing.runs import Runs, reference_model, short_run

#: The coarsest resolution the checks build a scheme at (when its own range allows less).
COARSEST = 8


def _built(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins
           ) -> tuple[Discretiser, Model, System, int | None]:
    """The discretiser, the reference model, its system and the resolution it is built at."""
    discretiser = instance(cls, params)
    model = reference_model(plugins)
    resolution = coarsest(cls)
    system = (discretiser if resolution is None else discretiser.at(resolution)).build(model)
    return discretiser, model, system, resolution


def coarsest(cls: type[Discretiser]) -> int | None:
    """The resolution the checks build a scheme at (``None``: it has none)."""
    return None if cls.settings.resolution is None else max(cls.resolution_range()[0], COARSEST)


def check_initial_state(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins) -> None:
    """y0 is finite, holds the scene's menisci and the volume V_hat, and the wall is a gap
    > 0 held at h = 1 by the clamp at x = 0."""
    _, model, system, _ = _built(cls, params, plugins)
    y0 = np.asarray(system.y0)
    assert np.all(np.isfinite(y0)), "expected a finite y0"
    x_minus, x_plus = system.menisci(y0)
    assert np.isclose(x_minus, model.x_minus0, atol=1e-14) and np.isclose(x_plus, model.x_plus0, atol=1e-14), (
        f"expected the menisci at ({model.x_minus0:g}, {model.x_plus0:g}); got ({x_minus:g}, {x_plus:g})")
    # The undeformed drop: h = h0 = 1 over a length V_hat, so its volume is V_hat.
    volume = system.volume(y0)
    assert np.isclose(volume, model.volume, rtol=1e-12), f"expected volume(y0) = V_hat = {model.volume:g}; got {volume:g}"
    # A quasi-static scheme may bend the strip at once, but the clamp holds h(0) = h0(0) = 1.
    profile = np.asarray(system.profile(y0, np.linspace(0.0, 1.0, 11)))
    assert np.all(np.isfinite(profile)) and np.all(profile > 0.0), "expected profile(y0) to be a gap > 0"
    assert np.isclose(profile[0], 1.0, atol=1e-12), f"expected profile(y0) = 1 at the clamp x = 0; got {profile[0]:g}"


def check_sparsity(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins) -> None:
    """An ODE system's rhs(0, y0) is finite and every non-zero of a finite-difference Jacobian
    lies in ``jac_sparsity`` (a balance system declares no ODE sparsity: nothing to cover)."""
    _, _, system, _ = _built(cls, params, plugins)
    if not isinstance(system, OdeSystem):
        return
    y0 = np.asarray(system.y0, dtype=float)
    f0 = np.asarray(system.rhs(0.0, y0), dtype=float)
    assert f0.shape == y0.shape and np.all(np.isfinite(f0)), "expected a finite rhs(0, y0) shaped like y0"
    if system.jac_sparsity is None:
        return
    dense = np.empty((y0.size, y0.size))
    for j in range(y0.size):
        y = y0.copy()
        y[j] += 1e-7 * max(1.0, abs(y0[j]))
        dense[:, j] = (np.asarray(system.rhs(0.0, y), dtype=float) - f0) / (y[j] - y0[j])
    pattern = system.jac_sparsity.toarray() != 0
    # Differences below 1e-6 of the largest entry are round-off of the forward difference.
    outside = (np.abs(dense) > 1e-6 * np.max(np.abs(dense))) & ~pattern
    assert not outside.any(), (
        f"expected jac_sparsity to cover the Jacobian; it misses {int(outside.sum())} non-zero entries")


def check_volume(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins,
                 volume_rtol: float) -> None:
    """The short reference run keeps the volume (eq. S18) to ``volume_rtol``, beyond what
    the scheme declares its equations leak (``volume_leak``)."""
    discretiser, model, _, resolution = _built(cls, params, plugins)
    traj = short_run(discretiser, model, resolution)
    assert traj.status.value != "failed", f"expected the short reference run to finish; {traj.message}"
    drift = float(np.max(np.abs(traj.volume / traj.volume[0] - 1.0)))
    built = discretiser if resolution is None else discretiser.at(resolution)
    allowed = volume_rtol + built.build(model).volume_leak  # and what its equations leak
    assert drift <= allowed, f"expected the volume kept to {allowed:.0e}; it changed by {drift:.2e}"


def observed_order(discretiser: Discretiser, model: Model, cells: int) -> float:
    """log2 of the ratio of successive changes of x_+(0.05) at ``cells``, 2x and 4x."""
    xs = [short_run(discretiser, model, cells * 2**k).x_plus[-1] for k in range(3)]
    return float(np.log2(abs(xs[0] - xs[1]) / abs(xs[1] - xs[2])))


def check_order(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins,
                expected_order: float) -> None:
    """x_+(t = 0.05) at n, 2n and 4n converges at least at ``expected_order - 0.3``."""
    discretiser, model, _, resolution = _built(cls, params, plugins)
    order = observed_order(discretiser, model, resolution)
    assert order >= expected_order - 0.3, (
        f"expected order {expected_order:g} in the resolution (at least {expected_order - 0.3:g}); "
        f"observed {order:.2f} at {resolution}, {2 * resolution}, {4 * resolution}")


def check_geometric(cls: type[Discretiser], params: dict[str, Any] | None, plugins: Plugins) -> None:
    """On the first three rungs of the scheme's ladder, at its tightest tolerance, each change
    of x_+(t = 0.05) is at most a quarter of the one before: an error ~10^(-r n) falls by a
    fixed factor per rung, while a second-order one would fall by (6/4)^2 = 2.25 at 4, 6, 8."""
    discretiser = instance(cls, params)
    ladder = cls.settings.ladder
    rungs = sorted(ladder.resolutions)[:3]
    xs = [short_run(discretiser, reference_model(plugins), n, rtol=min(ladder.rtols)).x_plus[-1] for n in rungs]
    changes = np.abs(np.diff(xs))
    assert changes[1] <= 0.25 * changes[0], (
        f"expected geometric convergence in the {cls.settings.resolution}: x_+(0.05) at {rungs} "
        f"changes by {changes[0]:.3g}, then {changes[1]:.3g}")


def discretiser_checks(cls: type[Discretiser], params: dict[str, Any] | None, runs: Runs, *,
                       expected_order: float | None = 2.0, volume_rtol: float = 1e-10,
                       ) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of a discretiser.

    Parameters
    ----------
    expected_order
        An algebraic ladder's order in the resolution (``None``: no order to check).
    volume_rtol
        The largest relative volume change over the short run (eq. S18 conserves it).
    """
    named = [
        ("starts_where_the_scene_puts_the_drop", lambda: check_initial_state(cls, params, runs.plugins)),
        ("covers_its_jacobian_with_its_sparsity", lambda: check_sparsity(cls, params, runs.plugins)),
        ("keeps_its_volume", lambda: check_volume(cls, params, runs.plugins, volume_rtol)),
        ("evaluates_many_cases_as_one_at_a_time",
         lambda: check_cases_agree(cls, params, runs.plugins, coarsest(cls))),
    ]
    ladder = cls.settings.ladder
    if ladder is not None and ladder.convergence == "geometric":
        named.append(("converges_geometrically", lambda: check_geometric(cls, params, runs.plugins)))
    elif ladder is not None and expected_order is not None:
        named.append(("converges_at_its_order",
                      lambda: check_order(cls, params, runs.plugins, expected_order)))
    return named
