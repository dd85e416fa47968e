"""The finite-volume scheme's Jacobian and its fast closure pieces.

The Jacobian is the complex-step one over column groups
(:class:`bendoframe.toolkit.jacobian.GroupedJacobian`), exact only if the declared sparsity
holds every dependence: the reference is the dense complex-step Jacobian, one column at a
time, which assumes no pattern. Every registered support, geometry and (non-pinning)
wetting law goes through it, with both boundary fluxes, on random smooth states with
random meniscus positions.
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_plugins.finite_volume.small_linalg import solve_2x2
from bendoframe_plugins.finite_volume.system import FiniteVolumeSystem
from bendoframe_plugins.finite_volume.transport import TransportedConditions

from bendoframe import testing
from bendoframe.host.manager import default_plugins
from bendoframe.interfaces.model import Model
from bendoframe.interfaces.pinning import PinningLaw
from bendoframe.toolkit.jacobian import GroupedJacobian
from bendoframe.toolkit.matching import meniscus_conditions

PLUGINS = default_plugins()
CELLS = 24  # the smallest grid the tests use elsewhere; the structure is the same at any n
#: Parameters for built-ins whose required fields give no ``Field(examples=...)``.
FALLBACK_PARAMS = {
    ("wetting", "unequal-angles"): {"theta_minus": 30.0, "theta_plus": 40.0, "theta_ref": 35.0},
    ("effect", "inclination"): {"bond": 0.5, "angle": 10.0},
}


def _build(kind: str, name: str):
    cls = PLUGINS[kind].get(name)
    try:
        params = testing.example_params(cls)
    except AssertionError:
        params = FALLBACK_PARAMS[(kind, name)]
    return cls(cls.Params.model_validate(params))


def _random_state(system: FiniteVolumeSystem, rng: np.random.Generator) -> np.ndarray:
    """A smooth deflected drop at random meniscus positions inside the strip."""
    length = rng.uniform(0.15, 0.45)
    x_minus = rng.uniform(0.05, 0.95 - length)
    z = system.z_ext[3:-3]
    x = x_minus + length * z
    modes = sum(rng.normal(scale=0.02 / k**2) * np.sin(k * np.pi * z + rng.uniform(0, np.pi)) for k in range(1, 5))
    h = system.model.geometry.h0(x) * (1.0 + modes)
    return np.concatenate([length * h, [x_minus, x_minus + length]])


def _system(support, geometry, wetting, conservative=False, nu=5.0):
    model = Model(bendability=nu, volume=0.3, x_plus0=0.7, support=support, geometry=geometry, wetting=wetting)
    return FiniteVolumeSystem(model, CELLS, conservative=conservative)


SUPPORTS = PLUGINS["support"].names()
GEOMETRIES = PLUGINS["geometry"].names()
WETTING = [w for w in PLUGINS["wetting"].names() if not issubclass(PLUGINS["wetting"].get(w), PinningLaw)]


def _dense_complex_step(system: FiniteVolumeSystem, t: float, y: np.ndarray) -> np.ndarray:
    """df/dy one column at a time by complex step: no sparsity assumed."""
    step = 1e-30
    columns = []
    for k in range(y.size):
        yc = y.astype(complex)
        yc[k] += 1j * step
        columns.append(system.rhs(t, yc).imag / step)
    return np.array(columns).T


@pytest.mark.parametrize("conservative", [False, True], ids=["paper", "conservative"])
@pytest.mark.parametrize("wetting", WETTING)
@pytest.mark.parametrize("geometry", GEOMETRIES)
@pytest.mark.parametrize("support", SUPPORTS)
def test_grouped_jacobian_equals_the_dense_complex_step(support, geometry, wetting, conservative, rng):
    system = _system(_build("support", support), _build("geometry", geometry), _build("wetting", wetting), conservative)
    assert isinstance(system._jacobian, GroupedJacobian)
    for nu_sign in (1.0, -1.0):
        system.model.__dict__["bendability"] = 5.0 * nu_sign  # both wetting and non-wetting
        y = _random_state(system, rng)
        J = system.jacobian(0.3, y).toarray()
        R = _dense_complex_step(system, 0.3, y)
        # The same complex steps summed over column groups: a column missing from the
        # pattern would put its entries into another's (O(1) of a row); round-off of the
        # fifth differences (~1e3..1e4 at 24 cells) stays below 1e-9 of a row.
        row_scale = np.abs(R).max(axis=1, keepdims=True)
        worst = float(np.max(np.abs(J - R) / row_scale))
        assert worst < 1e-9, f"grouped and dense complex-step Jacobians differ by {worst:.1e} of a row"
        assert np.all(R[system.jac_sparsity.toarray() == 0] == 0)  # nothing outside the pattern


@pytest.mark.parametrize("support", SUPPORTS)
def test_fast_transport_equals_the_core_matching(support, rng):
    conditions = _build("support", support).conditions()
    fast = TransportedConditions(conditions)
    for x_minus, x_plus in [(0.4, 0.7), (rng.uniform(0, 0.5), rng.uniform(0.5, 1.0)), (0.3 + 1e-30j, 0.9)]:
        for (R, r), (Rf, rf) in zip(meniscus_conditions(conditions, x_minus, x_plus), fast(x_minus, x_plus)):
            # The same arithmetic in a different order: equal to a few ulps of unit-length rows.
            np.testing.assert_allclose(Rf, R, rtol=0, atol=1e-14)
            np.testing.assert_allclose(rf, r, rtol=0, atol=1e-14)
            if np.iscomplexobj(R):  # the complex step passes through unchanged
                np.testing.assert_allclose(Rf.imag, R.imag, rtol=1e-12, atol=1e-300)


def test_solve_2x2_matches_lapack_and_refuses_a_singular_matrix(rng):
    M = rng.normal(size=(2, 2))
    b = rng.normal(size=(2, 3))
    # Cramer's rule on a well-conditioned 2 x 2: round-off of a few ulps.
    np.testing.assert_allclose(solve_2x2(M, b), np.linalg.solve(M, b), rtol=1e-12)
    with pytest.raises(np.linalg.LinAlgError, match="ghost points"):
        solve_2x2(np.array([[1.0, 2.0], [2.0, 4.0]]), b)
