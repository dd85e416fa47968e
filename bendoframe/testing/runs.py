"""Checks that run the model: discretisers and effects on the paper's reference case."""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.interfaces import Discretiser, Effect, OdeSystem
from bendoframe.interfaces.effect import TERMS
from bendoframe.interfaces.model import Model
from bendoframe.solver.integrate import integrate
from bendoframe.solver.settings import RunSettings
from bendoframe.testing.params import instance

#: The paper's reference case (supplement, "Numerical solution"): nu = 5, V_hat = 0.3, x_+(0) = 0.7.
REFERENCE = {"bendability": 5.0, "volume": 0.3, "x_plus0": 0.7}
#: A short run: long enough for the menisci to move ~0.03 (the quasi-static bending is
#: set up by t ~ 0.01), short enough for a check to take well under a second.
SHORT_T = 0.05


def reference_model(
    plugins: Plugins | None = None, effects: tuple[Effect, ...] = (), **changes: Any
) -> Model:
    """The paper's reference case with the built-in support, geometry and wetting law."""
    plugins = plugins or default_plugins()
    parts = {
        "support": plugins["support"].create("clamped-free"),
        "geometry": plugins["geometry"].create("parallel"),
        "wetting": plugins["wetting"].create("equal-angles"),
    }
    return Model(**{**REFERENCE, **parts, **changes}, effects=effects)


def short_run(discretiser: Discretiser, model: Model, resolution: int | None = None, rtol: float = 1e-8):
    """Integrate to :data:`SHORT_T` (at ``resolution``, if given); returns the trajectory."""
    if resolution is not None:
        discretiser = discretiser.at(resolution)
    system = discretiser.build(model)
    return integrate(system, RunSettings(t_end=SHORT_T, rtol=rtol, atol=rtol * 1e-3))


def check_discretiser(
    cls: type[Discretiser],
    params: dict[str, Any] | None = None,
    *,
    expected_order: float | None = 2.0,
    volume_rtol: float = 1e-10,
) -> None:
    """The initial state, a sparsity that covers the Jacobian, volume, convergence order.

    Parameters
    ----------
    expected_order
        The spatial order: x_+(t = 0.05) at m, 2m and 4m cells must converge at least at
        ``expected_order - 0.3`` (``None``: the scheme has no resolution to refine).
    volume_rtol
        The largest relative volume change over the short run (eq. ``E:KBC`` conserves it).
    """
    discretiser = instance(cls, params)
    model = reference_model()
    cells = None if cls.settings.resolution is None else max(cls.resolution_range()[0], 8)
    system = (discretiser if cells is None else discretiser.at(cells)).build(model)
    y0 = np.asarray(system.y0)
    assert np.all(np.isfinite(y0)), f"{cls.name}: y0 must be finite"
    x_minus, x_plus = system.menisci(y0)
    assert np.isclose(x_minus, model.x_minus0, atol=1e-14) and np.isclose(
        x_plus, model.x_plus0, atol=1e-14
    )
    # The undeformed drop: h = h0 = 1 over a length V_hat, so its volume is V_hat.
    assert np.isclose(system.volume(y0), model.volume, rtol=1e-12), (
        f"{cls.name}: volume(y0) must be V_hat"
    )
    # A quasi-static scheme may bend the strip at once, but the clamp holds h(0) = h0(0) = 1.
    profile = np.asarray(system.profile(y0, np.linspace(0.0, 1.0, 11)))
    assert np.all(np.isfinite(profile)) and np.all(profile > 0.0), (
        f"{cls.name}: profile(y0) must be a gap > 0"
    )
    assert np.isclose(profile[0], 1.0, atol=1e-12), (
        f"{cls.name}: profile(y0) must be 1 at the clamp x = 0"
    )
    if isinstance(system, OdeSystem):
        f0 = np.asarray(system.rhs(0.0, y0))
        assert f0.shape == y0.shape and np.all(np.isfinite(f0)), (
            f"{cls.name}: rhs(0, y0) must be finite"
        )
        _check_sparsity(cls.name, system, y0)
    traj = short_run(discretiser, model, cells)
    assert traj.status.value != "failed", (
        f"{cls.name}: the short reference run failed: {traj.message}"
    )
    drift = max(abs(v / traj.volume[0] - 1.0) for v in traj.volume)
    assert drift <= volume_rtol, f"{cls.name}: volume changed by {drift:.2e} > {volume_rtol:.0e}"
    if expected_order is not None and cells is not None:
        order = observed_order(discretiser, model, cells)
        assert order >= expected_order - 0.3, (
            f"{cls.name}: observed order {order:.2f} < {expected_order}"
        )


def observed_order(discretiser: Discretiser, model: Model, cells: int) -> float:
    """log2 of the ratio of successive changes of x_+(0.05) at ``cells``, 2x and 4x."""
    xs = [short_run(discretiser, model, cells * 2**k).x_plus[-1] for k in range(3)]
    return float(np.log2(abs(xs[0] - xs[1]) / abs(xs[1] - xs[2])))


def _check_sparsity(name: str, system, y0: np.ndarray) -> None:
    """Every non-zero of a finite-difference Jacobian lies in ``jac_sparsity``."""
    if system.jac_sparsity is None:
        return
    f0 = np.asarray(system.rhs(0.0, y0), dtype=float)
    n = y0.size
    dense = np.empty((n, n))
    for j in range(n):
        step = 1e-7 * max(1.0, abs(y0[j]))
        y = y0.astype(float).copy()
        y[j] += step
        dense[:, j] = (np.asarray(system.rhs(0.0, y), dtype=float) - f0) / step
    pattern = system.jac_sparsity.toarray() != 0
    # Differences below 1e-6 of the largest entry are round-off of the forward difference.
    outside = (np.abs(dense) > 1e-6 * np.max(np.abs(dense))) & ~pattern
    assert not outside.any(), (
        f"{name}: jac_sparsity misses {int(outside.sum())} non-zero Jacobian entries"
    )


def check_effect(
    cls: type[Effect],
    params: dict[str, Any] | None = None,
    *,
    conserves_volume: bool = True,
) -> None:
    """Known terms only, and a short reference run with the effect that finishes.

    Parameters
    ----------
    conserves_volume
        False for an effect that adds or removes liquid (evaporation); otherwise the
        volume must be kept to 1e-10 over the run.
    """
    effect = instance(cls, params)
    assert any(effect.provides(term) for term in TERMS), (
        f"{cls.name}: an effect must provide a term ({TERMS})"
    )
    model = reference_model(effects=(effect,))
    effect.check(model.bendability)
    discretiser = default_plugins()["discretiser"].create("finite-volume")
    traj = short_run(discretiser, model, 16)
    assert traj.status.value != "failed", (
        f"{cls.name}: the short reference run failed: {traj.message}"
    )
    if conserves_volume:
        drift = max(abs(v / traj.volume[0] - 1.0) for v in traj.volume)
        # The conservative scheme keeps the volume to round-off (~1e-15 per step).
        assert drift <= 1e-10, f"{cls.name}: volume changed by {drift:.2e}"
