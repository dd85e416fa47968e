"""The core derives the meniscus conditions from the end supports (supplement eqs. S20, S22, S23)."""

import numpy as np
import pytest
from bendoframe_plugins.clamped_free import ClampedFree
from hypothesis import given
from hypothesis import strategies as st

from bendoframe.host.manager import default_plugins
from bendoframe.interfaces import DEFLECTION, MOMENT, EndConditions, SupportConditions
from bendoframe.interfaces.support import check_well_posed
from bendoframe.toolkit.matching import (
    dry_cubic,
    meniscus_conditions,
    taylor_matrix,
    transport_polynomial,
)

positions = st.floats(0.01, 0.99)
values = st.floats(-1.0, 1.0)


def _solve_second_third(R, r, w, w_x):
    """(w'', w''') at the meniscus from the two transported conditions and (w, w')."""
    return np.linalg.solve(R[:, 2:], r - R[:, :2] @ np.array([w, w_x]))


@given(x_minus=positions, w=values, w_x=values)
def test_clamped_side_equals_supplement_S22(x_minus, w, w_x):
    (Rm, rm), _ = meniscus_conditions(ClampedFree().conditions(), x_minus, 0.999)
    h_xx, h_xxx = _solve_second_third(Rm, rm, w, w_x)
    # eq. S22 with h = 1 + w: h_xx = 2/x^2 (2 x h_x - 3h + 3), h_xxx = 6/x^3 (x h_x - 2h + 2)
    # the rows are scaled to unit norm, so agreement is to round-off relative to x^-3
    scale = x_minus**-3
    assert h_xx == pytest.approx(2 / x_minus**2 * (2 * x_minus * w_x - 3 * w), abs=1e-12 * scale)
    assert h_xxx == pytest.approx(6 / x_minus**3 * (x_minus * w_x - 2 * w), abs=1e-12 * scale)


@given(x_plus=positions, w=values, w_x=values)
def test_free_side_equals_supplement_S23(x_plus, w, w_x):
    _, (Rp, rp) = meniscus_conditions(ClampedFree().conditions(), 0.001, x_plus)
    h_xx, h_xxx = _solve_second_third(Rp, rp, w, w_x)
    assert h_xx == pytest.approx(0.0, abs=1e-14)
    assert h_xxx == pytest.approx(0.0, abs=1e-14)


@given(x_minus=positions, w=values, w_x=values)
def test_dry_cubic_equals_supplement_S20(x_minus, w, w_x):
    (Rm, rm), _ = meniscus_conditions(ClampedFree().conditions(), x_minus, 0.999)
    c = np.array([w, w_x, *_solve_second_third(Rm, rm, w, w_x)])
    x = np.linspace(0.0, x_minus, 7)
    s = x / x_minus
    # eq. S20 (left region) with h = 1 + w
    printed = s**3 * (x_minus * w_x - 2 * w) + s**2 * (3 * w - x_minus * w_x)
    np.testing.assert_allclose(dry_cubic(c, x_minus, x), printed, atol=1e-12)
    # and the clamp holds: w(0) = w'(0) = 0
    assert dry_cubic(c, x_minus, 0.0) == pytest.approx(0.0, abs=1e-12)


@given(a=st.floats(-1, 1), b=st.floats(-1, 1))
def test_taylor_matrices_compose(a, b):
    np.testing.assert_allclose(taylor_matrix(a) @ taylor_matrix(b), taylor_matrix(a + b), atol=1e-14)


def test_rigid_body_motion_is_rejected():
    pinned = EndConditions(np.array([DEFLECTION, MOMENT]))
    free = EndConditions(np.array([MOMENT, [0.0, 0.0, 0.0, 1.0]]))
    with pytest.raises(ValueError, match="rigid body"):
        check_well_posed(SupportConditions(at_0=pinned, at_1=free))


def test_dependent_end_conditions_are_rejected():
    with pytest.raises(ValueError, match="independent"):
        EndConditions(np.array([DEFLECTION, 2 * DEFLECTION]))


@given(x_minus=st.floats(0.0, 0.9), x_plus=st.floats(0.1, 1.0))
def test_transport_polynomial_equals_the_taylor_transport_for_every_support(x_minus, x_plus):
    """The Horner form the pressure scheme evaluates is A T(e - m) exactly (round-off)."""
    registry = default_plugins()["support"]
    for name in registry.names():
        cls = registry.get(name)
        if any(f.is_required() for f in cls.Params.model_fields.values()):
            continue
        support = cls().conditions()
        P, r = transport_polynomial(support)
        d = np.array([-x_minus, -x_minus, 1.0 - x_plus, 1.0 - x_plus])[:, None]
        rows = P[0] + d * (P[1] + d * (P[2] + d * P[3]))
        expected = np.vstack([support.at_0.matrix @ taylor_matrix(-x_minus), support.at_1.matrix @ taylor_matrix(1.0 - x_plus)])
        assert np.allclose(rows, expected, rtol=0.0, atol=1e-14), name
        assert np.array_equal(r, np.concatenate([support.at_0.rhs, support.at_1.rhs]))
